// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// mcvolume's per-set policy without GStreamer (core/frame_set.h): which
// frames form a set, and each trigger's path from a set of masks to its
// records. Volumes are checked against the same balls measured alone, within
// three standard errors of the difference.
#include "core/frame_set.h"

#include <gtest/gtest.h>

#include "core/cancel.h"
#include "core/sampler.h"
#include "render/renderer.h"
#include "render/shapes.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace {

using mcv::FrameFate;
using mcv::kNoTimeNs;

constexpr uint64_t kFrameNs = 33333333;

std::vector<FrameFate> Match(const std::vector<uint64_t>& times, uint64_t tolerance,
                             uint64_t* set_time) {
  return mcv::MatchFrames(times, tolerance, set_time);
}

TEST(MatchFrames, FramesInStepFormOneSet) {
  uint64_t set_time = 0;
  // Free-running cameras of any phase, within half a frame.
  const auto fate = Match({100, 100 + kFrameNs / 3, 100, 100 + kFrameNs / 4, 100}, kFrameNs / 2,
                          &set_time);
  for (FrameFate f : fate) EXPECT_EQ(f, FrameFate::kInSet);
  EXPECT_EQ(set_time, 100 + kFrameNs / 3);
}

TEST(MatchFrames, CameraAheadWaitsAndCameraBehindIsStale) {
  uint64_t set_time = 0;
  const uint64_t t = 50 * kFrameNs;
  auto fate = Match({t, t, t + 10000000000ull, t, t}, kFrameNs / 2, &set_time);
  EXPECT_EQ(set_time, t);
  EXPECT_EQ(fate[2], FrameFate::kAhead);
  for (int i : {0, 1, 3, 4}) EXPECT_EQ(fate[i], FrameFate::kInSet);

  fate = Match({t, t - 3 * kFrameNs, t, t, t}, kFrameNs / 2, &set_time);
  EXPECT_EQ(set_time, t);
  EXPECT_EQ(fate[1], FrameFate::kStale);
}

TEST(MatchFrames, TiesGoToTheNewestGroup) {
  uint64_t set_time = 0;
  const uint64_t t = 10 * kFrameNs;
  const auto fate = Match({t, t, t + 5 * kFrameNs, t + 5 * kFrameNs}, kFrameNs / 2, &set_time);
  EXPECT_EQ(set_time, t + 5 * kFrameNs);
  EXPECT_EQ(fate[0], FrameFate::kStale);
  EXPECT_EQ(fate[1], FrameFate::kStale);
  EXPECT_EQ(fate[2], FrameFate::kInSet);
  EXPECT_EQ(fate[3], FrameFate::kInSet);
}

TEST(MatchFrames, AnyToleranceAndFramesWithoutTime) {
  uint64_t set_time = 0;
  // The window saturates: every frame is in one set.
  auto fate = Match({1, 5000000000000ull, kNoTimeNs}, kNoTimeNs, &set_time);
  for (FrameFate f : fate) EXPECT_EQ(f, FrameFate::kInSet);
  EXPECT_EQ(set_time, 5000000000000ull);
  fate = Match({kNoTimeNs, kNoTimeNs}, kFrameNs, &set_time);
  for (FrameFate f : fate) EXPECT_EQ(f, FrameFate::kInSet);
  EXPECT_EQ(set_time, kNoTimeNs);
}

// The default rig's masks of the given balls.
std::vector<mcv::View> ViewsOf(const std::vector<std::shared_ptr<const mcv::Shape>>& shapes) {
  static const std::vector<mcv::Camera> rig = mcv::DefaultRig();
  mcv::Scene scene;
  scene.objects = shapes;
  std::vector<mcv::View> views;
  for (const mcv::Camera& cam : rig) views.push_back({cam, mcv::RenderMask(cam, scene)});
  return views;
}

std::shared_ptr<const mcv::Shape> Ball(double dx, double dy, double radius) {
  const cv::Vec3d c = mcv::DefaultRigCentre();
  return mcv::MakeSphere(c + cv::Vec3d(dx, dy, radius), radius);
}

const std::vector<std::string> kNames = {"sink_0", "sink_1", "sink_2", "sink_3", "sink_4"};

