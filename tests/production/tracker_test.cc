// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// One record per object: the tracker follows footprints from set to set and
// combines the sets where the object was fully in view.
#include <gtest/gtest.h>

#include "core/tracker.h"

#include <cmath>
#include <vector>

namespace mcv {
namespace {

Observation Seen(double x, double y, bool clear, double volume_mm3, double se_mm3, uint64_t set) {
  Observation o;
  o.footprint_mm = {x, y};
  o.clear = clear;
  o.record.estimate.volume_mm3 = o.record.estimate.raw_volume_mm3 = volume_mm3;
  o.record.estimate.stderr_mm3 = o.record.estimate.raw_stderr_mm3 = se_mm3;
  o.record.estimate.points = 1000;
  o.record.estimate.hits = 400;
  o.record.complete = clear;
  o.record.set_index = set;
  return o;
}

TEST(Tracker, ThreeObjectsOneRecordEachInBeltOrder) {
  TrackerParams p;
  p.combine = CombineKind::kMean;
  ObjectTracker tracker(p);
  // Three objects 120 mm apart moving +10 mm per set; each is "clear" only
  // while -60 <= x <= 60. Volumes 100, 200, 300 cm^3 (+ a per-set wobble).
  const double start[3] = {-150, -270, -390};
  const double volume[3] = {100e3, 200e3, 300e3};
  std::vector<MeasurementRecord> records;
  for (uint64_t set = 0; set < 45; ++set) {
    std::vector<Observation> obs;
    for (int k = 0; k < 3; ++k) {
      const double x = start[k] + 10.0 * set;
      if (x < -150 || x > 150) continue;  // out of the top view
      const double wobble = (set % 2 ? 1 : -1) * 50.0;
      obs.push_back(Seen(x, 0, std::abs(x) <= 60, volume[k] + wobble, 30.0, set));
    }
    for (const MeasurementRecord& r : tracker.Update(obs)) records.push_back(r);
  }
  for (const MeasurementRecord& r : tracker.Finish()) records.push_back(r);
  ASSERT_EQ(records.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(records[k].object_id, k);
    EXPECT_TRUE(records[k].complete);
    // The clear sets (x = -60 .. 60): 13 for the first two; the stream ends
    // with the third at x = 50, after 12.
    const size_t n = k < 2 ? 13 : 12;
    EXPECT_EQ(records[k].sets.size(), n);
    EXPECT_NEAR(records[k].estimate.volume_mm3, volume[k], 50.0 / n + 1e-9);
    EXPECT_NEAR(records[k].estimate.stderr_mm3, 30.0 / std::sqrt(double(n)), 1e-9);
    EXPECT_EQ(records[k].estimate.points, 1000u * n);
    EXPECT_GT(records[k].spread_mm3, 0.0);
  }
}

TEST(Tracker, ObjectStillInViewAtEndOfStreamIsReported) {
  ObjectTracker tracker;
  for (uint64_t set = 0; set < 5; ++set)
    EXPECT_TRUE(tracker.Update({Seen(-20.0 + 10 * set, 0, true, 5e4, 20, set)}).empty());
  const std::vector<MeasurementRecord> last = tracker.Finish();
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].sets.size(), 5u);
  EXPECT_TRUE(last[0].complete);
  EXPECT_EQ(tracker.tracked(), 0u);
}

TEST(Tracker, ObjectNeverFullyInViewIsFlaggedNotDropped) {
  ObjectTracker tracker;
  std::vector<MeasurementRecord> records;
  for (uint64_t set = 0; set < 4; ++set)
    for (const MeasurementRecord& r :
         tracker.Update({Seen(100.0 + 10 * set, 0, false, 7e4, 20, set)}))
      records.push_back(r);
  for (int gone = 0; gone < 3; ++gone)
    for (const MeasurementRecord& r : tracker.Update({})) records.push_back(r);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_FALSE(records[0].complete);
  EXPECT_NE(records[0].note.find("never fully inside"), std::string::npos);
  EXPECT_EQ(records[0].sets.size(), 4u);
}

// A belt faster than the gate: each object is taken for a new one every
// set. The tracker cannot tell, but says so (jumps), with the move; at a
// belt speed within the gate, objects entering and leaving say nothing.
TEST(Tracker, ObjectsMovingBeyondTheGateAreNoticed) {
  for (double step : {10.0, 40.0}) {
    ObjectTracker tracker;  // gate 30 mm
    size_t records = 0;
    for (uint64_t set = 0; set < 30; ++set) {
      std::vector<Observation> obs;
      for (double start : {-150.0, -330.0}) {
        const double x = start + step * set;
        if (x >= -150 && x <= 150) obs.push_back(Seen(x, 0, std::abs(x) <= 60, 6e4, 20, set));
      }
      records += tracker.Update(obs).size();
    }
    records += tracker.Finish().size();
    if (step == 10.0) {
      EXPECT_EQ(records, 2u);
      EXPECT_EQ(tracker.jumps(), 0u);
      EXPECT_EQ(tracker.largest_jump_mm(), 0.0);
    } else {
      EXPECT_GT(records, 2u);
      EXPECT_GT(tracker.jumps(), 0u);
      EXPECT_DOUBLE_EQ(tracker.largest_jump_mm(), 40.0);
    }
  }
}

TEST(Tracker, EmptyBeltGivesNoRecords) {
  ObjectTracker tracker;
  for (int set = 0; set < 10; ++set) EXPECT_TRUE(tracker.Update({}).empty());
  EXPECT_TRUE(tracker.Finish().empty());
}

TEST(Tracker, AMissedSetDoesNotSplitAnObject) {
  ObjectTracker tracker;  // max_missed = 2
  std::vector<MeasurementRecord> records;
  for (uint64_t set = 0; set < 10; ++set) {
    std::vector<Observation> obs;
    if (set != 4) obs.push_back(Seen(-40.0 + 10 * set, 0, true, 6e4, 20, set));
    for (const MeasurementRecord& r : tracker.Update(obs)) records.push_back(r);
  }
  for (const MeasurementRecord& r : tracker.Finish()) records.push_back(r);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].sets.size(), 9u);
}

TEST(Tracker, MedianResistsOneBadSet) {
  std::vector<MeasurementRecord> sets;
  for (double v : {100.0, 101.0, 99.0, 100.5, 180.0}) {
    MeasurementRecord r;
    r.estimate.volume_mm3 = r.estimate.raw_volume_mm3 = v;
    r.estimate.stderr_mm3 = r.estimate.raw_stderr_mm3 = 1.0;
    r.complete = true;
    sets.push_back(r);
  }
  const MeasurementRecord median = CombineRecords(sets, CombineKind::kMedian);
  EXPECT_DOUBLE_EQ(median.estimate.volume_mm3, 100.5);
  EXPECT_NEAR(median.estimate.stderr_mm3, 1.2533 * std::sqrt(5.0) / 5, 1e-12);
  const MeasurementRecord mean = CombineRecords(sets, CombineKind::kMean);
  EXPECT_DOUBLE_EQ(mean.estimate.volume_mm3, (100 + 101 + 99 + 100.5 + 180) / 5);
}

}  // namespace
}  // namespace mcv
