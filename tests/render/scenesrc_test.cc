// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcvscenesrc with GstHarness: caps, timestamps, num-buffers, formats, the
// exact mask against RenderMask, files, bad input, live mode.
#include "core/calibration.h"
#include "render/renderer.h"

#include <gst/base/gstbasesrc.h>
#include <gst/check/gstharness.h>
#include <gst/check/gsttestclock.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include "gst_environment.h"
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>
#include <vector>
#include <unistd.h>

namespace mcv {
namespace {

std::string SourceRoot() {
  const char* root = std::getenv("MCV_SOURCE_ROOT");
  return root ? root : ".";
}

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/mcv_scenesrc_test_" + std::to_string(::getpid()) +
         "_" + name;
}

// A harness around a source described by a gst-launch fragment, with the
// given caps on its sink side, playing.
GstHarness* StartHarness(const std::string& launch, const char* sink_caps) {
  GstHarness* h = gst_harness_new_parse(launch.c_str());
  if (sink_caps) gst_harness_set_sink_caps_str(h, sink_caps);
  gst_harness_play(h);
  return h;
}

// The pulled buffer as a cv::Mat copy (packed formats), using the caps on
// the harness's pad for size and stride.
cv::Mat BufferToMat(GstHarness* h, GstBuffer* buf, GstVideoInfo* info_out = nullptr) {
  GstCaps* caps = gst_pad_get_current_caps(h->sinkpad);
  GstVideoInfo info;
  EXPECT_TRUE(gst_video_info_from_caps(&info, caps));
  gst_caps_unref(caps);
  if (info_out) *info_out = info;
  GstVideoFrame frame;
  EXPECT_TRUE(gst_video_frame_map(&frame, &info, buf, GST_MAP_READ));
  int type = CV_8UC1;
  switch (GST_VIDEO_INFO_FORMAT(&info)) {
    case GST_VIDEO_FORMAT_BGR:
    case GST_VIDEO_FORMAT_RGB: type = CV_8UC3; break;
    case GST_VIDEO_FORMAT_BGRx: type = CV_8UC4; break;
    default: type = CV_8UC1;  // GRAY8, or the Y plane of I420
  }
  const cv::Mat wrapped(GST_VIDEO_FRAME_HEIGHT(&frame), GST_VIDEO_FRAME_WIDTH(&frame), type,
                        GST_VIDEO_FRAME_PLANE_DATA(&frame, 0),
                        GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0));
  cv::Mat copy = wrapped.clone();
  gst_video_frame_unmap(&frame);
  return copy;
}

double MaxAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  EXPECT_EQ(a.size(), b.size());
  EXPECT_EQ(a.type(), b.type());
  if (a.size() != b.size() || a.type() != b.type()) return 1e9;
  return cv::norm(a, b, cv::NORM_INF);
}

Scene OneObject(std::shared_ptr<const Shape> shape, SceneStyle style = SceneStyle::kRealistic) {
  Scene scene;
  scene.style = style;
  scene.Add(std::move(shape));
  return scene;
}

TEST(SceneSrcTest, DefaultMaskIsThePaperBallsExactSilhouette) {
  GstHarness* h = StartHarness("mcvscenesrc camera=2 output=mask num-buffers=1", nullptr);
  GstBuffer* buf = gst_harness_pull(h);
  ASSERT_NE(buf, nullptr);
  GstVideoInfo info;
  const cv::Mat mask = BufferToMat(h, buf, &info);
  EXPECT_EQ(GST_VIDEO_INFO_FORMAT(&info), GST_VIDEO_FORMAT_GRAY8) << "a mask prefers GRAY8";
  const cv::Mat expected = RenderMask(DefaultRig()[2], OneObject(PaperBall()));
  EXPECT_EQ(MaxAbsDiff(mask, expected), 0);
  EXPECT_GT(cv::countNonZero(mask), 30000);
  gst_buffer_unref(buf);
  gst_harness_teardown(h);
}

