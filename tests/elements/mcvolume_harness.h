// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// What the mcvolume GstHarness tests share: the default rig's exact masks of
// the paper's ball, mask buffers and caps, and a Rig of one harness per
// request pad with a bus of its own.
#pragma once

#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include "core/calibration.h"
#include "core/record.h"
#include "render/renderer.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace mcvtest {

struct Masks {
  std::vector<mcv::Camera> rig;
  std::vector<cv::Mat> masks;
  std::string rig_file;
};

// The five default cameras and exact masks of the paper's ball, once.
inline const Masks& BallMasks() {
  static Masks* m = [] {
    auto* out = new Masks;
    out->rig = mcv::DefaultRig();
    mcv::Scene scene;
    scene.objects.push_back(std::shared_ptr<const mcv::Shape>(mcv::PaperBall()));
    for (const mcv::Camera& cam : out->rig) out->masks.push_back(mcv::RenderMask(cam, scene));
    out->rig_file = std::string(g_get_tmp_dir()) + "/mcvolume-test-rig-" +
                    std::to_string(getpid()) + ".yml";
    mcv::SaveRig(out->rig_file, out->rig);
    return out;
  }();
  return *m;
}

inline std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(g_get_tmp_dir()) + "/mcvolume-test-" +
                           std::to_string(getpid()) + "-" + name;
  std::ofstream(path) << text;
  return path;
}

inline GstBuffer* MaskBuffer(const cv::Mat& mask, GstClockTime pts, GstClockTime duration) {
  // Rows padded to a multiple of 4, as video buffers are.
  GstVideoInfo info;
  gst_video_info_set_format(&info, GST_VIDEO_FORMAT_GRAY8, mask.cols, mask.rows);
  GstBuffer* buf = gst_buffer_new_allocate(nullptr, info.size, nullptr);
  GstMapInfo map;
  gst_buffer_map(buf, &map, GST_MAP_WRITE);
  for (int r = 0; r < mask.rows; ++r) memcpy(map.data + r * info.stride[0], mask.ptr(r), mask.cols);
  gst_buffer_unmap(buf, &map);
  GST_BUFFER_PTS(buf) = pts;
  GST_BUFFER_DURATION(buf) = duration;
  return buf;
}

inline std::string MaskCaps(int w, int h) {
  return "video/x-raw,format=GRAY8,width=" + std::to_string(w) + ",height=" + std::to_string(h) +
         ",framerate=30/1";
}

// One harness per request pad; the first also holds the src pad. The pads
// are requested first, since the first harness starts the element and
// mcvolume freezes its pad set in start().
class Rig {
 public:
  Rig(int views, const std::string& element_props) : views_(views) {
    std::string desc = "mcvolume " + element_props;
    element_ = gst_parse_launch(desc.c_str(), nullptr);
    EXPECT_NE(element_, nullptr);
    bus_ = gst_bus_new();
    gst_element_set_bus(element_, bus_);
    for (int i = 0; i < views; ++i) {
      const std::string pad = "sink_" + std::to_string(i);
      GstPad* p = gst_element_request_pad_simple(element_, pad.c_str());
      EXPECT_NE(p, nullptr);
      gst_object_unref(p);
    }
  }
  // Wraps every pad in a harness and starts the element.
  void Attach() {
    for (int i = 0; i < views_; ++i) {
      const std::string pad = "sink_" + std::to_string(i);
      harnesses_.push_back(
          gst_harness_new_with_element(element_, pad.c_str(), i == 0 ? "src" : nullptr));
    }
  }
  ~Rig() {
    for (auto it = harnesses_.rbegin(); it != harnesses_.rend(); ++it) gst_harness_teardown(*it);
    gst_element_set_bus(element_, nullptr);
    gst_object_unref(bus_);
    gst_object_unref(element_);
  }
  // Attach(), then SetMaskCaps(masks, n).
  void Attach(const std::vector<cv::Mat>& masks, int n = -1) {
    Attach();
    SetMaskCaps(masks, n);
  }
  // Each of the first n harnesses (all when n < 0) feeds its pad masks of
  // its mask's size.
  void SetMaskCaps(const std::vector<cv::Mat>& masks, int n = -1) {
    if (n < 0) n = static_cast<int>(masks.size());
    for (int i = 0; i < n; ++i)
      gst_harness_set_src_caps_str(harnesses_[i], MaskCaps(masks[i].cols, masks[i].rows).c_str());
  }
  GstElement* element() { return element_; }
  GstHarness* h(int i) { return harnesses_[i]; }
  GstBus* bus() { return bus_; }
  GstPad* pad(int i) {
    const std::string name = "sink_" + std::to_string(i);
    GstPad* p = gst_element_get_static_pad(element_, name.c_str());
    gst_object_unref(p);  // the element keeps it
    return p;
  }
  // First message of the type, or null, waiting up to `timeout`.
  GstMessage* Pop(GstMessageType type, GstClockTime timeout = GST_SECOND) {
    return gst_bus_timed_pop_filtered(bus_, timeout, type);
  }

