// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// GstHarness tests of mcvolume: caps, properties, child proxy, the three
// outputs (message, meta, JSON) agreeing, frame matching by running time,
// and bad input failing cleanly with errors that name the pad, file and key.
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/calibration.h"
#include <gst/mcvolume/gstmcvolumemeta.h>
#include "mcvolume_harness.h"
#include "render/renderer.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace mcvtest;

class McVolume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }
};

TEST_F(McVolume, DefaultsAndProperties) {
  GstElement* e = gst_element_factory_make("mcvolume", nullptr);
  ASSERT_NE(e, nullptr) << "mcvolume not found on the private registry";
  guint64 points = 0, seed = 1;
  gint sampler = -1, bounds = -1;
  gdouble adjustment = 0;
  gboolean post = FALSE;
  g_object_get(e, "points", &points, "seed", &seed, "sampler", &sampler, "bounds", &bounds,
               "adjustment", &adjustment, "post-messages", &post, nullptr);
  EXPECT_EQ(points, 100000u);
  EXPECT_EQ(seed, 0u);
  EXPECT_EQ(sampler, 1);  // sobol
  EXPECT_EQ(bounds, 1);   // tight
  EXPECT_EQ(adjustment, 1.0);
  EXPECT_TRUE(post);
  g_object_set(e, "points", (guint64)5000, "adjustment", 0.95, nullptr);
  g_object_get(e, "points", &points, "adjustment", &adjustment, nullptr);
  EXPECT_EQ(points, 5000u);
  EXPECT_EQ(adjustment, 0.95);
  gst_object_unref(e);
}

TEST_F(McVolume, ChildProxySetsPadPropertiesFromParseLaunch) {
  const std::string file = BallMasks().rig_file;
  GError* err = nullptr;
  const std::string desc = "mcvolume name=m sink_0::calibration=" + file +
                           " sink_1::role=top ! fakesink "
                           "fakesrc ! m.sink_0 fakesrc ! m.sink_1";
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  ASSERT_NE(pipe, nullptr) << (err ? err->message : "");
  ASSERT_EQ(err, nullptr) << err->message;
  ASSERT_TRUE(GST_IS_BIN(pipe));
  GstElement* m = gst_bin_get_by_name(GST_BIN(pipe), "m");
  gchar* calibration = nullptr;
  gint role = -1;
  gst_child_proxy_get(GST_CHILD_PROXY(m), "sink_0::calibration", &calibration, "sink_1::role",
                      &role, nullptr);
  EXPECT_STREQ(calibration, file.c_str());
  EXPECT_EQ(role, 1);  // top
  g_free(calibration);
  EXPECT_EQ(gst_child_proxy_get_children_count(GST_CHILD_PROXY(m)), 2u);
  gst_object_unref(m);
  gst_object_unref(pipe);
}

