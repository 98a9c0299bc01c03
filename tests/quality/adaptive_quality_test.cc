// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Adaptive N: it meets its target, reports every point it drew, respects
// the cap, and stays unbiased against the dense hull.
#include "core/adaptive.h"
#include "core/bounds.h"
#include "core/measure.h"
#include "quality_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mcv {
namespace {

TEST(AdaptiveQuality, MeetsItsTargetAndReportsItsPoints) {
  const std::vector<View>& views = quality::BallViews();
  const Box box = TightBox(views);
  double hull_se;
  const double hull = quality::BallHullMm3(&hull_se);
  for (double target : {1e-3, 3e-4}) {
    EstimatorParams p;
    p.points = 10000;
    p.seed = 17;
    AdaptiveInfo info;
    const VolumeEstimate e = EstimateVolumeAdaptive(views, box, p, target, 20000000, &info);
    SCOPED_TRACE("target " + std::to_string(target));
    EXPECT_TRUE(info.reached);
    EXPECT_LE(e.stderr_mm3 / e.volume_mm3, target);
    EXPECT_GT(e.points, 10000u);  // 10,000 Sobol' points give about 0.4 %
    EXPECT_GT(info.batches, 1);
    EXPECT_LE(std::abs(e.volume_mm3 - hull), 4 * std::hypot(e.stderr_mm3, hull_se));
  }
}

TEST(AdaptiveQuality, StopsAtMaxPoints) {
  const std::vector<View>& views = quality::BallViews();
  EstimatorParams p;
  p.points = 10000;
  p.seed = 5;
  AdaptiveInfo info;
  const VolumeEstimate e = EstimateVolumeAdaptive(views, TightBox(views), p, 1e-7, 300000, &info);
  EXPECT_FALSE(info.reached);
  EXPECT_GE(e.points, 300000u * 7 / 8);
  EXPECT_LE(e.points, 300000u * 9 / 8);  // whole randomizations: at most 1/8 over
}

TEST(AdaptiveQuality, NoTargetIsThePlainEstimate) {
  const std::vector<View>& views = quality::BallViews();
  const Box box = TightBox(views);
  EstimatorParams p;
  p.points = 50000;
  p.seed = 8;
  const VolumeEstimate a = EstimateVolumeAdaptive(views, box, p, 0, 1000000);
  const VolumeEstimate b = EstimateVolume(views, box, p);
  EXPECT_EQ(a.volume_mm3, b.volume_mm3);
  EXPECT_EQ(a.points, b.points);
  // A target the first batch already meets changes nothing either.
  const VolumeEstimate c = EstimateVolumeAdaptive(views, box, p, 0.5, 1000000);
  EXPECT_EQ(c.volume_mm3, b.volume_mm3);
}

// Over 40 runs the mean of the adaptive estimates is within 4 of its
// standard errors of the dense hull: the stopping rule adds no visible bias.
TEST(AdaptiveQuality, StoppingRuleDoesNotBias) {
  const std::vector<View>& views = quality::BallViews();
  const Box box = TightBox(views);
  double hull_se;
  const double hull = quality::BallHullMm3(&hull_se);
  const int runs = 40;
  double sum = 0, sum_sq = 0;
  for (int r = 0; r < runs; ++r) {
    EstimatorParams p;
    p.points = 4096;
    p.seed = MixSeed(700 + r);
    const VolumeEstimate e = EstimateVolumeAdaptive(views, box, p, 1e-3, 10000000);
    sum += e.volume_mm3;
    sum_sq += e.volume_mm3 * e.volume_mm3;
  }
  const double mean = sum / runs, sd = std::sqrt((sum_sq - runs * mean * mean) / (runs - 1));
  EXPECT_LE(std::abs(mean - hull), 4 * std::hypot(sd / std::sqrt(double(runs)), hull_se))
      << "mean " << mean << " hull " << hull << " sd " << sd;
}

TEST(AdaptiveQuality, MeasureRecordsThePointsUsed) {
  MeasureParams mp;
  mp.estimator.points = 10000;
  mp.estimator.seed = 3;
  mp.target_rel_error = 5e-4;
  mp.max_points = 5000000;
  const MeasurementRecord r = Measure(quality::BallViews(), {}, mp);
  EXPECT_TRUE(r.note.empty()) << r.note;
  EXPECT_GT(r.estimate.points, 10000u);
  EXPECT_LE(r.stderr_cm3() / r.volume_cm3(), 5e-4);
  EXPECT_NE(r.ToJson().find("\"points\":" + std::to_string(r.estimate.points)), std::string::npos);
}

}  // namespace
}  // namespace mcv