 private:
  int views_;
  GstElement* element_ = nullptr;
  GstBus* bus_ = nullptr;
  std::vector<GstHarness*> harnesses_;
};

inline std::string ErrorText(GstMessage* msg) {
  GError* err = nullptr;
  gchar* dbg = nullptr;
  gst_message_parse_error(msg, &err, &dbg);
  std::string text = std::string(err->message) + " | " + (dbg ? dbg : "");
  g_error_free(err);
  g_free(dbg);
  return text;
}

// Sets the element to PAUSED and returns the error it posted ("" when none).
inline std::string StartError(GstElement* element, GstBus* bus) {
  const GstStateChangeReturn ret = gst_element_set_state(element, GST_STATE_PAUSED);
  GstMessage* msg = gst_bus_timed_pop_filtered(bus, GST_SECOND / 2, GST_MESSAGE_ERROR);
  std::string text = msg ? ErrorText(msg) : "";
  if (msg) gst_message_unref(msg);
  EXPECT_EQ(ret, GST_STATE_CHANGE_FAILURE) << text;
  gst_element_set_state(element, GST_STATE_NULL);
  return text;
}

inline std::string JsonOf(GstBuffer* buf) {
  GstMapInfo map;
  gst_buffer_map(buf, &map, GST_MAP_READ);
  std::string s(reinterpret_cast<const char*>(map.data), map.size);
  gst_buffer_unmap(buf, &map);
  return s;
}

// The record of a JSON line of the src pad, read by lib's reader (exactly:
// a line that is not a whole record fails the test).
inline mcv::MeasurementRecord RecordOf(const std::string& json) {
  mcv::MeasurementRecord r;
  std::string error;
  EXPECT_TRUE(mcv::RecordFromJson(json, &r, &error)) << error << ": " << json;
  return r;
}

inline void PushSet(Rig& rig, const std::vector<cv::Mat>& masks, GstClockTime pts) {
  for (size_t i = 0; i < masks.size(); ++i)
    ASSERT_EQ(gst_harness_push(rig.h(i), MaskBuffer(masks[i], pts, GST_SECOND / 30)), GST_FLOW_OK);
}

// Sets a pad's inline calibration (camera-matrix, rotation, translation)
// from a camera.
inline void SetInlineCalibration(GstPad* pad, const mcv::Camera& c) {
  GValue K = G_VALUE_INIT, R = G_VALUE_INIT, t = G_VALUE_INIT;
  for (GValue* v : {&K, &R, &t}) g_value_init(v, GST_TYPE_ARRAY);
  auto fill = [](GValue* arr, const double* data, int n) {
    for (int k = 0; k < n; ++k) {
      GValue d = G_VALUE_INIT;
      g_value_init(&d, G_TYPE_DOUBLE);
      g_value_set_double(&d, data[k]);
      gst_value_array_append_and_take_value(arr, &d);
    }
  };
  fill(&K, c.K.val, 9);
  fill(&R, c.R.val, 9);
  fill(&t, c.t.val, 3);
  g_object_set_property(G_OBJECT(pad), "camera-matrix", &K);
  g_object_set_property(G_OBJECT(pad), "rotation", &R);
  g_object_set_property(G_OBJECT(pad), "translation", &t);
  for (GValue* v : {&K, &R, &t}) g_value_unset(v);
}

}  // namespace mcvtest
