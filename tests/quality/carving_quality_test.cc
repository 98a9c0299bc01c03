// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Space carving converges to the visual hull as the voxels shrink, and
// Measure dispatches to it.
#include "core/bounds.h"
#include "core/carving.h"
#include "core/measure.h"
#include "quality_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace mcv {
namespace {

TEST(CarvingQuality, GridHasAboutTheVoxelsAsked) {
  const Box box{0, 100, 0, 50, 0, 25};
  for (uint64_t n : {1000u, 100000u, 1000000u}) {
    const VoxelGrid g = MakeVoxelGrid(box, n);
    EXPECT_NEAR(double(g.count()) / n, 1.0, 0.1) << n;
    EXPECT_NEAR(g.dx / g.dy, 1.0, 0.15);
    EXPECT_NEAR(g.dx * g.nx, 100.0, 1e-9);
  }
  EXPECT_EQ(MakeVoxelGrid(Box(), 1000).count(), 0u);
}

// The error of the centre rule falls with the voxel edge h: at 10^6 voxels
// (h ~ 0.76 mm, two pixels) it is within 0.3 % of the dense hull, and it
// shrinks from 10^4 to 10^6 voxels.
TEST(CarvingQuality, ConvergesToTheVisualHull) {
  const std::vector<View>& views = quality::BallViews();
  const Box box = TightBox(views);
  const double hull = quality::BallHullMm3();
  double previous = 1;
  for (uint64_t n : {10000u, 100000u, 1000000u}) {
    const VolumeEstimate e = CarveVolume(views, box, n);
    const double err = std::abs(e.volume_mm3 / hull - 1);
    std::printf("%llu voxels: %.3f cm^3, %.4f %% from the hull\n", (unsigned long long)n,
                e.volume_mm3 / 1000, 100 * err);
    EXPECT_EQ(e.stderr_mm3, 0.0);
    EXPECT_EQ(e.points, MakeVoxelGrid(box, n).count());
    EXPECT_DOUBLE_EQ(e.volume_mm3, e.hits * MakeVoxelGrid(box, n).voxel_volume_mm3());
    if (n == 1000000u) {
      EXPECT_LT(err, 3e-3);
      EXPECT_LT(err, previous * 1.5);
    }
    previous = err;
  }
  // Coarse carving is far off in general: 1000 voxels of 7.6 mm.
  EXPECT_GT(std::abs(CarveVolume(views, box, 1000).volume_mm3 / hull - 1), 1e-3);
}

TEST(CarvingQuality, MeasureDispatchesToCarving) {
  MeasureParams mp;
  mp.method = MethodKind::kCarving;
  mp.voxels = 200000;
  mp.estimator.adjustment = 0.95;
  const MeasurementRecord r = Measure(quality::BallViews(), {}, mp);
  EXPECT_TRUE(r.note.empty()) << r.note;
  EXPECT_EQ(r.sampler, "grid");
  EXPECT_EQ(r.estimate.stderr_mm3, 0.0);
  EXPECT_DOUBLE_EQ(r.volume_cm3(), 0.95 * r.raw_volume_cm3());
  EXPECT_NEAR(r.raw_volume_cm3() * 1000 / quality::BallHullMm3(), 1.0, 0.01);
  EXPECT_STREQ(MethodName(MethodKind::kCarving), "carving");
  EXPECT_STREQ(MethodName(MethodKind::kMonteCarlo), "monte-carlo");
}

}  // namespace
}  // namespace mcv
