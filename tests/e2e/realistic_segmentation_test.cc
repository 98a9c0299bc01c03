// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// silhouettesegment on realistic renders (dark-grey belt, black side walls,
// soft shadow, dark underside), through the real elements: with an
// empty-belt reference per camera the mask must match the exact silhouette
// (intersection over union at least 0.97, issue 4) in every view, where the
// paper's single global threshold fails. Objects: the orange ball and egg of
// mcvscenesrc, and, rendered with lib/render and pushed through appsrc, the
// hard cases of the dev data: a low-saturation potato and a pale egg, whose
// dark undersides are close to the belt in brightness and colour. Also: the
// empty belt gives an empty mask, two objects give two silhouettes.
#include "render/renderer.h"
#include "render/shapes.h"

#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <unistd.h>

namespace {

// The GRAY8 frame of an appsink sample, copied out; the sample is released.
cv::Mat TakeGray(GstSample* sample) {
  GstVideoInfo info;
  gst_video_info_from_caps(&info, gst_sample_get_caps(sample));
  GstVideoFrame frame;
  gst_video_frame_map(&frame, &info, gst_sample_get_buffer(sample), GST_MAP_READ);
  cv::Mat out = cv::Mat(info.height, info.width, CV_8UC1, GST_VIDEO_FRAME_PLANE_DATA(&frame, 0),
                        GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0))
                    .clone();
  gst_video_frame_unmap(&frame);
  gst_sample_unref(sample);
  return out;
}

// The pipeline `desc`, parsed; a parse error is a test failure.
GstElement* Launch(const std::string& desc) {
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "") << "\n" << desc;
  return pipe;
}

// The first frame the appsink gives within 60 s (GRAY8, copied out); none
// is a test failure naming what was awaited and the pipeline.
cv::Mat PullFirstGray(GstElement* sink, const std::string& what, const std::string& desc) {
  GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 60 * GST_SECOND);
  if (sample) return TakeGray(sample);
  ADD_FAILURE() << "no " << what << " from: " << desc;
  return cv::Mat();
}

