// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// mcvolume under camera faults and bad input (docs/RELIABILITY.md): a lost
// frame, a camera out of step, a measurement that must stop, calibration
// that cannot be true, silhouettes that contradict the calibration, a top
// camera that ends early, a size change under inline calibration, a pad
// asked for while running. Each ends in a flagged record or a clear error,
// and the other cameras keep being measured.
#include <gst/mcvolume/gstmcvolumemeta.h>
#include "mcvolume_harness.h"

#include "core/calibration.h"
#include "render/renderer.h"

#include <gst/app/gstappsink.h>

#include <chrono>
#include <cstdlib>
#include <set>
#include <thread>

namespace {

using namespace mcvtest;

constexpr GstClockTime kFrame = GST_SECOND / 30;

class McVolumeFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }
};

// Every WARNING text on the rig's bus so far, joined.
std::string Warnings(Rig& rig) {
  std::string all;
  while (GstMessage* msg = rig.Pop(GST_MESSAGE_WARNING, 0)) {
    GError* err = nullptr;
    gchar* dbg = nullptr;
    gst_message_parse_warning(msg, &err, &dbg);
    all += std::string(err->message) + "\n";
    g_error_free(err);
    g_free(dbg);
    gst_message_unref(msg);
  }
  return all;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

GstStructure* Stats(GstElement* element) {
  GstStructure* stats = nullptr;
  g_object_get(element, "stats", &stats, nullptr);
  return stats;
}

guint64 StatU64(const GstStructure* s, const char* field) {
  guint64 v = 0;
  EXPECT_TRUE(gst_structure_get_uint64(s, field, &v)) << field;
  return v;
}

// The stats once `field` has reached `value` (they are published after the
// records are pushed), or as they are after a few seconds.
GstStructure* StatsWhen(GstElement* element, const char* field, guint64 value) {
  for (int tries = 0;; ++tries) {
    GstStructure* stats = Stats(element);
    guint64 v = 0;
    gst_structure_get_uint64(stats, field, &v);
    if (v >= value || tries == 3000) return stats;  // 30 s: sanitized builds are slow
    gst_structure_free(stats);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

const GstStructure* PadStats(const GstStructure* stats, int i) {
  const GValue* pads = gst_structure_get_value(stats, "pads");
  return gst_value_get_structure(gst_value_array_get_value(pads, i));
}

// A GAP event on one pad (the base class queues it as an empty GAP
// buffer) is that camera missing from the set, not an error.
TEST_F(McVolumeFaults, GapEventIsAMissingCamera) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=5000 seed=1");
  rig.Attach(b.masks);
  ASSERT_TRUE(gst_harness_push_event(rig.h(0), gst_event_new_gap(0, kFrame)));
  for (int i = 1; i < 5; ++i)
    ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(b.masks[i], 0, kFrame)), GST_FLOW_OK);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  const std::string json = JsonOf(out);
  EXPECT_NE(json.find("\"missing\":[\"sink_0\"]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"views\":4"), std::string::npos) << json;
  EXPECT_NE(json.find("\"complete\":false"), std::string::npos) << json;
  EXPECT_GT(RecordOf(json).volume_cm3(), 208.75);
  gst_buffer_unref(out);
  // The next set is whole again, and nothing was an error.
  PushSet(rig, b.masks, kFrame);
  out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  EXPECT_TRUE(gst_buffer_get_mcvolume_meta(out)->complete);
  gst_buffer_unref(out);
  EXPECT_EQ(rig.Pop(GST_MESSAGE_ERROR, 0), nullptr);
  GstStructure* stats = StatsWhen(rig.element(), "records", 2);
  EXPECT_EQ(StatU64(PadStats(stats, 0), "gaps"), 1u);
  EXPECT_EQ(StatU64(PadStats(stats, 0), "frames"), 1u);
  EXPECT_EQ(StatU64(PadStats(stats, 1), "frames"), 2u);
  EXPECT_EQ(StatU64(stats, "sets"), 2u);
  EXPECT_EQ(StatU64(stats, "records"), 2u);
  gst_structure_free(stats);
}