TEST(SceneSrcTest, CapsTimestampsAndNumBuffers) {
  GstHarness* h = StartHarness("mcvscenesrc camera=1 style=simple supersample=1 num-buffers=3",
                               "video/x-raw, format=BGRx");
  GstClockTime expected_pts[3] = {0, 33333333, 66666666};
  cv::Mat first;
  for (int i = 0; i < 3; ++i) {
    GstBuffer* buf = gst_harness_pull(h);
    ASSERT_NE(buf, nullptr) << "buffer " << i;
    EXPECT_EQ(GST_BUFFER_PTS(buf), expected_pts[i]);
    EXPECT_EQ(GST_BUFFER_PTS(buf) + GST_BUFFER_DURATION(buf),
              gst_util_uint64_scale(i + 1, GST_SECOND, 30));
    EXPECT_EQ(GST_BUFFER_OFFSET(buf), static_cast<guint64>(i));
    const cv::Mat img = BufferToMat(h, buf);
    if (i == 0) first = img;
    else EXPECT_EQ(MaxAbsDiff(img, first), 0) << "the same image every time";
    gst_buffer_unref(buf);
  }
  GstCaps* caps = gst_pad_get_current_caps(h->sinkpad);
  GstStructure* s = gst_caps_get_structure(caps, 0);
  int w = 0, hh = 0, fn = 0, fd = 0;
  EXPECT_TRUE(gst_structure_get_int(s, "width", &w));
  EXPECT_TRUE(gst_structure_get_int(s, "height", &hh));
  EXPECT_TRUE(gst_structure_get_fraction(s, "framerate", &fn, &fd));
  EXPECT_STREQ(gst_structure_get_string(s, "format"), "BGRx");
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(hh, 720);
  EXPECT_EQ(fn, 30);
  EXPECT_EQ(fd, 1);
  gst_caps_unref(caps);
  // BGRx carries the rendered BGR image with x = 255.
  RenderOptions opt;
  const cv::Mat bgr = RenderBGR(DefaultRig()[1], OneObject(PaperBall(), SceneStyle::kSimple), opt);
  cv::Mat bgrx;
  cv::cvtColor(bgr, bgrx, cv::COLOR_BGR2BGRA);
  EXPECT_EQ(MaxAbsDiff(first, bgrx), 0);
  // Then end of stream after num-buffers.
  bool eos = false;
  for (GstEvent* ev; !eos && (ev = gst_harness_pull_event(h)) != nullptr;) {
    eos = GST_EVENT_TYPE(ev) == GST_EVENT_EOS;
    gst_event_unref(ev);
  }
  EXPECT_TRUE(eos);
  EXPECT_EQ(gst_harness_buffers_in_queue(h), 0u);
  gst_harness_teardown(h);
}