mcv::FrameSetParams Params(mcv::TriggerKind trigger) {
  mcv::FrameSetParams p;
  p.trigger = trigger;
  p.measure.estimator.points = 20000;
  p.seed = 7;
  return p;
}

// Three standard errors of the difference of two independent estimates.
double ThreeSigma(const mcv::MeasurementRecord& a, const mcv::MeasurementRecord& b) {
  return 3 * std::hypot(a.stderr_cm3(), b.stderr_cm3());
}

TEST(FrameSetMeasurer, EverySetIsOneMeasureOfTheSetStamped) {
  std::vector<mcv::View> views = ViewsOf({Ball(0, 0, 30)});
  mcv::FrameSetMeasurer measurer;
  mcv::FrameSetParams p = Params(mcv::TriggerKind::kEverySet);
  p.identity = {"lane3", "9.9.9", "c0ffee"};
  mcv::SetStamp stamp;
  stamp.pts_ns = 1000;
  stamp.running_time_ns = 2000;
  stamp.utc = "2026-12-21T20:31:14.123456Z";
  for (uint64_t set = 0; set < 2; ++set) {
    const mcv::FrameSetResult got = measurer.Measure(views, kNames, 0, stamp, p);
    ASSERT_EQ(got.skipped, mcv::SetSkip::kNone);
    ASSERT_EQ(got.records.size(), 1u);
    // The same as the set measured directly, with the set's own seed.
    mcv::MeasureParams mp = p.measure;
    mp.estimator.seed = mcv::MixSeed(p.seed + set);
    mp.top_view = 0;
    mcv::MeasurementRecord want = mcv::Measure(views, kNames, mp);
    want.views = 5;
    want.set_index = set;
    want.pts_ns = 1000;
    want.running_time_ns = 2000;
    // The identity: the set's utc, the element's lane, software, seed and
    // calibration, and an id of them.
    want.utc = stamp.utc;
    want.lane = "lane3";
    want.software = "9.9.9";
    want.calibration = "c0ffee";
    want.seed = 7;
    want.id = "lane3/2026-12-21T20:31:14.123456Z/" + std::to_string(set) + "/0";
    EXPECT_EQ(got.records[0].ToJson(), want.ToJson());
    EXPECT_TRUE(got.records[0].complete);
    EXPECT_EQ(got.shown.size(), 1u);
  }
  EXPECT_EQ(measurer.sets(), 2u);

  // A camera missing from the set: named, and the record is not complete.
  std::vector<mcv::View> four(views.begin(), views.begin() + 4);
  stamp.missing = {"sink_4"};
  const mcv::FrameSetResult got = measurer.Measure(four, {kNames.begin(), kNames.begin() + 4}, 0,
                                                   stamp, p);
  ASSERT_EQ(got.records.size(), 1u);
  EXPECT_FALSE(got.records[0].complete);
  EXPECT_EQ(got.records[0].missing, std::vector<std::string>{"sink_4"});
  EXPECT_EQ(got.records[0].views, 4);
  EXPECT_EQ(got.records[0].set_index, 2u);
}

TEST(FrameSetMeasurer, SeveralObjectsInOneSetAreMeasuredEachAlone) {
  const auto a = Ball(-60, 35, 28), b = Ball(60, -35, 22);
  std::vector<mcv::View> both = ViewsOf({a, b});
  mcv::FrameSetMeasurer measurer;
  const mcv::FrameSetParams p = Params(mcv::TriggerKind::kEverySet);
  const mcv::FrameSetResult got = measurer.Measure(both, kNames, 0, {}, p);
  ASSERT_EQ(got.records.size(), 2u);
  // Each against its ball alone in the same rig.
  std::vector<mcv::MeasurementRecord> alone;
  for (const auto& ball : {a, b}) {
    std::vector<mcv::View> views = ViewsOf({ball});
    mcv::FrameSetMeasurer one;
    alone.push_back(one.Measure(views, kNames, 0, {}, p).records.at(0));
  }
  std::multiset<int> matched;
  for (const mcv::MeasurementRecord& r : got.records) {
    EXPECT_TRUE(r.complete) << r.ToJson();
    int best = std::fabs(r.volume_cm3() - alone[0].volume_cm3()) <
                       std::fabs(r.volume_cm3() - alone[1].volume_cm3())
                   ? 0
                   : 1;
    matched.insert(best);
    EXPECT_NEAR(r.volume_cm3(), alone[best].volume_cm3(), ThreeSigma(r, alone[best])) << r.ToJson();
  }
  EXPECT_EQ(matched.count(0), 1u);
  EXPECT_EQ(matched.count(1), 1u);
}