TEST_F(McVolume, MessageMetaAndJsonAgree) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=20000 seed=7");
  rig.Attach(b.masks, 5);
  PushSet(rig, b.masks, 0);

  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  const std::string json = JsonOf(out);
  EXPECT_EQ(json.back(), '\n');
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  ASSERT_NE(meta, nullptr);

  GstMessage* msg = nullptr;
  for (;;) {
    msg = rig.Pop(GST_MESSAGE_ELEMENT);
    ASSERT_NE(msg, nullptr) << "no mcvolume message on the bus";
    if (gst_message_has_name(msg, "mcvolume")) break;
    gst_message_unref(msg);
  }
  const GstStructure* s = gst_message_get_structure(msg);
  double volume = 0, se = 0;
  guint64 points = 0, hits = 0;
  gboolean complete = FALSE;
  guint views = 0;
  ASSERT_TRUE(gst_structure_get(s, "volume", G_TYPE_DOUBLE, &volume, "stderr", G_TYPE_DOUBLE, &se,
                                "points", G_TYPE_UINT64, &points, "hits", G_TYPE_UINT64, &hits,
                                "complete", G_TYPE_BOOLEAN, &complete, "views", G_TYPE_UINT, &views,
                                nullptr));
  EXPECT_TRUE(complete);
  EXPECT_EQ(views, 5u);
  EXPECT_GE(points, 20000u);
  EXPECT_DOUBLE_EQ(meta->volume, volume);
  EXPECT_DOUBLE_EQ(meta->stderr_, se);
  EXPECT_EQ(meta->points, points);
  EXPECT_EQ(meta->hits, hits);
  EXPECT_TRUE(meta->complete);
  const mcv::MeasurementRecord record = RecordOf(json);
  EXPECT_EQ(record.volume_cm3(), volume);
  EXPECT_EQ(record.stderr_cm3(), se);
  EXPECT_EQ(record.estimate.hits, hits);
  const GValue* box = gst_structure_get_value(s, "box");
  ASSERT_TRUE(box && GST_VALUE_HOLDS_ARRAY(box));
  ASSERT_EQ(gst_value_array_get_size(box), 6u);
  for (int i = 0; i < 6; ++i)
    EXPECT_DOUBLE_EQ(g_value_get_double(gst_value_array_get_value(box, i)), meta->box[i]);
  // The ball rests on the belt inside the box.
  EXPECT_LE(meta->box[4], 0.0 + 1e-9);
  EXPECT_GE(meta->box[5], 73.6);
  // A five-view visual hull of a sphere is larger than the sphere (208.75
  // cm^3): by at least 3 standard errors.
  EXPECT_GT(volume - 3 * se, 208.75);
  gst_message_unref(msg);
  gst_buffer_unref(out);
}

TEST_F(McVolume, AdjustmentScalesVolumeAndError) {
  const Masks& b = BallMasks();
  double volume[2], se[2], raw[2];
  const double adjustment[2] = {1.0, 0.9};
  for (int k = 0; k < 2; ++k) {
    Rig rig(
        5, "rig=" + b.rig_file + " points=5000 seed=3 adjustment=" + std::to_string(adjustment[k]));
    rig.Attach(b.masks, 5);
    PushSet(rig, b.masks, 0);
    GstBuffer* out = gst_harness_pull(rig.h(0));
    ASSERT_NE(out, nullptr);
    GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
    volume[k] = meta->volume;
    se[k] = meta->stderr_;
    raw[k] = meta->raw_volume;
    gst_buffer_unref(out);
  }
  EXPECT_DOUBLE_EQ(raw[0], raw[1]);  // same seed, same points
  EXPECT_NEAR(volume[1], 0.9 * volume[0], 1e-9 * volume[0]);
  EXPECT_NEAR(se[1], 0.9 * se[0], 1e-9 * se[0]);
}

TEST_F(McVolume, EmptySilhouetteGivesIncompleteZero) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=5000");
  rig.Attach();
  std::vector<cv::Mat> masks = b.masks;
  masks[2] = cv::Mat(masks[2].size(), CV_8UC1, cv::Scalar(0));  // a new buffer, not the shared one
  rig.SetMaskCaps(masks, 5);
  PushSet(rig, masks, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  EXPECT_FALSE(meta->complete);
  EXPECT_EQ(meta->volume, 0.0);
  const std::string json = JsonOf(out);
  EXPECT_NE(json.find("\"incomplete-views\":[\"sink_2\"]"), std::string::npos) << json;
  gst_buffer_unref(out);
}

TEST_F(McVolume, BorderCutSilhouetteIsFlaggedIncomplete) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=5000");
  rig.Attach();
  std::vector<cv::Mat> masks = b.masks;
  masks[1] = masks[1].clone();
  const cv::Rect r = cv::boundingRect(masks[1]);
  masks[1].row(0).setTo(0);
  cv::rectangle(masks[1], cv::Rect(r.x, 0, r.width, r.y + 1), cv::Scalar(255), cv::FILLED);
  rig.SetMaskCaps(masks, 5);
  PushSet(rig, masks, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  EXPECT_FALSE(meta->complete);
  EXPECT_GT(meta->volume, 0.0) << JsonOf(out);  // measured, but flagged
  gst_buffer_unref(out);
}

