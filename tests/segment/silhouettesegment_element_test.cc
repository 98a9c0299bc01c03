// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// silhouettesegment under GstHarness: caps negotiation for every kind of
// input (padded strides, odd sizes), mask content on synthetic frames of
// known foreground, the ROI meta, properties, the empty-belt reference (file
// and learned), and the errors a user sees.
#include <glib/gstdio.h>
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/gstvideometa.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <utility>

namespace {

class SilhouetteSegmentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }

  void SetUp() override {
    GstElementFactory* factory = gst_element_factory_find("silhouettesegment");
    ASSERT_NE(factory, nullptr) << "the plugin is not on GST_PLUGIN_PATH_1_0";
    gst_object_unref(factory);
  }

  void TearDown() override {
    if (!tmpdir_.empty()) {
      for (const std::string& f : files_) g_unlink(f.c_str());
      g_rmdir(tmpdir_.c_str());
    }
  }

  std::string TempFile(const std::string& name) {
    if (tmpdir_.empty()) {
      gchar* dir = g_dir_make_tmp("silhouettesegment-XXXXXX", nullptr);
      tmpdir_ = dir;
      g_free(dir);
    }
    files_.push_back(tmpdir_ + "/" + name);
    return files_.back();
  }

  std::string tmpdir_;
  std::vector<std::string> files_;
};

// Paints a frame of any supported format: colour(x, y) gives B, G, R;
// YUV formats get BT.601 limited-range samples of it (chroma from the
// top-left pixel of each block).
using Painter = std::function<cv::Vec3b(int x, int y)>;

GstBuffer* MakeFrame(const std::string& caps_str, const Painter& colour) {
  GstCaps* caps = gst_caps_from_string(caps_str.c_str());
  GstVideoInfo info;
  EXPECT_TRUE(gst_video_info_from_caps(&info, caps));
  gst_caps_unref(caps);
  GstBuffer* buffer = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
  gst_buffer_memset(buffer, 0, 0xEE, GST_VIDEO_INFO_SIZE(&info));  // junk in the padding
  GstVideoFrame frame;
  EXPECT_TRUE(gst_video_frame_map(&frame, &info, buffer, GST_MAP_WRITE));
  const int w = GST_VIDEO_INFO_WIDTH(&info), h = GST_VIDEO_INFO_HEIGHT(&info);
  auto ycc = [&](int x, int y, int* Y, int* U, int* V) {
    const cv::Vec3b c = colour(x, y);
    const double r = c[2], g = c[1], b = c[0];
    const double luma = 0.299 * r + 0.587 * g + 0.114 * b;
    *Y = static_cast<int>(std::lround(16 + 219.0 / 255 * luma));
    *U = static_cast<int>(std::lround(128 + 224.0 / 255 * (b - luma) / 1.772));
    *V = static_cast<int>(std::lround(128 + 224.0 / 255 * (r - luma) / 1.402));
  };
  const GstVideoFormat format = GST_VIDEO_INFO_FORMAT(&info);
  auto plane = [&](int i) { return static_cast<uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, i)); };
  auto stride = [&](int i) { return GST_VIDEO_FRAME_PLANE_STRIDE(&frame, i); };
  int Y, U, V;
  switch (format) {
    case GST_VIDEO_FORMAT_GRAY8:
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const cv::Vec3b c = colour(x, y);
          plane(0)[y * stride(0) + x] = cv::saturate_cast<uint8_t>(0.299 * c[2] + 0.587 * c[1] +
                                                                   0.114 * c[0]);
        }
      break;
    case GST_VIDEO_FORMAT_I420:
    case GST_VIDEO_FORMAT_NV12:
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          ycc(x, y, &Y, &U, &V);
          plane(0)[y * stride(0) + x] = static_cast<uint8_t>(Y);
          if (x % 2 || y % 2) continue;
          if (format == GST_VIDEO_FORMAT_I420) {
            plane(1)[(y / 2) * stride(1) + x / 2] = static_cast<uint8_t>(U);
            plane(2)[(y / 2) * stride(2) + x / 2] = static_cast<uint8_t>(V);
          } else {
            plane(1)[(y / 2) * stride(1) + x] = static_cast<uint8_t>(U);
            plane(1)[(y / 2) * stride(1) + x + 1] = static_cast<uint8_t>(V);
          }
        }
      break;
    case GST_VIDEO_FORMAT_YUY2:
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          ycc(x, y, &Y, &U, &V);
          uint8_t* row = plane(0) + y * stride(0);
          row[2 * x] = static_cast<uint8_t>(Y);
          if (x % 2 == 0) {
            row[2 * x + 1] = static_cast<uint8_t>(U);
            row[2 * x + 3] = static_cast<uint8_t>(V);
          }
        }
      break;
    default: {
      // Packed RGB: byte offsets of R, G, B from the format description.
      const GstVideoFormatInfo* fi = info.finfo;
      const int px = GST_VIDEO_FORMAT_INFO_PSTRIDE(fi, 0);
      const int off_r = GST_VIDEO_FORMAT_INFO_POFFSET(fi, 0);
      const int off_g = GST_VIDEO_FORMAT_INFO_POFFSET(fi, 1);
      const int off_b = GST_VIDEO_FORMAT_INFO_POFFSET(fi, 2);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const cv::Vec3b c = colour(x, y);
          uint8_t* p = plane(0) + y * stride(0) + x * px;
          if (px == 4) p[0] = p[1] = p[2] = p[3] = 255;
          p[off_r] = c[2];
          p[off_g] = c[1];
          p[off_b] = c[0];
        }
      break;
    }
  }
  gst_video_frame_unmap(&frame);
  GST_BUFFER_PTS(buffer) = 0;
  GST_BUFFER_DURATION(buffer) = GST_SECOND / 25;
  return buffer;
}

