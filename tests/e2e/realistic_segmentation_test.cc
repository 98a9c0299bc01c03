// silhouettesegment on realistic renders (dark-grey belt, black side walls,
// soft shadow, dark underside), through the real elements: with an
// empty-belt reference per camera the mask must match the exact silhouette
// (intersection over union at least 0.97) in every view, where the paper's
// single global threshold fails.
#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <string>

namespace {

cv::Mat PullGray(const std::string& desc) {
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "") << "\n" << desc;
  if (!pipe) return cv::Mat();
  GstElement* sink = gst_bin_get_by_name(GST_BIN(pipe), "out");
  EXPECT_NE(gst_element_set_state(pipe, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
  GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 60 * GST_SECOND);
  cv::Mat out;
  if (sample) {
    GstVideoInfo info;
    gst_video_info_from_caps(&info, gst_sample_get_caps(sample));
    GstVideoFrame frame;
    gst_video_frame_map(&frame, &info, gst_sample_get_buffer(sample), GST_MAP_READ);
    out = cv::Mat(info.height, info.width, CV_8UC1, GST_VIDEO_FRAME_PLANE_DATA(&frame, 0),
                  GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0))
              .clone();
    gst_video_frame_unmap(&frame);
    gst_sample_unref(sample);
  } else {
    ADD_FAILURE() << "no frame from: " << desc;
  }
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
  GstMessage* msg = gst_bus_timed_pop_filtered(bus, 60 * GST_SECOND,
                                               (GstMessageType)(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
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
    const std::string scene = std::string(s.props) + " style=realistic noise=1.5 supersample=3 camera=" +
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
    std::printf("%s camera %d: IoU %.4f with the empty-belt reference, %.4f with the paper's "
                "global threshold\n", s.name, cam, iou, iou_paper);
    EXPECT_GE(iou, 0.97) << s.name << " camera " << cam;
    std::remove(bg.c_str());
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, RealisticSegmentation,
    ::testing::Values(Scene{"ball", ""},
                      Scene{"egg", "shape=ellipsoid semi-axes=\"<29.0,21.0,21.0>\" "
                                   "position=\"<80.0,-50.0,21.0>\" orientation=\"<25.0,0.0,0.0>\""}),
    [](const ::testing::TestParamInfo<Scene>& info) { return std::string(info.param.name); });

}  // namespace