TEST_F(McVolume, FramesMatchByRunningTime) {
  const Masks& b = BallMasks();
  Rig rig(2, "rig=" + b.rig_file + " points=2000");
  rig.Attach();
  std::vector<cv::Mat> two = {b.masks[0], b.masks[1]};
  rig.SetMaskCaps(two, 2);
  const GstClockTime frame = GST_SECOND / 30;
  // sink_0 starts one frame earlier: its first frame has no partner. (An
  // aggregator pad holds one frame, so the pushes alternate.)
  ASSERT_EQ(gst_harness_push(rig.h(0), MaskBuffer(two[0], 0, frame)), GST_FLOW_OK);
  for (int k = 1; k < 3; ++k) {
    ASSERT_EQ(gst_harness_push(rig.h(1), MaskBuffer(two[1], k * frame + frame / 10, frame)),
              GST_FLOW_OK);
    ASSERT_EQ(gst_harness_push(rig.h(0), MaskBuffer(two[0], k * frame, frame)), GST_FLOW_OK);
  }
  for (int k = 1; k < 3; ++k) {
    GstBuffer* out = gst_harness_pull(rig.h(0));
    ASSERT_NE(out, nullptr);
    GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
    // The set is anchored at its newest frame (sink_1's, a tenth of a frame late).
    EXPECT_EQ(meta->running_time, k * frame + frame / 10);
    EXPECT_TRUE(meta->complete);
    gst_buffer_unref(out);
  }
  EXPECT_EQ(gst_harness_buffers_in_queue(rig.h(0)), 0u);
}

TEST_F(McVolume, PadWithoutCalibrationFailsNamingThePad) {
  GstElement* e = gst_element_factory_make("mcvolume", nullptr);
  GstBus* bus = gst_bus_new();
  gst_element_set_bus(e, bus);
  GstPad* p0 = gst_element_request_pad_simple(e, "sink_%u");
  GstPad* p1 = gst_element_request_pad_simple(e, "sink_%u");
  g_object_set(p0, "calibration", BallMasks().rig_file.c_str(), nullptr);
  const std::string text = StartError(e, bus);
  // sink_0 got a rig file where a one-camera file belongs; it is named first.
  EXPECT_NE(text.find("sink_0"), std::string::npos) << text;
  EXPECT_NE(text.find(BallMasks().rig_file), std::string::npos) << text;

  // With a valid file on sink_0, the error names sink_1.
  const std::string cam0 = TempFile("cam0.yml", "");
  mcv::SaveCamera(cam0, BallMasks().rig[0]);
  g_object_set(p0, "calibration", cam0.c_str(), nullptr);
  const std::string text1 = StartError(e, bus);
  EXPECT_NE(text1.find("sink_1 has no calibration"), std::string::npos) << text1;
  gst_element_release_request_pad(e, p0);
  gst_element_release_request_pad(e, p1);
  gst_object_unref(p0);
  gst_object_unref(p1);
  gst_element_set_bus(e, nullptr);
  gst_object_unref(bus);
  gst_object_unref(e);
}

TEST_F(McVolume, MalformedCalibrationNamesFileAndKey) {
  const std::string bad = TempFile(
      "bad.yml",
      "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\n"
      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
      "   dt: d\n   data: [ 1000., 0., 640., 0., 1000., 360., 0., 0., 1. ]\n"
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n"
      "   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n"
      "rotation_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
      "   dt: d\n   data: [ 1., 0., 0., 0., 2., 0., 0., 0., 1. ]\n"
      "translation_vector: !!opencv-matrix\n   rows: 3\n   cols: 1\n"
      "   dt: d\n   data: [ 0., 0., 500. ]\n");
  const std::string missing = TempFile("missing.yml", "%YAML:1.0\n---\nimage_width: 1280\n");
  const std::string unreadable = TempFile("garbage.yml", "this is : not [ yaml");
  for (const auto& [file, key] : {std::pair<std::string, std::string>(bad, "rotation_matrix"),
                                  {missing, "image_height"},
                                  {unreadable, ""},
                                  {"/nonexistent/cam.yml", ""}}) {
    GstElement* e = gst_element_factory_make("mcvolume", nullptr);
    GstBus* bus = gst_bus_new();
    gst_element_set_bus(e, bus);
    GstPad* p0 = gst_element_request_pad_simple(e, "sink_%u");
    GstPad* p1 = gst_element_request_pad_simple(e, "sink_%u");
    g_object_set(p0, "calibration", file.c_str(), nullptr);
    g_object_set(p1, "calibration", file.c_str(), nullptr);
    const std::string text = StartError(e, bus);
    EXPECT_NE(text.find("sink_0"), std::string::npos) << text;
    EXPECT_NE(text.find(file), std::string::npos) << text;
    if (!key.empty()) {
      EXPECT_NE(text.find("'" + key + "'"), std::string::npos) << text;
    }
    gst_object_unref(p0);
    gst_object_unref(p1);
    gst_element_set_bus(e, nullptr);
    gst_object_unref(bus);
    gst_object_unref(e);
  }
}