// The output mask as a cv::Mat copy, read through the negotiated caps.
cv::Mat MaskOf(GstHarness* h, GstBuffer* out) {
  GstCaps* caps = gst_pad_get_current_caps(h->sinkpad);
  GstVideoInfo info;
  EXPECT_TRUE(gst_video_info_from_caps(&info, caps));
  gst_caps_unref(caps);
  GstVideoFrame frame;
  EXPECT_TRUE(gst_video_frame_map(&frame, &info, out, GST_MAP_READ));
  cv::Mat view(GST_VIDEO_FRAME_HEIGHT(&frame), GST_VIDEO_FRAME_WIDTH(&frame), CV_8UC1,
               GST_VIDEO_FRAME_PLANE_DATA(&frame, 0), GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0));
  cv::Mat copy = view.clone();
  gst_video_frame_unmap(&frame);
  return copy;
}

const GstStructure* SilhouetteParam(GstBuffer* out, GstVideoRegionOfInterestMeta** roi_out) {
  GstVideoRegionOfInterestMeta* roi = gst_buffer_get_video_region_of_interest_meta(out);
  EXPECT_NE(roi, nullptr);
  if (!roi) return nullptr;
  EXPECT_EQ(roi->roi_type, g_quark_from_string("silhouette"));
  *roi_out = roi;
  return gst_video_region_of_interest_meta_get_param(roi, "silhouette");
}

GstHarness* Harness(const std::string& launch) {
  GstHarness* h = gst_harness_new_parse(launch.c_str());
  return h;
}

// The element of `launch` fed frames of `src_caps`.
GstHarness* Harness(const std::string& launch, const std::string& src_caps) {
  GstHarness* h = Harness(launch);
  gst_harness_set_src_caps_str(h, src_caps.c_str());
  return h;
}

const cv::Rect kBox(100, 61, 77, 53);  // odd origin and size

cv::Vec3b TwoLevel(int x, int y) {
  return kBox.contains({x, y}) ? cv::Vec3b(200, 200, 200) : cv::Vec3b(30, 30, 30);
}

struct FormatCase {
  const char* format;
  int width, height;
};