cv::Mat PullGray(const std::string& desc) {
  GstElement* pipe = Launch(desc);
  if (!pipe) return cv::Mat();
  GstElement* sink = gst_bin_get_by_name(GST_BIN(pipe), "out");
  EXPECT_NE(gst_element_set_state(pipe, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
  const cv::Mat out = PullFirstGray(sink, "frame", desc);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(sink);
  gst_object_unref(pipe);
  return out;
}

void Render(const std::string& scene, const std::string& path) {
  const std::string desc = "mcvscenesrc " + scene +
                           " num-buffers=1 ! videoconvert ! pngenc ! filesink location=" + path;
  GstElement* pipe = gst_parse_launch(desc.c_str(), nullptr);
  ASSERT_NE(pipe, nullptr);
  gst_element_set_state(pipe, GST_STATE_PLAYING);
  GstBus* bus = gst_element_get_bus(pipe);
  GstMessage* msg = gst_bus_timed_pop_filtered(
      bus, 60 * GST_SECOND, (GstMessageType)(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  ASSERT_NE(msg, nullptr);
  EXPECT_EQ(GST_MESSAGE_TYPE(msg), GST_MESSAGE_EOS);
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat i, u;
  cv::bitwise_and(a, b, i);
  cv::bitwise_or(a, b, u);
  const int n = cv::countNonZero(u);
  return n ? double(cv::countNonZero(i)) / n : 0.0;
}

struct Scene {
  const char* name;
  const char* props;
};

class RealisticSegmentation : public ::testing::TestWithParam<Scene> {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }
};

TEST_P(RealisticSegmentation, MatchesTheExactSilhouetteInEveryView) {
  const Scene& s = GetParam();
  const std::string dir = g_get_tmp_dir();
  for (int cam = 0; cam < 5; ++cam) {
    const std::string scene = std::string(s.props) +
                              " style=realistic noise=1.5 supersample=3 camera=" +
                              std::to_string(cam);
    const std::string bg = dir + "/mcv-realistic-bg-" + std::to_string(getpid()) + "-" +
                           std::to_string(cam) + ".png";
    Render(scene + " output=background", bg);
    const cv::Mat truth = PullGray("mcvscenesrc " + scene +
                                   " output=mask num-buffers=1 ! videoconvert ! "
                                   "video/x-raw,format=GRAY8 ! appsink name=out");
    const cv::Mat mask = PullGray("mcvscenesrc " + scene +
                                  " num-buffers=1 ! silhouettesegment background=" + bg +
                                  " ! appsink name=out");
    const cv::Mat paper = PullGray("mcvscenesrc " + scene +
                                   " num-buffers=1 ! silhouettesegment ! appsink name=out");
    ASSERT_FALSE(truth.empty());
    ASSERT_FALSE(mask.empty());
    const double iou = IoU(mask, truth), iou_paper = IoU(paper, truth);
    std::printf(
        "%s camera %d: IoU %.4f with the empty-belt reference, %.4f with the paper's "
        "global threshold\n",
        s.name, cam, iou, iou_paper);
    EXPECT_GE(iou, 0.97) << s.name << " camera " << cam;
    std::remove(bg.c_str());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, RealisticSegmentation,
    ::testing::Values(Scene{"ball", ""},
                      Scene{"egg",
                            "shape=ellipsoid semi-axes=\"<29.0,21.0,21.0>\" "
                            "position=\"<80.0,-50.0,21.0>\" orientation=\"<25.0,0.0,0.0>\""}),
    [](const ::testing::TestParamInfo<Scene>& info) { return std::string(info.param.name); });

// One BGR frame through `appsrc ! silhouettesegment <props> ! appsink`.
cv::Mat SegmentThroughElement(const cv::Mat& bgr, const std::string& props) {
  const std::string desc = "appsrc name=in format=time caps=video/x-raw,format=BGR,width=" +
                           std::to_string(bgr.cols) + ",height=" + std::to_string(bgr.rows) +
                           ",framerate=30/1 ! silhouettesegment " + props + " ! appsink name=out";
  GstElement* pipe = Launch(desc);
  if (!pipe) return cv::Mat();
  GstElement* src = gst_bin_get_by_name(GST_BIN(pipe), "in");
  GstElement* sink = gst_bin_get_by_name(GST_BIN(pipe), "out");
  EXPECT_NE(gst_element_set_state(pipe, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
  const cv::Mat packed = bgr.isContinuous() ? bgr : bgr.clone();
  const gsize bytes = packed.total() * packed.elemSize();
  GstBuffer* buffer = gst_buffer_new_allocate(nullptr, bytes, nullptr);
  gst_buffer_fill(buffer, 0, packed.data, bytes);
  GST_BUFFER_PTS(buffer) = 0;
  GST_BUFFER_DURATION(buffer) = GST_SECOND / 30;
  EXPECT_EQ(gst_app_src_push_buffer(GST_APP_SRC(src), buffer), GST_FLOW_OK);
  gst_app_src_end_of_stream(GST_APP_SRC(src));
  const cv::Mat out = PullFirstGray(sink, "mask", desc);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(src);
  gst_object_unref(sink);
  gst_object_unref(pipe);
  return out;
}

// A closed mesh resting on the belt (its lowest vertex at z = 0) at (x, y).
std::shared_ptr<const mcv::Shape> OnTheBelt(const mcv::TriangleMesh& mesh, double yaw_deg, double x,
                                            double y) {
  const mcv::Pose turn = mcv::Pose::FromYawRollPitch(yaw_deg, 0, 0, cv::Vec3d(0, 0, 0));
  double z_min = 1e9;
  for (const cv::Vec3d& v : mesh.vertices) z_min = std::min(z_min, turn.WorldFromObject(v)[2]);
  return mcv::MakeMesh(mcv::Pose::FromYawRollPitch(yaw_deg, 0, 0, cv::Vec3d(x, y, -z_min)), mesh);
}

// Linear reflectances (B, G, R) close to the dev data's objects: a tan,
// low-saturation potato skin and an off-white egg shell.
const cv::Vec3d kPotatoBgr(0.20, 0.33, 0.42);
const cv::Vec3d kPaleEggBgr(0.42, 0.52, 0.62);

struct LibScene {
  const char* name;
  mcv::Scene (*make)();
};

mcv::Scene PotatoScene() {
  mcv::Scene scene;
  scene.style = mcv::SceneStyle::kRealistic;
  scene.Add(OnTheBelt(mcv::MakeBumpyMesh(32, 0.25, 5, 3), 20, 80, -50), kPotatoBgr);
  return scene;
}

mcv::Scene PaleEggScene() {
  mcv::Scene scene;
  scene.style = mcv::SceneStyle::kRealistic;
  const cv::Vec3d axes(29.0, 21.0, 21.0);
  scene.Add(
      mcv::MakeEllipsoid(mcv::Pose::FromYawRollPitch(-35, 0, 0, cv::Vec3d(70, -40, 21.0)), axes),
      kPaleEggBgr);
  return scene;
}

class RealisticLibSegmentation : public ::testing::TestWithParam<LibScene> {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }
};

TEST_P(RealisticLibSegmentation, MatchesTheExactSilhouetteInEveryView) {
  const LibScene& s = GetParam();
  const mcv::Scene scene = s.make();
  const std::vector<mcv::Camera> rig = mcv::DefaultRig();
  mcv::RenderOptions options;
  options.noise_sigma = 1.5;
  options.supersample = 3;
  const std::string dir = g_get_tmp_dir();
  for (int cam = 0; cam < static_cast<int>(rig.size()); ++cam) {
    options.seed = 100 + cam;
    const cv::Mat frame = mcv::RenderBGR(rig[cam], scene, options);
    mcv::RenderOptions bg_options = options;
    bg_options.seed = 200 + cam;  // the reference has its own noise
    const std::string bg = dir + "/mcv-realistic-lib-bg-" + std::to_string(getpid()) + "-" +
                           std::to_string(cam) + ".png";
    ASSERT_TRUE(cv::imwrite(bg, mcv::RenderBackground(rig[cam], scene, bg_options)));
    const cv::Mat truth = mcv::RenderMask(rig[cam], scene);
    const cv::Mat mask = SegmentThroughElement(frame, "background=" + bg);
    std::remove(bg.c_str());
    ASSERT_FALSE(mask.empty());
    const double iou = IoU(mask, truth);
    std::printf("%s camera %d: IoU %.4f with the empty-belt reference\n", s.name, cam, iou);
    EXPECT_GE(iou, 0.97) << s.name << " camera " << cam;
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, RealisticLibSegmentation,
                         ::testing::Values(LibScene{"potato", PotatoScene},
                                           LibScene{"pale_egg", PaleEggScene}),
                         [](const ::testing::TestParamInfo<LibScene>& info) {
                           return std::string(info.param.name);
                         });

// The empty belt against its own reference (other noise) is no object at all;
// two objects apart on the belt are two silhouettes in every view where they
// do not overlap (the top view always).
TEST(RealisticSegmentationScenes, EmptyBeltIsEmptyAndTwoObjectsAreTwo) {
  gst_init(nullptr, nullptr);
  const std::vector<mcv::Camera> rig = mcv::DefaultRig();
  mcv::Scene two;
  two.style = mcv::SceneStyle::kRealistic;
  two.Add(OnTheBelt(mcv::MakeBumpyMesh(26, 0.2, 5, 7), 0, 30, -50), kPotatoBgr);
  two.Add(mcv::MakeEllipsoid(mcv::Pose::FromYawRollPitch(90, 0, 0, cv::Vec3d(130, -50, 20.0)),
                             cv::Vec3d(27.0, 20.0, 20.0)),
          kPaleEggBgr);
  mcv::RenderOptions options;
  options.noise_sigma = 1.5;
  options.supersample = 2;
  const std::string dir = g_get_tmp_dir();
  for (int cam : {0, 2, 4}) {  // top, and the two views across the belt
    SCOPED_TRACE("camera " + std::to_string(cam));
    options.seed = 300 + cam;
    const std::string bg = dir + "/mcv-realistic-two-bg-" + std::to_string(getpid()) + "-" +
                           std::to_string(cam) + ".png";
    ASSERT_TRUE(cv::imwrite(bg, mcv::RenderBackground(rig[cam], two, options)));
    mcv::RenderOptions other = options;
    other.seed = 400 + cam;
    const cv::Mat empty = SegmentThroughElement(mcv::RenderBackground(rig[cam], two, other),
                                                "background=" + bg);
    ASSERT_FALSE(empty.empty());
    EXPECT_EQ(cv::countNonZero(empty), 0);

    const cv::Mat mask = SegmentThroughElement(mcv::RenderBGR(rig[cam], two, other),
                                               "background=" + bg);
    std::remove(bg.c_str());
    ASSERT_FALSE(mask.empty());
    const cv::Mat truth = mcv::RenderMask(rig[cam], two);
    cv::Mat labels;
    const int truth_parts = cv::connectedComponents(truth, labels, 8) - 1;
    const int parts = cv::connectedComponents(mask, labels, 8) - 1;
    std::printf("two objects, camera %d: %d silhouettes (truth %d), IoU %.4f\n", cam, parts,
                truth_parts, IoU(mask, truth));
    EXPECT_EQ(parts, truth_parts);
    if (cam == 0) EXPECT_EQ(parts, 2);
    EXPECT_GE(IoU(mask, truth), 0.97);
  }
}

}  // namespace