// An empty buffer, or one flagged GAP, is the same.
TEST_F(McVolumeFaults, EmptyOrGapBufferIsAMissingCamera) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=5000 seed=1");
  rig.Attach(b.masks);
  for (int k = 0; k < 2; ++k) {
    const GstClockTime pts = k * kFrame;
    for (int i = 0; i < 5; ++i) {
      GstBuffer* buf;
      if (i == 2 && k == 0) {
        buf = gst_buffer_new();
        GST_BUFFER_PTS(buf) = pts;
        GST_BUFFER_DURATION(buf) = kFrame;
      } else {
        buf = MaskBuffer(b.masks[i], pts, kFrame);
        if (i == 3 && k == 1) GST_BUFFER_FLAG_SET(buf, GST_BUFFER_FLAG_GAP);
      }
      ASSERT_EQ(gst_harness_push(rig.h(i), buf), GST_FLOW_OK);
    }
    GstBuffer* out = gst_harness_pull(rig.h(0));
    ASSERT_NE(out, nullptr);
    const std::string json = JsonOf(out);
    EXPECT_NE(json.find(k == 0 ? "\"missing\":[\"sink_2\"]" : "\"missing\":[\"sink_3\"]"),
              std::string::npos)
        << json;
    gst_buffer_unref(out);
  }
  EXPECT_EQ(rig.Pop(GST_MESSAGE_ERROR, 0), nullptr);
}

// A camera whose clock runs 10 s ahead: the others are measured without
// it, set after set, and one warning names it with its offset.
TEST_F(McVolumeFaults, CameraAheadIsNamedOnceAndTheOthersKeepMeasuring) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=3000 seed=2");
  rig.Attach(b.masks);
  // Its one frame waits for the others to reach it (a second would block,
  // as any camera's does whose frame has not been taken yet).
  ASSERT_EQ(gst_harness_push(rig.h(3), MaskBuffer(b.masks[3], 10 * GST_SECOND, kFrame)),
            GST_FLOW_OK);
  const int sets = 8;
  for (int k = 0; k < sets; ++k) {
    for (int i = 0; i < 5; ++i) {
      if (i != 3) {
        ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(b.masks[i], k * kFrame, kFrame)),
                  GST_FLOW_OK);
      }
    }
    GstBuffer* out = gst_harness_pull(rig.h(0));
    ASSERT_NE(out, nullptr) << "set " << k;
    const std::string json = JsonOf(out);
    EXPECT_NE(json.find("\"missing\":[\"sink_3\"]"), std::string::npos) << json;
    EXPECT_NE(json.find("\"set\":" + std::to_string(k) + ","), std::string::npos) << json;
    gst_buffer_unref(out);
  }
  const std::string warnings = Warnings(rig);
  EXPECT_EQ(Count(warnings, "sink_3 is out of step"), 1u) << warnings;
  // Said when the episode is three sets old: 10 s less those two frames.
  const size_t at = warnings.find("its frames are ");
  ASSERT_NE(at, std::string::npos) << warnings;
  const double ahead = std::strtod(warnings.c_str() + at + 15, nullptr);
  EXPECT_NEAR(ahead, 10.0 - 2.0 / 30, 0.0015) << warnings;
  EXPECT_NE(warnings.find("s ahead of the other cameras"), std::string::npos) << warnings;
  EXPECT_EQ(Count(warnings, "is out of step"), 1u) << warnings;
  GstStructure* stats = StatsWhen(rig.element(), "sets", sets);
  EXPECT_EQ(StatU64(stats, "sets"), (guint64)sets);
  EXPECT_EQ(StatU64(PadStats(stats, 3), "missing"), (guint64)sets);
  gboolean out_of_step = FALSE;
  EXPECT_TRUE(gst_structure_get_boolean(PadStats(stats, 3), "out-of-step", &out_of_step));
  EXPECT_TRUE(out_of_step);
  gst_structure_free(stats);
}