TEST_F(SilhouetteSegmentTest, NegotiatesEveryFormatAndMasksTheKnownForeground) {
  const FormatCase cases[] = {
      {"GRAY8", 641, 241}, {"RGB", 641, 240},  {"BGR", 320, 241},  {"RGBx", 641, 241},
      {"BGRx", 640, 240},  {"xRGB", 641, 241}, {"xBGR", 321, 240}, {"RGBA", 641, 241},
      {"BGRA", 641, 241},  {"I420", 641, 241}, {"I420", 640, 480}, {"NV12", 641, 241},
      {"YUY2", 641, 241},
  };
  for (const FormatCase& fc : cases) {
    SCOPED_TRACE(std::string(fc.format) + " " + std::to_string(fc.width) + "x" +
                 std::to_string(fc.height));
    const std::string caps = std::string("video/x-raw,format=") + fc.format +
                             ",width=" + std::to_string(fc.width) +
                             ",height=" + std::to_string(fc.height) + ",framerate=25/1";
    GstHarness* h = Harness("silhouettesegment blur=0 open=0 close=0", caps);
    GstBuffer* out = gst_harness_push_and_pull(h, MakeFrame(caps, TwoLevel));
    ASSERT_NE(out, nullptr);

    GstCaps* out_caps = gst_pad_get_current_caps(h->sinkpad);
    ASSERT_NE(out_caps, nullptr);
    const GstStructure* s = gst_caps_get_structure(out_caps, 0);
    EXPECT_STREQ(gst_structure_get_string(s, "format"), "GRAY8");
    int w = 0, hh = 0, num = 0, den = 0;
    EXPECT_TRUE(gst_structure_get_int(s, "width", &w));
    EXPECT_TRUE(gst_structure_get_int(s, "height", &hh));
    EXPECT_TRUE(gst_structure_get_fraction(s, "framerate", &num, &den));
    EXPECT_EQ(w, fc.width);
    EXPECT_EQ(hh, fc.height);
    EXPECT_EQ(num, 25);
    EXPECT_EQ(den, 1);
    gst_caps_unref(out_caps);

    const cv::Mat mask = MaskOf(h, out);
    cv::Mat expected = cv::Mat::zeros(fc.height, fc.width, CV_8UC1);
    expected(kBox).setTo(255);
    EXPECT_EQ(cv::norm(mask, expected, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::countNonZero(mask != expected), 0);

    GstVideoRegionOfInterestMeta* roi = nullptr;
    const GstStructure* param = SilhouetteParam(out, &roi);
    ASSERT_NE(param, nullptr);
    EXPECT_EQ(static_cast<int>(roi->x), kBox.x);
    EXPECT_EQ(static_cast<int>(roi->y), kBox.y);
    EXPECT_EQ(static_cast<int>(roi->w), kBox.width);
    EXPECT_EQ(static_cast<int>(roi->h), kBox.height);
    int area = 0;
    gboolean touches = TRUE;
    double threshold = 0;
    EXPECT_TRUE(gst_structure_get_int(param, "area", &area));
    EXPECT_TRUE(gst_structure_get_boolean(param, "touches-border", &touches));
    EXPECT_TRUE(gst_structure_get_double(param, "threshold", &threshold));
    EXPECT_EQ(area, kBox.area());
    EXPECT_FALSE(touches);
    // Isodata on two grey levels: their midpoint (in the frame's own luma
    // scale, limited range for YUV).
    const bool yuv = std::string(fc.format) == "I420" || std::string(fc.format) == "NV12" ||
                     std::string(fc.format) == "YUY2";
    const double low = yuv ? std::lround(16 + 219.0 / 255 * 30) : 30;
    const double high = yuv ? std::lround(16 + 219.0 / 255 * 200) : 200;
    EXPECT_NEAR(threshold, 0.5 * (low + high), 0.51);
    gst_buffer_unref(out);
    gst_harness_teardown(h);
  }
}

TEST_F(SilhouetteSegmentTest, UpstreamCapsOfferEveryInputFormatAtTheMaskSize) {
  GstHarness* h = Harness("silhouettesegment");
  gst_harness_set_sink_caps_str(h, "video/x-raw,format=GRAY8,width=641,height=241,framerate=30/1");
  GstCaps* caps = gst_pad_peer_query_caps(h->srcpad, nullptr);
  ASSERT_NE(caps, nullptr);
  ASSERT_FALSE(gst_caps_is_empty(caps));
  GstCaps* want = gst_caps_from_string(
      "video/x-raw,format={GRAY8,RGB,BGR,RGBx,BGRx,xRGB,xBGR,RGBA,BGRA,I420,NV12,YUY2},"
      "width=641,height=241,framerate=30/1");
  EXPECT_TRUE(gst_caps_is_subset(want, caps)) << gst_caps_to_string(caps);
  GstCaps* other_size = gst_caps_from_string("video/x-raw,format=I420,width=640,height=241");
  EXPECT_FALSE(gst_caps_can_intersect(other_size, caps));
  gst_caps_unref(other_size);
  gst_caps_unref(want);
  gst_caps_unref(caps);
  gst_harness_teardown(h);
}

TEST_F(SilhouetteSegmentTest, BorderTouchingAndEmptyMasksAreReportedInTheMeta) {
  const std::string caps = "video/x-raw,format=BGRx,width=160,height=120,framerate=25/1";
  GstHarness* h = Harness("silhouettesegment blur=0 open=0 close=0", caps);
  const cv::Rect cut(0, 40, 30, 20);
  GstBuffer* out = gst_harness_push_and_pull(
      h, MakeFrame(caps, [&](int x, int y) {
        return cut.contains({x, y}) ? cv::Vec3b(220, 220, 220) : cv::Vec3b(20, 20, 20);
      }));
  ASSERT_NE(out, nullptr);
  GstVideoRegionOfInterestMeta* roi = nullptr;
  const GstStructure* param = SilhouetteParam(out, &roi);
  ASSERT_NE(param, nullptr);
  gboolean touches = FALSE;
  ASSERT_TRUE(gst_structure_get_boolean(param, "touches-border", &touches));
  EXPECT_TRUE(touches);
  EXPECT_EQ(roi->x, 0u);
  EXPECT_EQ(roi->w, 30u);
  gst_buffer_unref(out);

  // method=fixed above every level: nothing is object; the ROI is 0x0.
  // Properties change while playing (h->element is the parsed bin).
  GstElement* segment = gst_harness_find_element(h, "silhouettesegment");
  ASSERT_NE(segment, nullptr);
  gst_util_set_object_arg(G_OBJECT(segment), "method", "fixed");
  g_object_set(segment, "threshold", 250.0, NULL);
  gst_object_unref(segment);
  out = gst_harness_push_and_pull(h, MakeFrame(caps, TwoLevel));
  ASSERT_NE(out, nullptr);
  param = SilhouetteParam(out, &roi);
  ASSERT_NE(param, nullptr);
  int area = -1;
  double threshold = 0;
  ASSERT_TRUE(gst_structure_get_int(param, "area", &area));
  ASSERT_TRUE(gst_structure_get_double(param, "threshold", &threshold));
  EXPECT_EQ(area, 0);
  EXPECT_DOUBLE_EQ(threshold, 250.0);
  EXPECT_EQ(roi->w, 0u);
  EXPECT_EQ(roi->h, 0u);
  EXPECT_EQ(cv::countNonZero(MaskOf(h, out)), 0);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}

// Reads every property but soft-edges of a silhouettesegment.
void GetSegmentProperties(GstElement* e, int* method, double* threshold, int* blur, int* open,
                          int* close, gboolean* keep, gboolean* fill, gboolean* invert,
                          gchar** background, int* learn, double* noise) {
  g_object_get(e, "method", method, "threshold", threshold, "blur", blur, "open", open, "close",
               close, "keep-largest", keep, "fill-holes", fill, "invert", invert, "background",
               background, "learn-background", learn, "noise-factor", noise, NULL);
}

TEST_F(SilhouetteSegmentTest, PropertiesRoundTrip) {
  GstElement* e = gst_element_factory_make("silhouettesegment", nullptr);
  ASSERT_NE(e, nullptr);
  // Defaults.
  int blur = 0, open = 0, close = 0, learn = -1, method = -1;
  double threshold = 0, noise = 0;
  gboolean keep = TRUE, fill = TRUE, invert = TRUE;
  gchar* background = reinterpret_cast<gchar*>(1);
  GetSegmentProperties(e, &method, &threshold, &blur, &open, &close, &keep, &fill, &invert,
                       &background, &learn, &noise);
  EXPECT_EQ(method, 0);
  EXPECT_DOUBLE_EQ(threshold, 128.0);
  EXPECT_EQ(blur, 5);
  EXPECT_EQ(open, 5);
  EXPECT_EQ(close, 5);
  EXPECT_FALSE(keep);
  EXPECT_FALSE(fill);
  EXPECT_FALSE(invert);
  EXPECT_EQ(background, nullptr);
  EXPECT_EQ(learn, 0);
  EXPECT_DOUBLE_EQ(noise, 4.0);
  gboolean qos = TRUE;
  g_object_get(e, "qos", &qos, NULL);
  EXPECT_FALSE(qos) << "a late view is still part of a measurement";

  gst_util_set_object_arg(G_OBJECT(e), "method", "otsu");
  g_object_set(e, "threshold", 42.5, "blur", 7, "open", 3, "close", 9, "keep-largest", TRUE,
               "fill-holes", TRUE, "invert", TRUE, "background", "/belt/cam0.png",
               "learn-background", 12, "noise-factor", 6.0, NULL);
  GetSegmentProperties(e, &method, &threshold, &blur, &open, &close, &keep, &fill, &invert,
                       &background, &learn, &noise);
  EXPECT_EQ(method, 1);
  EXPECT_DOUBLE_EQ(threshold, 42.5);
  EXPECT_EQ(blur, 7);
  EXPECT_EQ(open, 3);
  EXPECT_EQ(close, 9);
  EXPECT_TRUE(keep);
  EXPECT_TRUE(fill);
  EXPECT_TRUE(invert);
  EXPECT_STREQ(background, "/belt/cam0.png");
  g_free(background);
  EXPECT_EQ(learn, 12);
  EXPECT_DOUBLE_EQ(noise, 6.0);
  gst_util_set_object_arg(G_OBJECT(e), "method", "fixed");
  g_object_get(e, "method", &method, NULL);
  EXPECT_EQ(method, 2);

  // The enum is a documented plugin API type with the nicks users type.
  GParamSpec* spec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), "method");
  ASSERT_NE(spec, nullptr);
  EXPECT_STREQ(g_type_name(spec->value_type), "GstMcVolumeSilhouetteSegmentMethod");
  EXPECT_TRUE(gst_type_is_plugin_api(spec->value_type, nullptr));
  GEnumClass* klass = static_cast<GEnumClass*>(g_type_class_ref(spec->value_type));
  EXPECT_NE(g_enum_get_value_by_nick(klass, "iterative"), nullptr);
  EXPECT_NE(g_enum_get_value_by_nick(klass, "otsu"), nullptr);
  EXPECT_NE(g_enum_get_value_by_nick(klass, "fixed"), nullptr);
  g_type_class_unref(klass);
  // The reference can only change when stopped.
  spec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), "background");
  EXPECT_TRUE(spec->flags & GST_PARAM_MUTABLE_READY);
  gst_object_unref(e);
}