TEST(SceneSrcTest, ImageMatchesTheRendererInEveryFormat) {
  RenderOptions opt;
  opt.supersample = 2;
  opt.noise_sigma = 1.5;
  opt.seed = 7;
  const cv::Mat bgr = RenderBGR(DefaultRig()[4], OneObject(PaperBall()), opt);
  const std::string launch =
      "mcvscenesrc camera=4 style=realistic supersample=2 noise=1.5 seed=7 num-buffers=1";
  struct Case {
    const char* caps;
    int code;  // cvtColor from BGR, -1 = none
  } cases[] = {{"video/x-raw, format=BGR", -1},
               {"video/x-raw, format=RGB", cv::COLOR_BGR2RGB},
               {"video/x-raw, format=GRAY8", cv::COLOR_BGR2GRAY}};
  for (const Case& c : cases) {
    GstHarness* h = StartHarness(launch, c.caps);
    GstBuffer* buf = gst_harness_pull(h);
    ASSERT_NE(buf, nullptr) << c.caps;
    cv::Mat expected;
    if (c.code >= 0) cv::cvtColor(bgr, expected, c.code);
    else expected = bgr;
    EXPECT_EQ(MaxAbsDiff(BufferToMat(h, buf), expected), 0) << c.caps;
    gst_buffer_unref(buf);
    gst_harness_teardown(h);
  }
  // I420 at another framerate: the Y plane is the luma of the image.
  GstHarness* h = StartHarness(launch, "video/x-raw, format=I420, framerate=10/1");
  GstBuffer* buf = gst_harness_pull(h);
  ASSERT_NE(buf, nullptr);
  GstVideoInfo info;
  const cv::Mat y = BufferToMat(h, buf, &info);
  EXPECT_EQ(GST_VIDEO_INFO_FORMAT(&info), GST_VIDEO_FORMAT_I420);
  EXPECT_EQ(gst_buffer_get_size(buf), 1280u * 720u * 3 / 2);
  EXPECT_EQ(GST_BUFFER_DURATION(buf), 100 * GST_MSECOND);
  // The luma of the same image under the negotiated colorimetry (BT.709
  // for HD, limited range by default).
  gdouble kr = 0, kb = 0;
  ASSERT_TRUE(gst_video_color_matrix_get_Kr_Kb(info.colorimetry.matrix, &kr, &kb));
  const bool full = info.colorimetry.range == GST_VIDEO_COLOR_RANGE_0_255;
  cv::Mat luma(bgr.size(), CV_8UC1);
  for (int row = 0; row < bgr.rows; ++row)
    for (int col = 0; col < bgr.cols; ++col) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(row, col);
      const double l = kr * p[2] + (1 - kr - kb) * p[1] + kb * p[0];
      luma.at<uint8_t>(row, col) = cv::saturate_cast<uint8_t>(full ? l : 16 + l * 219 / 255);
    }
  EXPECT_LE(MaxAbsDiff(y, luma), 2);
  gst_buffer_unref(buf);
  gst_harness_teardown(h);
}

cv::Mat PullMask(const std::string& launch) {
  GstHarness* h = StartHarness(launch + " output=mask num-buffers=1", "video/x-raw, format=GRAY8");
  GstBuffer* buf = gst_harness_pull(h);
  EXPECT_NE(buf, nullptr) << launch;
  cv::Mat mask;
  if (buf) {
    mask = BufferToMat(h, buf);
    gst_buffer_unref(buf);
  }
  gst_harness_teardown(h);
  return mask;
}

TEST(SceneSrcTest, CalibrationAndRigFiles) {
  const std::string rig = SourceRoot() + "/calibration/rig/default-rig.yml";
  const std::string cam3 = SourceRoot() + "/calibration/rig/cam3.yml";
  const cv::Mat expected = RenderMask(DefaultRig()[3], OneObject(PaperBall()));
  EXPECT_EQ(MaxAbsDiff(PullMask("mcvscenesrc camera=3"), expected), 0);
  EXPECT_EQ(MaxAbsDiff(PullMask("mcvscenesrc calibration=" + cam3), expected), 0);
  EXPECT_EQ(MaxAbsDiff(PullMask("mcvscenesrc rig=" + rig + " camera=3"), expected), 0);
  // A camera of another size (and with distortion) sets the caps' size.
  Camera small = DefaultRig()[0];
  small.width = 641;
  small.height = 361;
  small.K(0, 2) = 320;
  small.K(1, 2) = 180;
  small.K(0, 0) = small.K(1, 1) = 500;
  small.distortion = {-0.1, 0.02, 0, 0, 0};
  const std::string path = TempPath("small.yml");
  SaveCamera(path, small);
  const cv::Mat mask = PullMask("mcvscenesrc calibration=" + path);
  EXPECT_EQ(mask.size(), cv::Size(641, 361));
  EXPECT_EQ(MaxAbsDiff(mask, RenderMask(small, OneObject(PaperBall()))), 0);
  std::remove(path.c_str());
}