// A camera whose clock runs behind (or went backwards): its frames are
// dropped and counted, one warning names it, and no set is lost.
TEST_F(McVolumeFaults, CameraBehindIsDroppedNamedAndNoSetIsLost) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=3000 seed=2");
  rig.Attach(b.masks);
  const int sets = 8;
  const GstClockTime start = 20 * GST_SECOND;
  std::vector<std::string> records;
  for (int k = 0; k < sets; ++k) {
    ASSERT_EQ(gst_harness_push(rig.h(1), MaskBuffer(b.masks[1], k * kFrame, kFrame)), GST_FLOW_OK);
    for (int i = 0; i < 5; ++i) {
      if (i != 1) {
        ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(b.masks[i], start + k * kFrame, kFrame)),
                  GST_FLOW_OK);
      }
    }
    while (GstBuffer* out = gst_harness_try_pull(rig.h(0))) {
      records.push_back(JsonOf(out));
      gst_buffer_unref(out);
    }
  }
  // The last set may wait for sink_1's next frame: its end of stream lets
  // the set go.
  gst_harness_push_event(rig.h(1), gst_event_new_eos());
  for (int tries = 0; tries < 3000 && records.size() < static_cast<size_t>(sets); ++tries) {
    if (GstBuffer* out = gst_harness_try_pull(rig.h(0))) {
      records.push_back(JsonOf(out));
      gst_buffer_unref(out);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ASSERT_EQ(records.size(), static_cast<size_t>(sets));
  for (int k = 0; k < sets; ++k) {
    EXPECT_NE(records[k].find("\"set\":" + std::to_string(k) + ","), std::string::npos)
        << records[k];
    EXPECT_NE(records[k].find("\"missing\":[\"sink_1\"]"), std::string::npos) << records[k];
  }
  const std::string warnings = Warnings(rig);
  EXPECT_EQ(Count(warnings, "sink_1 is out of step"), 1u) << warnings;
  EXPECT_NE(warnings.find("behind"), std::string::npos) << warnings;
  GstStructure* stats = StatsWhen(rig.element(), "sets", sets);
  EXPECT_EQ(StatU64(PadStats(stats, 1), "dropped"), (guint64)sets);
  EXPECT_EQ(StatU64(stats, "dropped"), (guint64)sets);
  gst_structure_free(stats);
}

// A measurement of 4 294 967 295 points (tens of seconds) stops when the
// element goes to NULL, and when a flush comes.
TEST_F(McVolumeFaults, LongMeasurementStopsOnStateChangeAndFlush) {
  const Masks& b = BallMasks();
  for (const char* how : {"state", "flush", "seek"}) {
    Rig rig(5, "rig=" + b.rig_file + " points=4294967295");
    rig.Attach(b.masks);
    PushSet(rig, b.masks, 0);
    std::this_thread::sleep_for(std::chrono::seconds(1));  // measuring now (it takes tens of s)
    const auto t0 = std::chrono::steady_clock::now();
    // A flushing seek's flush reaches every pad with one sequence number.
    const guint32 seqnum = gst_util_seqnum_next();
    auto flush = [&rig, seqnum](bool start) {
      for (int i = 0; i < 5; ++i) {
        GstEvent* ev = start ? gst_event_new_flush_start() : gst_event_new_flush_stop(TRUE);
        gst_event_set_seqnum(ev, seqnum);
        EXPECT_TRUE(gst_harness_push_event(rig.h(i), ev));
      }
    };
    if (std::string(how) == "state") {
      EXPECT_EQ(gst_element_set_state(rig.element(), GST_STATE_NULL), GST_STATE_CHANGE_SUCCESS);
    } else if (std::string(how) == "seek") {
      // A flushing seek from downstream: the base class joins the streaming
      // thread before it forwards the seek (which the harness cannot do).
      gst_harness_push_upstream_event(
          rig.h(0), gst_event_new_seek(1.0, GST_FORMAT_TIME, GST_SEEK_FLAG_FLUSH, GST_SEEK_TYPE_SET,
                                       0, GST_SEEK_TYPE_NONE, -1));
    } else {
      flush(true);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The figure is in docs/RELIABILITY.md; here only that it did not run
    // the measurement to its end (about 40 s on one core).
    EXPECT_LT(seconds, 3.0) << how;
    if (std::string(how) == "flush") {
      // After the flush the element measures again.
      flush(false);
      g_object_set(rig.element(), "points", (guint64)3000, nullptr);
      for (int i = 0; i < 5; ++i) {
        GstSegment seg;
        gst_segment_init(&seg, GST_FORMAT_TIME);
        gst_harness_push_event(rig.h(i), gst_event_new_segment(&seg));
      }
      PushSet(rig, b.masks, kFrame);
      GstBuffer* out = gst_harness_pull(rig.h(0));
      ASSERT_NE(out, nullptr);
      EXPECT_TRUE(gst_buffer_get_mcvolume_meta(out)->complete);
      gst_buffer_unref(out);
    }
    GstStructure* stats = Stats(rig.element());
    EXPECT_GE(StatU64(stats, "cancelled"), 1u) << how;
    gst_structure_free(stats);
  }
}

// Properties that size memory are bounded by their range, or checked
// against the caps with an error that names them.
TEST_F(McVolumeFaults, WorkSizingPropertiesAreBounded) {
  GstElement* e = gst_element_factory_make("mcvolume", nullptr);
  ASSERT_NE(e, nullptr);
  GParamSpec* cells = g_object_class_find_property(G_OBJECT_GET_CLASS(e), "cells");
  ASSERT_NE(cells, nullptr);
  EXPECT_EQ(G_PARAM_SPEC_UINT64(cells)->maximum, 1u << 22);
  GParamSpec* subpixel = g_object_class_find_property(G_OBJECT_GET_CLASS(e), "subpixel");
  EXPECT_EQ(G_PARAM_SPEC_UINT(subpixel)->maximum, 16u);
  gst_object_unref(e);

  // subpixel=16 on 1920x1080 masks would take 530 MB per view.
  mcv::Camera cam = BallMasks().rig[0];
  cam.width = 1920;
  cam.height = 1080;
  cam.K(0, 2) = 959.5;
  cam.K(1, 2) = 539.5;
  Rig rig(2, "soft-masks=true subpixel=16");
  for (int i = 0; i < 2; ++i) SetInlineCalibration(rig.pad(i), cam);
  rig.Attach();
  gst_harness_set_src_caps_str(rig.h(0), MaskCaps(1920, 1080).c_str());
  GstMessage* msg = rig.Pop(GST_MESSAGE_ERROR);
  ASSERT_NE(msg, nullptr);
  const std::string text = ErrorText(msg);
  EXPECT_NE(text.find("subpixel=16"), std::string::npos) << text;
  EXPECT_NE(text.find("1920x1080"), std::string::npos) << text;
  EXPECT_NE(text.find("use subpixel=11 or less"), std::string::npos) << text;
  gst_message_unref(msg);
}

// A rig file that repeats a camera, or holds values no camera can have:
// refused at start, naming the key and the value.
TEST_F(McVolumeFaults, CalibrationThatCannotBeTrueIsRefused) {
  const Masks& b = BallMasks();
  std::ifstream in(b.rig_file);
  const std::string rig_text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  const size_t c2 = rig_text.find("camera_2:"), c3 = rig_text.find("camera_3:");
  ASSERT_NE(c2, std::string::npos);
  const std::string twice = rig_text + rig_text.substr(c2, c3 - c2);
  struct Case {
    std::string name, text, expect;
  } cases[] = {
      {"twice.yml", twice, "'camera_2': appears more than once"},
      {"empty.yml", "", "is empty"},
      {"binary.yml", std::string("\x89PNG\r\n\x1a\n\0\0\0", 11), "is not a text file"},
  };
  for (const Case& c : cases) {
    const std::string path = TempFile(c.name, c.text);
    GstElement* e = gst_parse_launch(("mcvolume rig=" + path).c_str(), nullptr);
    GstBus* bus = gst_bus_new();
    gst_element_set_bus(e, bus);
    for (int i = 0; i < 5; ++i) gst_object_unref(gst_element_request_pad_simple(e, "sink_%u"));
    const std::string text = StartError(e, bus);
    EXPECT_NE(text.find(path), std::string::npos) << text;
    EXPECT_NE(text.find(c.expect), std::string::npos) << c.name << ": " << text;
    EXPECT_EQ(text.find("Assertion"), std::string::npos) << text;
    gst_element_set_bus(e, nullptr);
    gst_object_unref(bus);
    gst_object_unref(e);
  }
}

// Masks of one camera fed to another camera's pad (the top camera's and the
// east camera's crossed over, as a miswired rig would): the record names
// the views that disagree, and is not complete. (The four side views of a
// ball at the rig's centre look alike: swapping two of them changes
// nothing and is rightly not flagged.)
TEST_F(McVolumeFaults, SwappedCamerasAreNamedInconsistent) {
  const Masks& b = BallMasks();
  for (bool swapped : {false, true}) {
    Rig rig(5, "rig=" + b.rig_file + " points=20000 seed=5");
    rig.Attach(b.masks);
    std::vector<cv::Mat> masks = b.masks;
    if (swapped) std::swap(masks[0], masks[1]);
    PushSet(rig, masks, 0);
    GstBuffer* out = gst_harness_pull(rig.h(0));
    ASSERT_NE(out, nullptr);
    const std::string json = JsonOf(out);
    if (!swapped) {
      EXPECT_NE(json.find("\"inconsistent-views\":[]"), std::string::npos) << json;
      EXPECT_NE(json.find("\"complete\":true"), std::string::npos) << json;
    } else {
      EXPECT_NE(json.find("\"complete\":false"), std::string::npos) << json;
      EXPECT_NE(json.find("\"inconsistent-views\":[\""), std::string::npos) << json;
      EXPECT_NE(json.find("disagree with the calibration"), std::string::npos) << json;
    }
    gst_buffer_unref(out);
    GstMessage* msg = nullptr;
    while ((msg = rig.Pop(GST_MESSAGE_ELEMENT)) && !gst_message_has_name(msg, "mcvolume"))
      gst_message_unref(msg);
    ASSERT_NE(msg, nullptr);
    const GValue* names = gst_structure_get_value(gst_message_get_structure(msg),
                                                  "inconsistent-views");
    ASSERT_TRUE(names && GST_VALUE_HOLDS_ARRAY(names));
    EXPECT_EQ(gst_value_array_get_size(names) > 0, swapped);
    gst_message_unref(msg);
  }
}

// Silhouettes whose cones do not meet give no volume, and never a
// complete record.
TEST_F(McVolumeFaults, ConesThatDoNotMeetAreNeverComplete) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=5000");
  rig.Attach(b.masks);
  std::vector<cv::Mat> masks = b.masks;
  // The top view's ball moved 500 px across: no point of space is inside
  // every silhouette.
  cv::Mat moved = cv::Mat::zeros(masks[0].size(), CV_8UC1);
  const cv::Rect r = cv::boundingRect(masks[0]);
  const int shift = r.x > masks[0].cols / 2 ? -500 : 500;
  masks[0](r).copyTo(moved(r + cv::Point(shift, 0)));
  masks[0] = moved;
  PushSet(rig, masks, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  const std::string json = JsonOf(out);
  EXPECT_EQ(RecordOf(json).volume_cm3(), 0.0) << json;
  EXPECT_NE(json.find("\"complete\":false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"note\":"), std::string::npos) << json;
  gst_buffer_unref(out);
}

// An inline-calibrated pad whose masks change size: an error, as for a
// pad calibrated by file.
TEST_F(McVolumeFaults, SizeChangeUnderInlineCalibrationIsAnError) {
  const Masks& b = BallMasks();
  Rig rig(2, "points=3000");
  for (int i = 0; i < 2; ++i) SetInlineCalibration(rig.pad(i), b.rig[i]);
  rig.Attach(b.masks, 2);
  PushSet(rig, {b.masks[0], b.masks[1]}, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  ASSERT_NE(out, nullptr);
  gst_buffer_unref(out);
  gst_harness_set_src_caps_str(rig.h(1), MaskCaps(640, 360).c_str());
  GstMessage* msg = rig.Pop(GST_MESSAGE_ERROR);
  ASSERT_NE(msg, nullptr);
  const std::string text = ErrorText(msg);
  EXPECT_NE(text.find("sink_1"), std::string::npos) << text;
  EXPECT_NE(text.find("changed from 1280x720 to 640x360"), std::string::npos) << text;
  gst_message_unref(msg);
}

// A pad asked for while running: refused, with a warning a user sees.
TEST_F(McVolumeFaults, PadRequestWhileRunningWarns) {
  const Masks& b = BallMasks();
  Rig rig(2, "rig=" + b.rig_file);
  rig.Attach();
  GstPad* late = gst_element_request_pad_simple(rig.element(), "sink_%u");
  EXPECT_EQ(late, nullptr);
  GstMessage* msg = rig.Pop(GST_MESSAGE_WARNING);
  ASSERT_NE(msg, nullptr);
  GError* err = nullptr;
  gst_message_parse_warning(msg, &err, nullptr);
  EXPECT_NE(std::string(err->message).find("while running"), std::string::npos) << err->message;
  g_error_free(err);
  gst_message_unref(msg);
}

// The README's belt, three balls, with the top camera ending at frame 20
// and the others at 40: never more records than balls, never one twice.
// The records of a three-ball belt whose top camera sends `top_frames`
// frames and the others 40. `seen` gets what explains a count: the bus
// warnings and the element's counters.
std::vector<std::string> BeltRecords(int top_frames, std::string* seen,
                                     const std::string& belt = "belt-speed=360 count=3 spacing=200",
                                     const std::string& props = "", int other_frames = 40) {
  std::string desc = "mcvolume name=m rig=" + std::string(g_getenv("MCV_SOURCE_ROOT")) +
                     "/calibration/rig/default-rig.yml trigger=per-object points=5000 " + props +
                     " ! "
                     "appsink name=out sync=false";
  for (int cam = 0; cam < 5; ++cam)
    desc += " mcvscenesrc camera=" + std::to_string(cam) + " output=mask " + belt +
            " radius=30 "
            "position=\"<-70.0,-50.0,30.0>\" num-buffers=" +
            std::to_string(cam == 0 ? top_frames : other_frames) + " ! m.sink_" +
            std::to_string(cam);
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "");
  GstElement* sink = gst_bin_get_by_name(GST_BIN(pipe), "out");
  gst_element_set_state(pipe, GST_STATE_PLAYING);
  std::vector<std::string> records;
  for (;;) {
    // Until end of stream (a hang is the test's timeout).
    GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 600 * GST_SECOND);
    if (!sample) break;
    records.push_back(JsonOf(gst_sample_get_buffer(sample)));
    gst_sample_unref(sample);
  }
  // Errors and warnings in one pass (popping one type discards the other).
  GstBus* bus = gst_element_get_bus(pipe);
  seen->clear();
  while (GstMessage* msg = gst_bus_pop_filtered(
             bus, static_cast<GstMessageType>(GST_MESSAGE_ERROR | GST_MESSAGE_WARNING))) {
    if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
      ADD_FAILURE() << ErrorText(msg);
    } else {
      GError* warning = nullptr;
      gst_message_parse_warning(msg, &warning, nullptr);
      *seen += std::string("warning: ") + warning->message + "\n";
      g_error_free(warning);
    }
    gst_message_unref(msg);
  }
  gst_object_unref(bus);
  GstElement* m = gst_bin_get_by_name(GST_BIN(pipe), "m");
  GstStructure* stats = nullptr;
  g_object_get(m, "stats", &stats, nullptr);
  gchar* text = stats ? gst_structure_to_string(stats) : nullptr;
  *seen += std::string("stats: ") + (text ? text : "none") + "\n";
  g_free(text);
  if (stats) gst_structure_free(stats);
  gst_object_unref(m);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(sink);
  gst_object_unref(pipe);
  return records;
}