// The error's message itself names the file and what is wrong with it.
TEST_F(SilhouetteSegmentTest, MissingBackgroundFileFailsTheStateChangeNamingTheFile) {
  const std::string not_image = std::string(g_get_tmp_dir()) + "/silhouettesegment-test-" +
                                std::to_string(getpid()) + ".png";
  {
    FILE* f = fopen(not_image.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    fputs("not a picture of the belt\n", f);
    fclose(f);
  }
  const std::pair<std::string, std::string> cases[] = {
      {"/nonexistent/belt/empty_cam3.png", "No such file"},
      {not_image, "not an image"},
  };
  for (const auto& [path, why] : cases) {
    GstElement* e = gst_element_factory_make("silhouettesegment", nullptr);
    ASSERT_NE(e, nullptr);
    GstBus* bus = gst_bus_new();
    gst_element_set_bus(e, bus);
    g_object_set(e, "background", path.c_str(), NULL);
    EXPECT_EQ(gst_element_set_state(e, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
    GstMessage* msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
    ASSERT_NE(msg, nullptr);
    GError* err = nullptr;
    gchar* debug = nullptr;
    gst_message_parse_error(msg, &err, &debug);
    EXPECT_TRUE(g_error_matches(err, GST_RESOURCE_ERROR, GST_RESOURCE_ERROR_OPEN_READ));
    EXPECT_NE(std::string(err->message).find(path), std::string::npos) << err->message;
    EXPECT_NE(std::string(err->message).find(why), std::string::npos) << err->message;
    g_error_free(err);
    g_free(debug);
    gst_message_unref(msg);
    gst_element_set_state(e, GST_STATE_NULL);
    gst_element_set_bus(e, nullptr);
    gst_object_unref(bus);
    gst_object_unref(e);
  }
  remove(not_image.c_str());
}

// Belt (neutral, noisy), an orange disc with a dark underside, and a dark
// neutral shadow beside it: the reference path must keep the disc whole and
// leave the shadow out, in colour and in YUV.
struct BeltScene {
  cv::Mat background, frame, truth, shadow;
};

BeltScene MakeBeltScene(int w, int h, unsigned seed) {
  BeltScene s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.2);
  s.background.create(h, w, CV_8UC3);
  s.frame.create(h, w, CV_8UC3);
  s.truth = cv::Mat::zeros(h, w, CV_8UC1);
  s.shadow = cv::Mat::zeros(h, w, CV_8UC1);
  const cv::Point2d c(w * 0.4, h * 0.45);
  const double r = h * 0.2;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      cv::Vec3d belt(41, 40, 40), px = belt;
      const double ds = std::hypot(x - c.x - r * 0.9, (y - c.y - r * 0.6) * 1.5);
      if (ds < r) {
        px *= 0.1 + 0.9 * (ds / r) * (ds / r);
      }
      const double db = std::hypot(x - c.x, y - c.y);
      if (db <= r) {
        px = cv::Vec3d(30, 95, 175) * (0.1 + 0.9 * (c.y + r - y) / (2 * r));
        s.truth.at<uint8_t>(y, x) = 255;
      } else if (ds < 0.8 * r && db > r + 2) {
        s.shadow.at<uint8_t>(y, x) = 255;
      }
      for (int k = 0; k < 3; ++k) {
        s.frame.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uint8_t>(px[k] + noise(rng));
        s.background.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uint8_t>(belt[k] + noise(rng));
      }
    }
  return s;
}

double IoU(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat i, u;
  cv::bitwise_and(a != 0, b != 0, i);
  cv::bitwise_or(a != 0, b != 0, u);
  return static_cast<double>(cv::countNonZero(i)) / std::max(1, cv::countNonZero(u));
}

TEST_F(SilhouetteSegmentTest, BackgroundFileKeepsTheObjectAndDropsTheShadow) {
  const BeltScene scene = MakeBeltScene(321, 240, 4);
  const std::string path = TempFile("empty_belt.png");
  ASSERT_TRUE(cv::imwrite(path, scene.background));
  for (const char* format : {"BGRx", "RGB", "I420", "NV12", "YUY2"}) {
    SCOPED_TRACE(format);
    const std::string caps = std::string("video/x-raw,format=") + format +
                             ",width=321,height=240,framerate=10/1";
    GstHarness* h = Harness("silhouettesegment background=\"" + path + "\"", caps);
    GstBuffer* out = gst_harness_push_and_pull(
        h, MakeFrame(caps, [&](int x, int y) { return scene.frame.at<cv::Vec3b>(y, x); }));
    ASSERT_NE(out, nullptr);
    const cv::Mat mask = MaskOf(h, out);
    EXPECT_GT(IoU(mask, scene.truth), 0.96);
    cv::Mat in_shadow;
    cv::bitwise_and(mask, scene.shadow, in_shadow);
    EXPECT_LT(cv::countNonZero(in_shadow), 10) << "shadow pixels taken for object";
    gst_buffer_unref(out);
    gst_harness_teardown(h);
  }
}

TEST_F(SilhouetteSegmentTest, BackgroundOfAnotherSizeIsAnError) {
  const std::string path = TempFile("small_belt.png");
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(80, 100, CV_8UC3, cv::Scalar(40, 40, 40))));
  GstElement* e = gst_element_factory_make("silhouettesegment", nullptr);
  g_object_set(e, "background", path.c_str(), NULL);
  GstBus* bus = gst_bus_new();
  gst_element_set_bus(e, bus);
  GstHarness* h = gst_harness_new_with_element(e, "sink", "src");
  const std::string caps = "video/x-raw,format=BGRx,width=160,height=120,framerate=25/1";
  gst_harness_set_src_caps_str(h, caps.c_str());
  EXPECT_NE(gst_harness_push(h, MakeFrame(caps, TwoLevel)), GST_FLOW_OK);
  GstMessage* msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
  ASSERT_NE(msg, nullptr);
  GError* err = nullptr;
  gst_message_parse_error(msg, &err, nullptr);
  EXPECT_NE(std::string(err->message).find(path), std::string::npos) << err->message;
  EXPECT_NE(std::string(err->message).find("100x80"), std::string::npos) << err->message;
  g_error_free(err);
  gst_message_unref(msg);
  gst_harness_teardown(h);
  // The bus still queues the element's other messages, each holding a ref of
  // the element, which holds the bus: unset it, or neither is ever freed.
  gst_element_set_bus(e, nullptr);
  gst_object_unref(bus);
  gst_object_unref(e);
}