TEST_F(McVolume, FewerThanTwoPadsFails) {
  GstElement* e = gst_element_factory_make("mcvolume", nullptr);
  GstBus* bus = gst_bus_new();
  gst_element_set_bus(e, bus);
  GstPad* p0 = gst_element_request_pad_simple(e, "sink_%u");
  g_object_set(e, "rig", BallMasks().rig_file.c_str(), nullptr);
  const std::string text = StartError(e, bus);
  EXPECT_NE(text.find("at least two sink pads, has 1"), std::string::npos) << text;
  gst_object_unref(p0);
  gst_element_set_bus(e, nullptr);
  gst_object_unref(bus);
  gst_object_unref(e);
}

TEST_F(McVolume, SubpixelWithoutSoftMasksFailsNamingBoth) {
  GstElement* e = gst_element_factory_make("mcvolume", nullptr);
  gboolean soft = TRUE;
  guint subpixel = 0;
  g_object_get(e, "soft-masks", &soft, "subpixel", &subpixel, nullptr);
  EXPECT_FALSE(soft);
  EXPECT_EQ(subpixel, 1u);
  GstBus* bus = gst_bus_new();
  gst_element_set_bus(e, bus);
  GstPad* p0 = gst_element_request_pad_simple(e, "sink_%u");
  GstPad* p1 = gst_element_request_pad_simple(e, "sink_%u");
  g_object_set(e, "rig", BallMasks().rig_file.c_str(), "subpixel", 4u, nullptr);
  const std::string text = StartError(e, bus);
  EXPECT_NE(text.find("subpixel is 4 but soft-masks is false"), std::string::npos) << text;
  gst_object_unref(p0);
  gst_object_unref(p1);
  gst_element_set_bus(e, nullptr);
  gst_object_unref(bus);
  gst_object_unref(e);
}

TEST_F(McVolume, MaskSizeDifferentFromCalibrationIsAnError) {
  const Masks& b = BallMasks();
  Rig rig(2, "rig=" + b.rig_file);
  rig.Attach();
  gst_harness_set_src_caps_str(rig.h(0), MaskCaps(1280, 720).c_str());
  gst_harness_set_src_caps_str(rig.h(1), MaskCaps(640, 480).c_str());
  GstMessage* msg = rig.Pop(GST_MESSAGE_ERROR);
  ASSERT_NE(msg, nullptr);
  const std::string text = ErrorText(msg);
  EXPECT_NE(text.find("sink_1"), std::string::npos) << text;
  EXPECT_NE(text.find("640x480"), std::string::npos) << text;
  EXPECT_NE(text.find("1280x720"), std::string::npos) << text;
  EXPECT_NE(text.find(b.rig_file), std::string::npos) << text;
  gst_message_unref(msg);
}

TEST_F(McVolume, InlineCalibrationTakesImageSizeFromCaps) {
  const Masks& b = BallMasks();
  std::string props = "points=5000 seed=2";
  Rig rig(2, props);
  for (int i = 0; i < 2; ++i) SetInlineCalibration(rig.pad(i), b.rig[i]);
  rig.Attach(b.masks, 2);
  PushSet(rig, {b.masks[0], b.masks[1]}, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  ASSERT_NE(meta, nullptr);
  EXPECT_TRUE(meta->complete);
  // Two views: the visual hull of the ball is larger than the ball.
  EXPECT_GT(meta->volume, 208.75);
  gst_buffer_unref(out);
}

}  // namespace

