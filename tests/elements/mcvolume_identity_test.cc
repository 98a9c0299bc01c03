// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// GstHarness tests of what makes a record stand on its own and what tells
// how the element is doing: the record's identity (id, utc, lane, software,
// seed, calibration) in the JSON, the message and the custom meta; the
// calibration hash from a rig file and from inline pad properties; and the
// periodic mcvolume-stats message.
#include <gst/check/gstharness.h>
#include <gst/check/gsttestclock.h>
#include <gst/gst.h>
#include <gtest/gtest.h>

#include "config.h"
#include "mcvolume_harness.h"

#include <cstdio>
#include <string>
#include <vector>

namespace {

using namespace mcvtest;

class McVolumeIdentity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }
};

// The next mcvolume message on the rig's bus, or null.
GstMessage* RecordMessage(Rig& rig) {
  for (;;) {
    GstMessage* msg = rig.Pop(GST_MESSAGE_ELEMENT);
    if (!msg || gst_message_has_name(msg, "mcvolume")) return msg;
    gst_message_unref(msg);
  }
}

std::string StringProperty(GstElement* e, const char* name) {
  gchar* v = nullptr;
  g_object_get(e, name, &v, nullptr);
  std::string out = v ? v : "";
  g_free(v);
  return out;
}

// Microseconds since the Unix epoch of "YYYY-MM-DDTHH:MM:SS.ffffffZ", or -1.
gint64 ParseUtc(const std::string& utc) {
  int y, mo, d, h, mi, s, us;
  if (utc.size() != 27 ||
      std::sscanf(utc.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%6dZ", &y, &mo, &d, &h, &mi, &s, &us) != 7)
    return -1;
  GDateTime* t = g_date_time_new_utc(y, mo, d, h, mi, s);
  if (!t) return -1;
  const gint64 out = g_date_time_to_unix(t) * 1000000 + us;
  g_date_time_unref(t);
  return out;
}

// One set of the paper's ball from the five default cameras, each frame
// stamped by its source with `reference_ns` of the reference `caps` (none
// when caps is null); the record's JSON line, message and output buffer.
struct Measured {
  std::string json, calibration_hash;
  mcv::MeasurementRecord record;
  GstStructure* message = nullptr;
  GstBuffer* buffer = nullptr;
  ~Measured() {
    if (message) gst_structure_free(message);
    if (buffer) gst_buffer_unref(buffer);
  }
};

void Measure(const std::string& props, const char* caps, guint64 reference_ns, Measured* out) {
  const Masks& b = BallMasks();
  Rig rig(5, "rig=" + b.rig_file + " points=5000 " + props);
  rig.Attach(b.masks, 5);
  GstCaps* reference = caps ? gst_caps_from_string(caps) : nullptr;
  for (int i = 0; i < 5; ++i) {
    GstBuffer* buf = MaskBuffer(b.masks[i], GST_SECOND, GST_SECOND / 30);
    if (reference) gst_buffer_add_reference_timestamp_meta(buf, reference, reference_ns, 0);
    ASSERT_EQ(gst_harness_push(rig.h(i), buf), GST_FLOW_OK);
  }
  if (reference) gst_caps_unref(reference);
  out->buffer = gst_harness_pull(rig.h(0));
  ASSERT_NE(out->buffer, nullptr);
  out->json = JsonOf(out->buffer);
  out->record = RecordOf(out->json);
  GstMessage* msg = RecordMessage(rig);
  ASSERT_NE(msg, nullptr) << "no mcvolume message";
  out->message = gst_structure_copy(gst_message_get_structure(msg));
  gst_message_unref(msg);
  out->calibration_hash = StringProperty(rig.element(), "calibration-hash");
}

TEST_F(McVolumeIdentity, EveryRecordSaysWhoWhenAndWithWhat) {
  Measured m;
  // 2026-12-21T20:31:14.123456789Z as the camera stamped it.
  const guint64 capture_ns = G_GUINT64_CONSTANT(1797885074123456789);
  Measure("lane-id=line7 seed=42", "timestamp/x-unix", capture_ns, &m);
  const mcv::MeasurementRecord& r = m.record;
  EXPECT_EQ(r.utc, "2026-12-21T20:31:14.123456Z") << m.json;
  EXPECT_EQ(r.lane, "line7");
  EXPECT_EQ(r.software, MCV_VERSION);
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.calibration.size(), 64u);
  EXPECT_EQ(r.calibration.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(r.calibration, m.calibration_hash);
  EXPECT_EQ(r.id, "line7/2026-12-21T20:31:14.123456Z/0/0");
  // The message carries the same, with the message's types.
  guint64 seed = 0;
  ASSERT_TRUE(gst_structure_get_uint64(m.message, "seed", &seed));
  EXPECT_EQ(seed, 42u);
  for (const auto& [field, value] :
       std::vector<std::pair<const char*, std::string>>{{"id", r.id},
                                                        {"utc", r.utc},
                                                        {"lane", r.lane},
                                                        {"software", r.software},
                                                        {"calibration", r.calibration}}) {
    const gchar* got = gst_structure_get_string(m.message, field);
    ASSERT_NE(got, nullptr) << field;
    EXPECT_EQ(got, value) << field;
  }
}

TEST_F(McVolumeIdentity, UtcFromNtpReferenceAndFromTheClock) {
  {
    // NTP counts from 1900: 2208988800 s before the Unix epoch.
    Measured m;
    Measure("", "timestamp/x-ntp",
            G_GUINT64_CONSTANT(1797885074123456789) + G_GUINT64_CONSTANT(2208988800) * GST_SECOND,
            &m);
    EXPECT_EQ(m.record.utc, "2026-12-21T20:31:14.123456Z");
    EXPECT_EQ(m.record.lane, "lane0");
  }
  {
    // No reference timestamp: the clock's time of the set, mapped to the
    // real time; a reference the element cannot place is not used.
    const gint64 before = g_get_real_time();
    Measured m;
    Measure("", "timestamp/x-ptp", 5 * GST_SECOND, &m);
    const gint64 after = g_get_real_time();
    const gint64 utc = ParseUtc(m.record.utc);
    ASSERT_GE(utc, 0) << m.json;
    // The set's running time is 1 s; the clock maps it to within the test.
    EXPECT_GE(utc, before - 5 * G_USEC_PER_SEC) << m.json;
    EXPECT_LE(utc, after + 5 * G_USEC_PER_SEC) << m.json;
    EXPECT_EQ(m.record.id, "lane0/" + m.record.utc + "/0/0");
  }
}

// The custom meta holds every field of the message, with its value.
TEST_F(McVolumeIdentity, CustomMetaHoldsTheMessageFields) {
  Measured m;
  Measure("density=1.05", nullptr, 0, &m);
  GstCustomMeta* meta = gst_buffer_get_custom_meta(m.buffer, "GstMcVolumeCustomMeta");
  ASSERT_NE(meta, nullptr) << "no GstMcVolumeCustomMeta on the output buffer";
  const GstStructure* s = gst_custom_meta_get_structure(meta);
  EXPECT_EQ(gst_structure_n_fields(s), gst_structure_n_fields(m.message));
  for (int i = 0; i < gst_structure_n_fields(m.message); ++i) {
    const gchar* name = gst_structure_nth_field_name(m.message, i);
    const GValue* want = gst_structure_get_value(m.message, name);
    const GValue* got = gst_structure_get_value(s, name);
    ASSERT_NE(got, nullptr) << name;
    EXPECT_EQ(gst_value_compare(got, want), GST_VALUE_EQUAL) << name;
  }
  double volume = 0, mass = 0;
  ASSERT_TRUE(gst_structure_get_double(s, "volume", &volume));
  ASSERT_TRUE(gst_structure_get_double(s, "mass", &mass));
  EXPECT_EQ(volume, m.record.volume_cm3());
  EXPECT_DOUBLE_EQ(mass, volume * 1.05);
  // A copy of the buffer (what a tee or a queue's copy gives) keeps it.
  GstBuffer* copy = gst_buffer_copy(m.buffer);
  EXPECT_NE(gst_buffer_get_custom_meta(copy, "GstMcVolumeCustomMeta"), nullptr);
  gst_buffer_unref(copy);
}

// The calibration hash of two cameras: from the rig file, or inline on the
// pads (`move_mm` moves the second camera along x).
std::string HashOf(bool inline_pads, double move_mm) {
  const Masks& b = BallMasks();
  Rig rig(2, inline_pads ? std::string() : "rig=" + b.rig_file);
  if (inline_pads) {
    for (int i = 0; i < 2; ++i) {
      mcv::Camera c = b.rig[i];
      if (i == 1) c.t[0] += move_mm;
      SetInlineCalibration(rig.pad(i), c);
    }
  }
  rig.Attach(b.masks, 2);  // the caps give inline cameras their size
  // The caps are taken in the element's streaming thread: once a record is
  // out, they have been.
  PushSet(rig, {b.masks[0], b.masks[1]}, 0);
  GstBuffer* out = gst_harness_pull(rig.h(0));
  EXPECT_NE(out, nullptr);
  const std::string hash = StringProperty(rig.element(), "calibration-hash");
  if (out) {
    EXPECT_EQ(RecordOf(JsonOf(out)).calibration, hash);
    gst_buffer_unref(out);
  }
  return hash;
}

TEST_F(McVolumeIdentity, CalibrationHashIsOfTheCamerasNotTheirSource) {
  const std::string rig_file = HashOf(false, 0), inline_pads = HashOf(true, 0);
  EXPECT_EQ(rig_file.size(), 64u);
  EXPECT_EQ(rig_file, inline_pads);
  EXPECT_NE(HashOf(true, 0.5), rig_file);
  // Before the element starts there is none.
  GstElement* e = gst_element_factory_make("mcvolume", nullptr);
  EXPECT_EQ(StringProperty(e, "calibration-hash"), "");
  gst_object_unref(e);
}

// mcvolume-stats comes once per stats-interval of the pipeline clock while
// PLAYING, also when no frame comes; none with stats-interval=0.
int StatsMessagesAfter(guint64 interval, int ticks) {
  const std::string desc = "mcvolume name=m rig=" + BallMasks().rig_file +
                           " stats-interval=" + std::to_string(interval) +
                           " ! fakesink async=false appsrc ! m.sink_0 appsrc ! m.sink_1";
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "");
  if (!pipe) return -1;
  GstClock* clock = gst_test_clock_new();
  gst_pipeline_use_clock(GST_PIPELINE(pipe), clock);
  EXPECT_NE(gst_element_set_state(pipe, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
  EXPECT_EQ(gst_element_get_state(pipe, nullptr, nullptr, 5 * GST_SECOND),
            GST_STATE_CHANGE_SUCCESS);
  GstTestClock* tc = GST_TEST_CLOCK(clock);
  for (int i = 0; i < ticks && interval > 0; ++i) {
    GstClockID id = nullptr;
    gst_test_clock_wait_for_next_pending_id(tc, &id);
    gst_test_clock_set_time(tc, std::max(gst_clock_id_get_time(id), gst_clock_get_time(clock)));
    GstClockID done = gst_test_clock_process_next_clock_id(tc);
    EXPECT_EQ(done, id);
    if (done) gst_clock_id_unref(done);
    gst_clock_id_unref(id);
  }
  if (interval == 0) {
    EXPECT_EQ(gst_test_clock_peek_id_count(tc), 0u);
  }
  GstBus* bus = gst_element_get_bus(pipe);
  int count = 0;
  guint64 last_rt = 0;
  while (GstMessage* msg = gst_bus_timed_pop_filtered(bus, GST_SECOND / 2, GST_MESSAGE_ELEMENT)) {
    if (gst_message_has_name(msg, "mcvolume-stats")) {
      ++count;
      const GstStructure* s = gst_message_get_structure(msg);
      guint64 sets = 99, objects = 99, rt = 0;
      EXPECT_TRUE(gst_structure_get_uint64(s, "sets", &sets));
      EXPECT_TRUE(gst_structure_get_uint64(s, "objects", &objects));
      EXPECT_TRUE(gst_structure_get_uint64(s, "running-time", &rt));
      EXPECT_TRUE(gst_structure_has_field(s, "pads"));
      EXPECT_EQ(sets, 0u);
      EXPECT_EQ(objects, 0u);
      EXPECT_GT(rt, last_rt);
      last_rt = rt;
    }
    gst_message_unref(msg);
    if (count == ticks) break;
  }
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(clock);
  gst_object_unref(pipe);
  return count;
}

TEST_F(McVolumeIdentity, StatsMessageEveryInterval) {
  EXPECT_EQ(StatsMessagesAfter(100 * GST_MSECOND, 5), 5);
  EXPECT_EQ(StatsMessagesAfter(0, 5), 0);
}

}  // namespace