TEST_F(SilhouetteSegmentTest, LearnsTheBeltFromTheFirstFrames) {
  const std::string caps = "video/x-raw,format=BGR,width=200,height=150,framerate=25/1";
  GstHarness* h = Harness("silhouettesegment learn-background=3", caps);
  for (unsigned i = 0; i < 3; ++i) {
    const BeltScene empty = MakeBeltScene(200, 150, 10 + i);
    GstBuffer* out = gst_harness_push_and_pull(
        h, MakeFrame(caps, [&](int x, int y) { return empty.background.at<cv::Vec3b>(y, x); }));
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(cv::countNonZero(MaskOf(h, out)), 0);
    GstVideoRegionOfInterestMeta* roi = nullptr;
    const GstStructure* param = SilhouetteParam(out, &roi);
    ASSERT_NE(param, nullptr);
    gboolean learning = FALSE;
    ASSERT_TRUE(gst_structure_get_boolean(param, "learning", &learning));
    EXPECT_TRUE(learning);
    gst_buffer_unref(out);
  }
  const BeltScene scene = MakeBeltScene(200, 150, 20);
  GstBuffer* out = gst_harness_push_and_pull(
      h, MakeFrame(caps, [&](int x, int y) { return scene.frame.at<cv::Vec3b>(y, x); }));
  ASSERT_NE(out, nullptr);
  const cv::Mat mask = MaskOf(h, out);
  EXPECT_GT(IoU(mask, scene.truth), 0.96);
  GstVideoRegionOfInterestMeta* roi = nullptr;
  const GstStructure* param = SilhouetteParam(out, &roi);
  ASSERT_NE(param, nullptr);
  gboolean learning = TRUE;
  ASSERT_TRUE(gst_structure_get_boolean(param, "learning", &learning));
  EXPECT_FALSE(learning);
  const cv::Rect box = cv::boundingRect(mask);
  EXPECT_EQ(static_cast<int>(roi->x), box.x);
  EXPECT_EQ(static_cast<int>(roi->w), box.width);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}

}  // namespace