namespace {

// Live sources on a GstTestClock: a set waits for its frames until the
// aggregator's latency passes, then is measured from the views present.
TEST_F(McVolume, LateCameraNeverBlocksTheOthers) {
  const Masks& b = BallMasks();
  const GstClockTime frame = GST_SECOND / 30;
  Rig rig(3, "rig=" + b.rig_file + " points=2000 latency=10000000");
  rig.Attach();
  gst_harness_use_testclock(rig.h(0));
  rig.SetMaskCaps(b.masks, 3);
  // Set 0: every camera on time.
  PushSet(rig, {b.masks[0], b.masks[1], b.masks[2]}, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  EXPECT_TRUE(gst_buffer_get_mcvolume_meta(out)->complete);
  gst_buffer_unref(out);

  // Set 1: sink_2 is late. Once the clock passes the set's time plus the
  // latency, the set is measured from sink_0 and sink_1.
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(b.masks[i], frame, frame)), GST_FLOW_OK);
  ASSERT_TRUE(gst_harness_crank_single_clock_wait(rig.h(0)));
  out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  EXPECT_FALSE(meta->complete);
  EXPECT_EQ(meta->views, 2u);
  EXPECT_EQ(meta->running_time, frame);
  const std::string json = JsonOf(out);
  EXPECT_NE(json.find("\"missing\":[\"sink_2\"]"), std::string::npos) << json;
  gst_buffer_unref(out);

  // sink_2's frame of set 1 arrives after it was measured: it is dropped,
  // and set 2 is whole again.
  ASSERT_EQ(gst_harness_push(rig.h(2), MaskBuffer(b.masks[2], frame, frame)), GST_FLOW_OK);
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(b.masks[i], 2 * frame, frame)), GST_FLOW_OK);
  out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  meta = gst_buffer_get_mcvolume_meta(out);
  EXPECT_TRUE(meta->complete) << JsonOf(out);
  EXPECT_EQ(meta->views, 3u);
  EXPECT_EQ(meta->running_time, 2 * frame);
  gst_buffer_unref(out);
}

TEST_F(McVolume, SetsBelowMinViewsAreSkipped) {
  const Masks& b = BallMasks();
  const GstClockTime frame = GST_SECOND / 30;
  Rig rig(3, "rig=" + b.rig_file + " points=2000 latency=10000000 min-views=3");
  rig.Attach();
  gst_harness_use_testclock(rig.h(0));
  rig.SetMaskCaps(b.masks, 3);
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(b.masks[i], 0, frame)), GST_FLOW_OK);
  ASSERT_TRUE(gst_harness_crank_single_clock_wait(rig.h(0)));
  // The two-view set is not measured; the next whole set is.
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(b.masks[i], frame, frame)), GST_FLOW_OK);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  EXPECT_EQ(meta->running_time, frame);
  EXPECT_EQ(meta->views, 3u);
  gst_buffer_unref(out);
}

TEST_F(McVolume, EndedCameraIsNamedAndTheRestKeepsMeasuring) {
  const Masks& b = BallMasks();
  const GstClockTime frame = GST_SECOND / 30;
  Rig rig(3, "rig=" + b.rig_file + " points=2000");
  rig.Attach(b.masks, 3);
  PushSet(rig, {b.masks[0], b.masks[1], b.masks[2]}, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  gst_buffer_unref(out);
  ASSERT_TRUE(gst_harness_push_event(rig.h(1), gst_event_new_eos()));
  ASSERT_EQ(gst_harness_push(rig.h(0), MaskBuffer(b.masks[0], frame, frame)), GST_FLOW_OK);
  ASSERT_EQ(gst_harness_push(rig.h(2), MaskBuffer(b.masks[2], frame, frame)), GST_FLOW_OK);
  out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  EXPECT_EQ(meta->views, 2u);
  EXPECT_FALSE(meta->complete);
  EXPECT_NE(JsonOf(out).find("\"missing\":[\"sink_1\"]"), std::string::npos) << JsonOf(out);
  gst_buffer_unref(out);
  GstMessage* warning = rig.Pop(GST_MESSAGE_WARNING);
  ASSERT_NE(warning, nullptr);
  GError* err = nullptr;
  gst_message_parse_warning(warning, &err, nullptr);
  EXPECT_NE(std::string(err->message).find("sink_1"), std::string::npos) << err->message;
  g_error_free(err);
  gst_message_unref(warning);
}

}  // namespace