TEST_F(McVolumeFaults, TopCameraEndingEarlyInventsNoObjects) {
  for (int top_frames : {40, 20}) {
    std::string seen;
    const std::vector<std::string> records = BeltRecords(top_frames, &seen);
    std::set<long> ids;
    for (const std::string& r : records) {
      const int64_t id = RecordOf(r).object_id;
      EXPECT_GE(id, 0) << r;
      EXPECT_TRUE(ids.insert(static_cast<long>(id)).second) << "object twice: " << r;
    }
    if (top_frames == 40) EXPECT_EQ(records.size(), 3u) << seen;
    else EXPECT_LE(records.size(), 3u) << seen;
  }
}

// A belt that moves further between sets than track-gate: every object is
// taken for a new one each set, and the element says so once, naming the
// move and the property; with a gate that covers the move, one record per
// ball and no warning.
TEST_F(McVolumeFaults, BeltFasterThanTheTrackGateIsNamed) {
  // 1500 mm/s at 30 frames/s: 50 mm a set, against a 30 mm gate.
  const std::string fast = "belt-speed=1500 count=2 spacing=200";
  for (const std::string props : {"", "track-gate=80"}) {
    std::string seen;
    const std::vector<std::string> records = BeltRecords(16, &seen, fast, props, 16);
    const bool warned = seen.find("track-gate") != std::string::npos;
    if (props.empty()) {
      EXPECT_TRUE(warned) << seen;
      // The move named is at least the belt's 50 mm (a footprint entering
      // the view moves further), within the four gates looked at.
      const size_t at = seen.find("moved about ");
      ASSERT_NE(at, std::string::npos) << seen;
      const double moved = std::atof(seen.c_str() + at + 12);
      EXPECT_GE(moved, 50.0) << seen;
      EXPECT_LE(moved, 120.0) << seen;
      EXPECT_GT(records.size(), 2u) << seen;
    } else {
      EXPECT_FALSE(warned) << seen;
      EXPECT_LE(records.size(), 2u) << seen;
    }
  }
}

}  // namespace