TEST(SceneSrcTest, PosedShapesMatchTheRenderer) {
  const Camera cam = DefaultRig()[1];
  {
    const Pose pose = Pose::FromYawRollPitch(30, 10, -5, cv::Vec3d(90, -40, 20));
    const cv::Mat expected = RenderMask(cam, OneObject(MakeEllipsoid(pose, cv::Vec3d(40, 25, 18))));
    EXPECT_EQ(MaxAbsDiff(PullMask("mcvscenesrc camera=1 shape=ellipsoid semi-axes=<40.0,25.0,18.0> "
                                  "position=<90.0,-40.0,20.0> orientation=<30.0,10.0,-5.0>"),
                         expected),
              0);
  }
  {
    // No position: resting on the belt under the rig centre.
    const Pose pose = Pose::FromYawRollPitch(20, 0, 15, cv::Vec3d(0, 0, 0));
    const double lowest = MakeSuperquadric(pose, cv::Vec3d(35, 25, 20), 0.5, 0.8)->Bounds().lo[2];
    Pose rest = pose;
    rest.t = cv::Vec3d(80, -50, -lowest);
    const std::shared_ptr<const Shape> sq = MakeSuperquadric(rest, cv::Vec3d(35, 25, 20), 0.5, 0.8);
    EXPECT_NEAR(sq->Bounds().lo[2], 0, 1e-9);
    const cv::Mat expected = RenderMask(cam, OneObject(sq));
    EXPECT_EQ(MaxAbsDiff(PullMask("mcvscenesrc camera=1 shape=superquadric semi-axes=<35,25,20> "
                                  "exponents=<0.5,0.8> orientation=<20,0,15>"),
                         expected),
              0);
  }
  {
    // A mesh from an OBJ file.
    const TriangleMesh mesh = MakeDumbbellMesh(40, 20, 10, 48, 48);
    const std::string path = TempPath("dumbbell.obj");
    SaveMeshObj(path, mesh);
    const Pose rest = Pose::FromYawRollPitch(45, 0, 0, cv::Vec3d(80, -50, 20));
    const cv::Mat expected = RenderMask(DefaultRig()[0], OneObject(MakeMesh(rest, mesh)));
    EXPECT_EQ(MaxAbsDiff(PullMask("mcvscenesrc camera=0 shape=mesh mesh=" + path +
                                  " orientation=<45,0,0>"),
                         expected),
              0);
    std::remove(path.c_str());
  }
}

// belt-speed: the element builds its objects once and moves them; every
// frame must be, pixel for pixel, the scene built from scratch at that
// frame's positions (the mesh read from its file again, as the element did
// before): frame n is at n / 30 s, object k `spacing` behind the first.
double FrameSeconds(int n) {
  return static_cast<double>(gst_util_uint64_scale(n, GST_SECOND, 30)) / GST_SECOND;
}

// Pulls `frames` buffers from h: each must be, pixel for pixel, what
// expected(n) renders for frame n.
void ExpectFrames(GstHarness* h, int frames, const std::function<cv::Mat(int n)>& expected) {
  for (int n = 0; n < frames; ++n) {
    GstBuffer* buf = gst_harness_pull(h);
    ASSERT_NE(buf, nullptr) << "frame " << n;
    const cv::Mat image = expected(n);
    EXPECT_EQ(MaxAbsDiff(BufferToMat(h, buf), image), 0) << "frame " << n;
    gst_buffer_unref(buf);
  }
}