namespace {

// Downstream asking for video gets the operator's view: the masks tiled
// with the box drawn in, the same meta, the same bus message.
TEST_F(McVolume, AnnotatedVideoWhenDownstreamAsksForIt) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=5000 seed=4");
  rig.Attach();
  gst_harness_set_sink_caps_str(rig.h(0), "video/x-raw,format=BGRx");
  rig.SetMaskCaps(b.masks, 5);
  PushSet(rig, b.masks, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  GstCaps* caps = gst_pad_get_current_caps(rig.h(0)->sinkpad);
  ASSERT_NE(caps, nullptr);
  GstVideoInfo info;
  ASSERT_TRUE(gst_video_info_from_caps(&info, caps));
  gst_caps_unref(caps);
  EXPECT_EQ(GST_VIDEO_INFO_FORMAT(&info), GST_VIDEO_FORMAT_BGRx);
  EXPECT_EQ(info.width, 960);
  EXPECT_EQ(info.height, 360);
  EXPECT_EQ(info.fps_n, 30);
  EXPECT_EQ(gst_buffer_get_size(out), info.size);
  GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
  ASSERT_NE(meta, nullptr);
  EXPECT_TRUE(meta->complete);
  EXPECT_GT(meta->volume, 208.75);
  // The top view's tile shows the ball: white pixels at its centre, and the
  // box outline in green somewhere in the tile.
  GstVideoFrame frame;
  ASSERT_TRUE(gst_video_frame_map(&frame, &info, out, GST_MAP_READ));
  const uint8_t* data = (const uint8_t*)GST_VIDEO_FRAME_PLANE_DATA(&frame, 0);
  const int stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0);
  const cv::Rect ball = cv::boundingRect(b.masks[0]);
  const int cx = (ball.x + ball.width / 2) * 320 / 1280,
            cy = (ball.y + ball.height / 2) * 180 / 720;
  EXPECT_EQ(data[cy * stride + cx * 4 + 1], 255);
  int green = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 320; ++x) {
      const uint8_t* p = data + y * stride + x * 4;
      green += p[1] > 150 && p[0] < 140 && p[2] < 140;
    }
  EXPECT_GT(green, 50);
  gst_video_frame_unmap(&frame);
  gst_buffer_unref(out);
  GstMessage* msg = nullptr;
  while ((msg = rig.Pop(GST_MESSAGE_ELEMENT)) && !gst_message_has_name(msg, "mcvolume"))
    gst_message_unref(msg);
  ASSERT_NE(msg, nullptr);
  gst_message_unref(msg);
}

}  // namespace

namespace {

TEST_F(McVolume, TargetRelativeErrorAndCarving) {
  const Masks& b = BallMasks();
  {
    Rig rig(5, "rig=" + b.rig_file + " points=10000 target-rel-error=0.001 seed=8");
    rig.Attach(b.masks, 5);
    PushSet(rig, b.masks, 0);
    GstBuffer* out = gst_harness_pull(rig.h(0));
    ASSERT_NE(out, nullptr);
    GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
    EXPECT_LE(meta->stderr_ / meta->volume, 0.001);
    EXPECT_GT(meta->points, 10000u);  // it had to draw more than it started with
    gst_buffer_unref(out);
  }
  {
    Rig rig(5, "rig=" + b.rig_file + " method=carving voxels=50000");
    rig.Attach(b.masks, 5);
    PushSet(rig, b.masks, 0);
    GstBuffer* out = gst_harness_pull(rig.h(0));
    ASSERT_NE(out, nullptr);
    GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(out);
    EXPECT_EQ(meta->stderr_, 0.0);  // a grid count has no sampling error
    EXPECT_NEAR((double)meta->points, 50000.0, 0.1 * 50000);
    EXPECT_GT(meta->volume, 208.75);
    EXPECT_NE(JsonOf(out).find("\"sampler\":\"grid\""), std::string::npos) << JsonOf(out);
    gst_buffer_unref(out);
  }
}

}  // namespace