namespace {

// The input format a source that offers both grey and colour settles on.
std::string NegotiatedInput(const std::string& segment) {
  const std::string desc = "videotestsrc num-buffers=1 ! video/x-raw,width=64,height=48 ! " +
                           segment + " name=seg ! fakesink";
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "");
  if (!pipe) return "";
  EXPECT_NE(gst_element_set_state(pipe, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
  gst_element_get_state(pipe, nullptr, nullptr, 10 * GST_SECOND);
  GstElement* seg = gst_bin_get_by_name(GST_BIN(pipe), "seg");
  GstPad* pad = gst_element_get_static_pad(seg, "sink");
  GstCaps* caps = gst_pad_get_current_caps(pad);
  std::string format;
  if (caps) format = gst_structure_get_string(gst_caps_get_structure(caps, 0), "format");
  if (caps) gst_caps_unref(caps);
  gst_object_unref(pad);
  gst_object_unref(seg);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
  return format;
}

}  // namespace

// With an empty-belt reference the element needs chroma (a dark part of the
// object is told from a shadow by it), so a source that can give colour or
// grey gives colour; without one the paper's threshold needs only grey.
TEST_F(SilhouetteSegmentTest, AReferenceAsksUpstreamForColourBeforeGrey) {
  EXPECT_NE(NegotiatedInput("silhouettesegment learn-background=1"), "GRAY8");
  EXPECT_NE(NegotiatedInput("silhouettesegment learn-background=1"), "");
  EXPECT_EQ(NegotiatedInput("silhouettesegment"), "GRAY8");
}

// Grey frames against a reference lose the object's dark parts (only a
// brightening counts): allowed, but the element says so on the bus; with
// colour, or grey without a reference, it says nothing.
TEST_F(SilhouetteSegmentTest, GreyFramesWithAReferenceWarnOnTheBus) {
  struct Case {
    const char* format;
    int learn_background;
    bool warns;
  };
  for (const Case& c : {Case{"GRAY8", 2, true}, Case{"BGRx", 2, false}, Case{"GRAY8", 0, false}}) {
    SCOPED_TRACE(std::string(c.format) + " learn-background=" + std::to_string(c.learn_background));
    GstElement* seg = gst_element_factory_make("silhouettesegment", nullptr);
    ASSERT_NE(seg, nullptr);
    g_object_set(seg, "learn-background", c.learn_background, NULL);
    GstBus* bus = gst_bus_new();
    gst_element_set_bus(seg, bus);
    GstHarness* h = gst_harness_new_with_element(seg, "sink", "src");
    const std::string caps = std::string("video/x-raw,format=") + c.format +
                             ",width=160,height=120,framerate=25/1";
    gst_harness_set_src_caps_str(h, caps.c_str());
    GstBuffer* out = gst_harness_push_and_pull(h, MakeFrame(caps, TwoLevel));
    ASSERT_NE(out, nullptr);
    gst_buffer_unref(out);
    GstMessage* msg = gst_bus_pop_filtered(bus, GST_MESSAGE_WARNING);
    EXPECT_EQ(msg != nullptr, c.warns);
    if (msg) {
      GError* err = nullptr;
      gst_message_parse_warning(msg, &err, nullptr);
      EXPECT_NE(std::string(err->message).find("Grey input"), std::string::npos) << err->message;
      g_error_free(err);
      gst_message_unref(msg);
    }
    gst_harness_teardown(h);
    gst_element_set_bus(seg, nullptr);
    gst_object_unref(bus);
    gst_object_unref(seg);
  }
}

namespace {

// soft-edges: off by default (0/255 masks); on, the outline carries partial
// coverage and the pixels >= 128 are exactly the hard mask.
TEST_F(SilhouetteSegmentTest, SoftEdgesCarryCoverageAlongTheOutline) {
  GstElement* probe = gst_element_factory_make("silhouettesegment", nullptr);
  gboolean soft = TRUE;
  g_object_get(probe, "soft-edges", &soft, NULL);
  EXPECT_FALSE(soft);
  gst_object_unref(probe);

  const std::string caps = "video/x-raw,format=BGR,width=200,height=150,framerate=25/1";
  const BeltScene scene = MakeBeltScene(200, 150, 30);
  cv::Mat masks[2];
  for (int on = 0; on < 2; ++on) {
    GstHarness* h = Harness(
        std::string("silhouettesegment learn-background=1 soft-edges=") + (on ? "true" : "false"),
        caps);
    GstBuffer* out = gst_harness_push_and_pull(
        h, MakeFrame(caps, [&](int x, int y) { return scene.background.at<cv::Vec3b>(y, x); }));
    ASSERT_NE(out, nullptr);
    gst_buffer_unref(out);
    out = gst_harness_push_and_pull(
        h, MakeFrame(caps, [&](int x, int y) { return scene.frame.at<cv::Vec3b>(y, x); }));
    ASSERT_NE(out, nullptr);
    masks[on] = MaskOf(h, out);
    gst_buffer_unref(out);
    gst_harness_teardown(h);
  }
  EXPECT_EQ(cv::countNonZero((masks[0] > 0) & (masks[0] < 255)), 0);
  EXPECT_GT(cv::countNonZero((masks[1] > 0) & (masks[1] < 255)), 0);
  EXPECT_EQ(cv::countNonZero((masks[1] >= 128) != (masks[0] != 0)), 0);
}

}  // namespace