TEST(SceneSrcTest, BeltFramesAreTheScenesBuiltAtTheMovedPositions) {
  {
    // Two meshes from a file resting on the belt (no position), turned.
    const std::string path = TempPath("belt.obj");
    SaveMeshObj(path, MakeBumpyMesh(22, 0.25, 3, 5));
    const Pose turn = Pose::FromYawRollPitch(30, 0, 10, cv::Vec3d(0, 0, 0));
    const double lowest = MakeMesh(turn, LoadMesh(path))->Bounds().lo[2];
    const double speed = 450, spacing = 90;
    GstHarness* h = StartHarness("mcvscenesrc camera=0 shape=mesh mesh=" + path +
                                     " orientation=<30,0,10> belt-speed=450 count=2 spacing=90 "
                                     "output=mask num-buffers=4",
                                 "video/x-raw, format=GRAY8");
    ASSERT_NO_FATAL_FAILURE(ExpectFrames(h, 4, [&](int n) {
      Scene scene;
      for (int k = 0; k < 2; ++k) {
        Pose pose = turn;
        pose.t = cv::Vec3d(80 + (speed * FrameSeconds(n) - k * spacing), -50, -lowest);
        scene.Add(MakeMesh(pose, LoadMesh(path)));
      }
      const cv::Mat expected = RenderMask(DefaultRig()[0], scene);
      EXPECT_GT(cv::countNonZero(expected), 5000) << "frame " << n;
      return expected;
    }));
    gst_harness_teardown(h);
    std::remove(path.c_str());
  }
  {
    // Three balls at a position, the realistic image with its shadows.
    RenderOptions opt;
    opt.supersample = 1;
    GstHarness* h = StartHarness(
        "mcvscenesrc camera=2 style=realistic supersample=1 radius=25 "
        "position=<40.0,-45.0,25.0> belt-speed=-300 count=3 "
        "spacing=70 num-buffers=3",
        "video/x-raw, format=BGR");
    ASSERT_NO_FATAL_FAILURE(ExpectFrames(h, 3, [&](int n) {
      Scene scene;
      scene.style = SceneStyle::kRealistic;
      for (int k = 0; k < 3; ++k)
        scene.Add(MakeSphere(cv::Vec3d(40.0 + (-300 * FrameSeconds(n) - k * 70.0), -45, 25), 25));
      return RenderBGR(DefaultRig()[2], scene, opt);
    }));
    gst_harness_teardown(h);
  }
}

TEST(SceneSrcTest, PropertiesRoundTrip) {
  GstElement* src = gst_element_factory_make("mcvscenesrc", nullptr);
  ASSERT_NE(src, nullptr);
  GValue v = G_VALUE_INIT;
  g_value_init(&v, GST_TYPE_ARRAY);
  g_object_get_property(G_OBJECT(src), "position", &v);
  EXPECT_EQ(gst_value_array_get_size(&v), 0u) << "no position: resting at the rig centre";
  g_value_unset(&v);
  gint default_style = -1, default_supersample = 0;
  g_object_get(src, "style", &default_style, "supersample", &default_supersample, nullptr);
  EXPECT_EQ(default_style, 0) << "simple: the paper's look by default";
  EXPECT_EQ(default_supersample, 2);
  gst_util_set_object_arg(G_OBJECT(src), "position", "<1.5, -2, 3>");
  gst_util_set_object_arg(G_OBJECT(src), "style", "realistic");
  g_object_get(src, "style", &default_style, nullptr);
  EXPECT_EQ(default_style, 1);
  gst_util_set_object_arg(G_OBJECT(src), "shape", "superquadric");
  gst_util_set_object_arg(G_OBJECT(src), "style", "simple");
  gst_util_set_object_arg(G_OBJECT(src), "output", "background");
  g_value_init(&v, GST_TYPE_ARRAY);
  g_object_get_property(G_OBJECT(src), "position", &v);
  ASSERT_EQ(gst_value_array_get_size(&v), 3u);
  EXPECT_DOUBLE_EQ(g_value_get_double(gst_value_array_get_value(&v, 0)), 1.5);
  EXPECT_DOUBLE_EQ(g_value_get_double(gst_value_array_get_value(&v, 1)), -2);
  g_value_unset(&v);
  gint shape = -1, style = -1, output = -1;
  gdouble radius = 0;
  g_object_get(src, "shape", &shape, "style", &style, "output", &output, "radius", &radius,
               nullptr);
  EXPECT_EQ(shape, 2);
  EXPECT_EQ(style, 0);
  EXPECT_EQ(output, 2);
  EXPECT_DOUBLE_EQ(radius, 36.8);
  gst_object_unref(src);
}