TEST(FrameSetMeasurer, PerObjectGivesOneRecordPerObjectAsItLeaves) {
  // Two balls on a belt, 20 mm a set (within the tracker's 30 mm gate);
  // the first leaves the views, the second is still in view when the
  // stream ends.
  mcv::FrameSetMeasurer measurer;
  const mcv::FrameSetParams p = Params(mcv::TriggerKind::kPerObject);
  std::vector<mcv::MeasurementRecord> records;
  const int sets = 18;
  for (int set = 0; set < sets; ++set) {
    std::vector<mcv::View> views = ViewsOf(
        {Ball(-20 + 20.0 * set, 30, 28), Ball(-200 + 20.0 * set, -30, 24)});
    const mcv::FrameSetResult got = measurer.Measure(views, kNames, 0, {}, p);
    EXPECT_EQ(got.skipped, mcv::SetSkip::kNone);
    for (const mcv::MeasurementRecord& r : got.records) records.push_back(r);
  }
  EXPECT_EQ(measurer.sets(), static_cast<uint64_t>(sets));
  const size_t before_end = records.size();
  for (const mcv::MeasurementRecord& r : measurer.Finish()) records.push_back(r);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(before_end, 1u) << "the first ball leaves before the end";
  EXPECT_NE(records[0].object_id, records[1].object_id);
  EXPECT_FALSE(records[0].sets.empty());
  // Each ball's combined record against the ball alone in the middle of
  // the views (the median of the per-set volumes; the per-set spread is
  // the estimator's own).
  const double radius[2] = {28, 24};
  for (int k = 0; k < 2; ++k) {
    std::vector<mcv::View> views = ViewsOf({Ball(0, 0, radius[k])});
    mcv::FrameSetMeasurer one;
    const mcv::MeasurementRecord alone =
        one.Measure(views, kNames, 0, {}, Params(mcv::TriggerKind::kEverySet)).records.at(0);
    EXPECT_NEAR(records[k].volume_cm3(), alone.volume_cm3(), ThreeSigma(records[k], alone))
        << records[k].ToJson();
  }
  // Nothing more once finished.
  EXPECT_TRUE(measurer.Finish().empty());
}

TEST(FrameSetMeasurer, SetsThatCannotBeMeasuredAreSkippedUncounted) {
  std::vector<mcv::View> views = ViewsOf({Ball(0, 0, 30)});
  mcv::FrameSetMeasurer measurer;
  mcv::FrameSetParams p = Params(mcv::TriggerKind::kEverySet);
  std::vector<mcv::View> one(views.begin(), views.begin() + 1);
  EXPECT_EQ(measurer.Measure(one, {"sink_0"}, 0, {}, p).skipped, mcv::SetSkip::kTooFewViews);
  p.trigger = mcv::TriggerKind::kPerObject;
  const mcv::FrameSetResult got = measurer.Measure(views, kNames, -1, {}, p);
  EXPECT_EQ(got.skipped, mcv::SetSkip::kNoTopView);
  EXPECT_TRUE(got.records.empty());
  EXPECT_EQ(measurer.sets(), 0u);
}

TEST(FrameSetMeasurer, CancelledSetThrowsAndIsNotCounted) {
  std::vector<mcv::View> views = ViewsOf({Ball(0, 0, 30)});
  mcv::FrameSetMeasurer measurer;
  mcv::FrameSetParams p = Params(mcv::TriggerKind::kEverySet);
  std::atomic<bool> cancel(true);
  p.measure.estimator.cancel = &cancel;
  EXPECT_THROW(measurer.Measure(views, kNames, 0, {}, p), mcv::Cancelled);
  EXPECT_EQ(measurer.sets(), 0u);
  cancel = false;
  EXPECT_EQ(measurer.Measure(views, kNames, 0, {}, p).records.at(0).set_index, 0u);
}

}  // namespace
