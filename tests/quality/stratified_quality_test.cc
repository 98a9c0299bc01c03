// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The opt-in stratified estimator (EstimateVolumeStratified): its cell
// classification never misjudges a point, it is unbiased against the dense
// visual hull within its standard error, its reported standard error matches
// the observed spread, and its spread at N = 1e5 is below the plain
// estimator's (the figures printed here are in docs/ACCURACY.md).
#include "core/bounds.h"
#include "core/carving.h"
#include "core/estimator.h"
#include "quality_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace mcv::quality {
namespace {

bool InsideAll(const std::vector<View>& views, const cv::Vec3d& x) {
  for (const View& v : views)
    if (!InsideSilhouette(v, x)) return false;
  return true;
}

// Every point of an "inside" cell is inside every silhouette, every point of
// an "outside" cell outside some silhouette: checked on random points of
// every such cell (and on its corners, where a wrong bound would show first).
TEST(StratifiedTest, CellClassificationIsConservative) {
  const std::vector<View>& views = BallViews();
  const Box box = TightBox(views);
  const VoxelGrid g = MakeVoxelGrid(box, 32768);
  const std::vector<CellClass> cls = ClassifyCells(views, box, g.nx, g.ny, g.nz);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  uint64_t counts[3] = {0, 0, 0}, checked = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const CellClass c = cls[size_t(i) + size_t(g.nx) * (size_t(j) + size_t(g.ny) * k)];
        ++counts[static_cast<int>(c)];
        if (c == CellClass::kBoundary) continue;
        for (int s = 0; s < 8 + 8; ++s) {
          const double a = s < 8 ? (s & 1) : u01(rng), b = s < 8 ? ((s >> 1) & 1) : u01(rng),
                       d = s < 8 ? ((s >> 2) & 1) : u01(rng);
          const cv::Vec3d x(box.x_l + (i + a) * g.dx, box.y_l + (j + b) * g.dy,
                            box.z_l + (k + d) * g.dz);
          ASSERT_EQ(InsideAll(views, x), c == CellClass::kInside)
              << "cell " << i << "," << j << "," << k << " point " << s;
          ++checked;
        }
      }
  std::printf(
      "grid %dx%dx%d: %llu inside, %llu boundary, %llu outside cells; %llu points checked\n", g.nx,
      g.ny, g.nz, (unsigned long long)counts[2], (unsigned long long)counts[1],
      (unsigned long long)counts[0], (unsigned long long)checked);
  EXPECT_GT(counts[2], 0u);
  EXPECT_GT(counts[0], 0u);
  EXPECT_GT(counts[1], 0u);
}

struct Spread {
  double mean = 0, sd = 0, mean_se = 0;
};

template <typename F>
Spread Repeat(int runs, F estimate) {
  Spread s;
  double sum = 0, sum_sq = 0, se = 0;
  for (int r = 0; r < runs; ++r) {
    const VolumeEstimate e = estimate(static_cast<uint64_t>(1000 + r));
    sum += e.volume_mm3;
    sum_sq += e.volume_mm3 * e.volume_mm3;
    se += e.stderr_mm3;
  }
  s.mean = sum / runs;
  s.sd = std::sqrt(std::max(0.0, (sum_sq - runs * s.mean * s.mean) / (runs - 1)));
  s.mean_se = se / runs;
  return s;
}

// 100 measurements at N = 1e5 (default sampler and randomizations, tight
// box), stratified and plain, on the same seeds.
TEST(StratifiedTest, UnbiasedHonestAndTighterThanPlainAtN1e5) {
  const std::vector<View>& views = BallViews();
  const Box box = TightBox(views);
  double hull_se = 0;
  const double hull = BallHullMm3(&hull_se);
  constexpr int kRuns = 100;
  EstimatorParams p;
  p.points = 100000;
  StratifiedInfo info;
  const Spread strat = Repeat(kRuns, [&](uint64_t seed) {
    EstimatorParams q = p;
    q.seed = seed;
    return EstimateVolumeStratified(views, box, q, 32768, &info);
  });
  const Spread plain = Repeat(kRuns, [&](uint64_t seed) {
    EstimatorParams q = p;
    q.seed = seed;
    return EstimateVolume(views, box, q);
  });
  const double abs_err_mean = [&] {
    double s = 0;
    for (int r = 0; r < kRuns; ++r) {
      EstimatorParams q = p;
      q.seed = static_cast<uint64_t>(1000 + r);
      s += std::abs(EstimateVolumeStratified(views, box, q).volume_mm3 - hull);
    }
    return s / kRuns;
  }();
  std::printf("dense hull %.1f +- %.1f mm^3; boundary cells %llu of %d (%.1f %% of the box)\n",
              hull, hull_se, (unsigned long long)info.boundary, info.nx * info.ny * info.nz,
              100.0 * info.boundary_mm3 / box.VolumeMm3());
  std::printf(
      "stratified: mean %.1f, CV %.4f %%, mean reported SE %.4f %%, mean abs error vs hull %.4f "
      "%%\n",
      strat.mean, 100 * strat.sd / strat.mean, 100 * strat.mean_se / strat.mean,
      100 * abs_err_mean / hull);
  std::printf("plain:      mean %.1f, CV %.4f %%, mean reported SE %.4f %%\n", plain.mean,
              100 * plain.sd / plain.mean, 100 * plain.mean_se / plain.mean);
  // Unbiased: the mean of 100 within 4 standard errors (its own and the
  // dense hull's) of the hull.
  EXPECT_NEAR(strat.mean, hull, 4 * std::sqrt(strat.sd * strat.sd / kRuns + hull_se * hull_se));
  // Honest: the observed spread against the mean reported SE, within the
  // chi-square(99) 0.1 % quantiles of a sample SD (0.73 .. 1.30) widened
  // by 3 SDs of the mean of 100 reported SEs (each from 13 randomizations,
  // relative SD 1 / sqrt(24); of the mean, 2 %): 0.67 .. 1.38.
  EXPECT_GT(strat.sd / strat.mean_se, 0.67);
  EXPECT_LT(strat.sd / strat.mean_se, 1.38);
  // Tighter: the variance ratio plain / stratified above the F(99, 99)
  // 0.1 % quantile, 1.86 (the SD ratio above 1.36).
  EXPECT_GT(plain.sd / strat.sd, 1.36);
}

}  // namespace
}  // namespace mcv::quality