TEST(SceneSrcTest, BackgroundOutputIsTheEmptyBelt) {
  GstHarness* h = StartHarness(
      "mcvscenesrc camera=2 output=background style=realistic supersample=1 "
      "num-buffers=1",
      "video/x-raw, format=BGR");
  GstBuffer* buf = gst_harness_pull(h);
  ASSERT_NE(buf, nullptr);
  RenderOptions opt;
  EXPECT_EQ(MaxAbsDiff(BufferToMat(h, buf),
                       RenderBackground(DefaultRig()[2], OneObject(PaperBall()), opt)),
            0);
  gst_buffer_unref(buf);
  gst_harness_teardown(h);
}

// Sets the properties, tries PAUSED on a bus of the test's own, and returns
// the error message and debug text ("" if the state change succeeded).
std::string StartError(const std::string& props) {
  const std::string launch = "mcvscenesrc " + props;
  GError* err = nullptr;
  GstElement* src = gst_parse_launch(launch.c_str(), &err);
  EXPECT_EQ(err, nullptr) << launch;
  if (!src) return "parse failed";
  GstBus* bus = gst_bus_new();
  gst_element_set_bus(src, bus);
  const GstStateChangeReturn ret = gst_element_set_state(src, GST_STATE_PAUSED);
  std::string text;
  if (ret == GST_STATE_CHANGE_FAILURE) {
    GstMessage* msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
    EXPECT_NE(msg, nullptr) << "a failed state change posts an error: " << launch;
    if (msg) {
      GError* gerr = nullptr;
      gchar* debug = nullptr;
      gst_message_parse_error(msg, &gerr, &debug);
      text = std::string(gerr->message) + " | " + (debug ? debug : "");
      EXPECT_EQ(GST_MESSAGE_SRC(msg), GST_OBJECT(src));
      g_error_free(gerr);
      g_free(debug);
      gst_message_unref(msg);
    }
  }
  gst_element_set_state(src, GST_STATE_NULL);
  gst_element_set_bus(src, nullptr);
  gst_object_unref(bus);
  gst_object_unref(src);
  return text;
}

// StartError(props) must name each of `names` (a file, a key, a property).
void ExpectStartErrorNames(const std::string& props, const std::vector<std::string>& names) {
  const std::string e = StartError(props);
  for (const std::string& name : names) EXPECT_NE(e.find(name), std::string::npos) << e;
}

TEST(SceneSrcTest, BadInputFailsTheStateChangeNamingTheFile) {
  const std::string missing = TempPath("no-such-camera.yml");
  ExpectStartErrorNames("calibration=" + missing, {missing});
  ExpectStartErrorNames("rig=" + TempPath("no-such-rig.yml"), {TempPath("no-such-rig.yml")});
  // A calibration file missing a key: the message names file and key.
  const std::string partial = TempPath("partial.yml");
  {
    std::ofstream f(partial);
    f << "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\n";
  }
  ExpectStartErrorNames("calibration=" + partial, {partial, "camera_matrix"});
  std::remove(partial.c_str());
  // Camera index out of range, of the default rig and of a rig file.
  ExpectStartErrorNames("camera=5", {"camera", "0..4"});
  const std::string rig = SourceRoot() + "/calibration/rig/default-rig.yml";
  ExpectStartErrorNames("rig=" + rig + " camera=7", {rig});
  // Mesh problems.
  const std::string no_mesh = TempPath("no-such-mesh.stl");
  ExpectStartErrorNames("shape=mesh mesh=" + no_mesh, {no_mesh});
  ExpectStartErrorNames("shape=mesh", {"mesh"});
  TriangleMesh open = MakeIcosphere(20, 2);
  open.triangles.pop_back();
  const std::string open_path = TempPath("open.obj");
  SaveMeshObj(open_path, open);
  ExpectStartErrorNames("shape=mesh mesh=" + open_path, {open_path, "not closed"});
  std::remove(open_path.c_str());
  // Malformed array properties are errors, not silently ignored.
  ExpectStartErrorNames("shape=ellipsoid semi-axes=<40.0,30.0>", {"semi-axes"});
  ExpectStartErrorNames("position=<80.0,-50.0>", {"position"});
  // And good input starts.
  EXPECT_EQ(StartError("camera=4 output=mask"), "");
}

TEST(SceneSrcTest, LiveSourceRunsOnTheClock) {
  GstHarness* h = gst_harness_new_parse("mcvscenesrc is-live=true output=mask num-buffers=3");
  gst_harness_set_sink_caps_str(h, "video/x-raw, format=GRAY8, framerate=25/1");
  GstElement* src = gst_harness_find_element(h, "mcvscenesrc");
  ASSERT_NE(src, nullptr);
  EXPECT_TRUE(gst_base_src_is_live(GST_BASE_SRC(src)));
  gst_harness_use_testclock(h);
  gst_harness_play(h);
  // The source waits on the (test) clock for every frame: crank it.
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(gst_harness_crank_single_clock_wait(h)) << "frame " << i;
    GstBuffer* buf = gst_harness_pull(h);
    ASSERT_NE(buf, nullptr);
    EXPECT_EQ(GST_BUFFER_PTS(buf), i * 40 * GST_MSECOND);
    gst_buffer_unref(buf);
  }
  GstQuery* q = gst_query_new_latency();
  ASSERT_TRUE(gst_element_query(src, q));
  gboolean live = FALSE;
  GstClockTime min_latency = 0, max_latency = 0;
  gst_query_parse_latency(q, &live, &min_latency, &max_latency);
  EXPECT_TRUE(live);
  EXPECT_EQ(min_latency, 40 * GST_MSECOND);
  gst_query_unref(q);
  gst_object_unref(src);
  gst_harness_teardown(h);
}

// A live source started late (here: 130 ms after its base time) starts at
// the next multiple of the frame duration in running time, as a camera
// timestamping by the clock at capture does, and is not shifted to its own
// start: sources started at different moments share one frame grid.
TEST(SceneSrcTest, LiveSourceStartsOnTheFrameGrid) {
  GstHarness* h = gst_harness_new_parse("mcvscenesrc is-live=true output=mask num-buffers=3");
  gst_harness_set_sink_caps_str(h, "video/x-raw, format=GRAY8, framerate=25/1");
  gst_harness_use_testclock(h);
  GstTestClock* clock = gst_harness_get_testclock(h);
  ASSERT_NE(clock, nullptr);
  // The element's base time is 0 (it is in no pipeline): start the
  // source when the clock reads 130 ms.
  gst_test_clock_advance_time(clock, 130 * GST_MSECOND);
  gst_harness_play(h);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(gst_harness_crank_single_clock_wait(h)) << "frame " << i;
    GstBuffer* buf = gst_harness_pull(h);
    ASSERT_NE(buf, nullptr);
    // 130 ms is between frames 3 (120 ms) and 4 (160 ms) of the 40 ms grid.
    EXPECT_EQ(GST_BUFFER_PTS(buf), (4 + i) * 40 * GST_MSECOND) << "frame " << i;
    EXPECT_EQ(GST_BUFFER_DURATION(buf), 40 * GST_MSECOND);
    EXPECT_EQ(GST_BUFFER_OFFSET(buf), static_cast<guint64>(4 + i));
    gst_buffer_unref(buf);
  }
  gst_object_unref(clock);
  gst_harness_teardown(h);
}

}  // namespace
}  // namespace mcv
