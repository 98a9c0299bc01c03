// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The Monte Carlo estimator against known answers: an analytic sphere, and
// exact silhouettes of the paper's ball seen by the five-camera rig, with
// tolerances from the estimator's own standard error.
#include "core/bounds.h"
#include "core/estimator.h"
#include "inside_all.h"
#include "test_rig.h"

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <vector>

namespace mcv {
namespace {

using test::Ellipsoid;
using test::InsideAll;

const char* Name(SamplerKind k) { return k == SamplerKind::kRandom ? "random" : "sobol"; }

EstimatorParams Params(SamplerKind kind, uint64_t points, uint64_t seed) {
  EstimatorParams p;
  p.sampler = kind;
  p.points = points;
  p.seed = seed;
  return p;
}

// The analytic sphere r = 36.8 mm (the paper's ball) in a box 10 % wider
// than it on each side: hit fraction pi/6 / 1.1^3 = 0.39.
struct AnalyticBall {
  Ellipsoid ball = test::PaperBall();
  Box box;
  AnalyticBall() {
    const double h = 1.1 * ball.semi_axes[0];
    const cv::Vec3d& c = ball.centre;
    box = {c[0] - h, c[0] + h, c[1] - h, c[1] + h, c[2] - h, c[2] + h};
  }
  VolumeEstimate Estimate(const EstimatorParams& p) const {
    const Ellipsoid& b = ball;
    return EstimateVolume([&b](const cv::Vec3d& x) { return b.Inside(x); }, box, p);
  }
};

// Quantile of chi-square with k degrees of freedom at standard normal
// quantile z (Wilson-Hilferty; within 0.2 % of the exact value for k ~ 50).
double ChiSquareQuantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1 - a + z * std::sqrt(a), 3);
}

// c4(n) = E[s] / sigma for a sample of n normal values.
double C4(double n) {
  return std::sqrt(2.0 / (n - 1)) * std::exp(std::lgamma(n / 2) - std::lgamma((n - 1) / 2));
}

TEST(EstimatorTest, AnalyticSphereWithinThreeStandardErrors) {
  const AnalyticBall s;
  const double truth = s.ball.VolumeMm3();
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol})
    for (uint64_t n : {10000u, 30000u, 100000u})
      for (uint64_t seed : {1u, 2u, 3u}) {
        const VolumeEstimate e = s.Estimate(Params(kind, n, seed));
        SCOPED_TRACE(std::string(Name(kind)) + " N " + std::to_string(n) + " seed " +
                     std::to_string(seed));
        EXPECT_GE(e.points, n);
        EXPECT_GT(e.stderr_mm3, 0.0);
        EXPECT_LE(std::abs(e.volume_mm3 - truth), 3 * e.stderr_mm3)
            << e.volume_mm3 << " +- " << e.stderr_mm3 << " vs " << truth;
      }
}

TEST(EstimatorTest, RandomStandardErrorIsTheBinomialOne) {
  const AnalyticBall s;
  const VolumeEstimate e = s.Estimate(Params(SamplerKind::kRandom, 50000, 9));
  ASSERT_EQ(e.points, 50000u);
  const double p = double(e.hits) / double(e.points);
  EXPECT_DOUBLE_EQ(e.raw_volume_mm3, s.box.VolumeMm3() * p);
  EXPECT_DOUBLE_EQ(e.stderr_mm3, s.box.VolumeMm3() * std::sqrt(p * (1 - p) / 50000));
  EXPECT_DOUBLE_EQ(e.hit_fraction(), p);
  EXPECT_DOUBLE_EQ(e.box_volume_mm3, s.box.VolumeMm3());
}

struct Spread {
  double mean = 0, sd = 0, mean_stderr = 0;
};

Spread Repeat(const AnalyticBall& s, SamplerKind kind, uint64_t n, int runs) {
  std::vector<double> v, se;
  for (int r = 0; r < runs; ++r) {
    const VolumeEstimate e = s.Estimate(Params(kind, n, 1000 + r));
    v.push_back(e.volume_mm3);
    se.push_back(e.stderr_mm3);
  }
  Spread out;
  for (double x : v) out.mean += x / runs;
  for (double x : v) out.sd += (x - out.mean) * (x - out.mean) / (runs - 1);
  out.sd = std::sqrt(out.sd);
  for (double x : se) out.mean_stderr += x / runs;
  return out;
}

// Over M = 50 seeds, the spread of the estimates must match the standard
// error they report. (M - 1) s^2 / sigma^2 is chi-square with 49 degrees of
// freedom, so at two-sided 0.1 % (z = 3.29) s / sigma lies in
// [sqrt(22.7 / 49), sqrt(88.3 / 49)] = [0.68, 1.34]. The binomial standard
// error is exact up to the 0.3 % noise of p; Sobol's is itself estimated from
// R = 16 randomizations: its mean over 50 runs is c4(16) sigma = 0.983 sigma
// with a relative noise of sqrt(1 - c4^2) / c4 / sqrt(50) = 2.6 %, which at
// z = 3.29 widens the interval to about [0.64, 1.49].
TEST(EstimatorTest, ReportedStandardErrorIsHonest) {
  const AnalyticBall s;
  const int runs = 50;
  const double z = 3.29;
  const double s_lo = std::sqrt(ChiSquareQuantile(runs - 1, -z) / (runs - 1));
  const double s_hi = std::sqrt(ChiSquareQuantile(runs - 1, z) / (runs - 1));
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol})
    for (uint64_t n : {4096u, 16384u}) {
      double lo = s_lo, hi = s_hi;
      if (kind == SamplerKind::kSobol) {
        const double c4 = C4(EstimatorParams().replicates);
        const double rel = std::sqrt(1 - c4 * c4) / c4 / std::sqrt(runs);
        lo = s_lo / (c4 * (1 + z * rel));
        hi = s_hi / (c4 * (1 - z * rel));
      }
      const Spread sp = Repeat(s, kind, n, runs);
      const double ratio = sp.sd / sp.mean_stderr;
      std::printf(
          "%s N %llu: sd of %d estimates %.2f mm^3, mean reported stderr %.2f mm^3, "
          "ratio %.3f (allowed [%.3f, %.3f])\n",
          Name(kind), static_cast<unsigned long long>(n), runs, sp.sd, sp.mean_stderr, ratio, lo,
          hi);
      EXPECT_GE(ratio, lo) << Name(kind) << " N " << n;
      EXPECT_LE(ratio, hi) << Name(kind) << " N " << n;
      // The mean of 50 unbiased estimates: within 3.5 of its standard errors.
      EXPECT_NEAR(sp.mean, s.ball.VolumeMm3(), 3.5 * sp.sd / std::sqrt(runs)) << Name(kind);
    }
}

// Randomized quasi-Monte Carlo earns its place: at equal N, the spread of
// Sobol' estimates is several times smaller than of random ones (measured
// 3.0 x at N = 16384, 3.4 x at 10^5). Each sd of 50 runs has a log-normal-ish
// noise of 1 / sqrt(2 * 49) = 0.10 in log, their ratio 0.14, so at z = 3.29
// the observed ratio is within a factor 1.6 of the true one: asserting 1.5 x
// is safe for a true 3 x, and a Sobol' sampler no better than random would
// pass it with a probability of 0.2 %. The reported standard errors are
// averages of 50 and known to a few percent: asserted at 2.5 x.
TEST(EstimatorTest, SobolSpreadIsSmallerThanRandomAtEqualN) {
  const AnalyticBall s;
  for (uint64_t n : {16384u, 100000u}) {
    const Spread random = Repeat(s, SamplerKind::kRandom, n, 50);
    const Spread sobol = Repeat(s, SamplerKind::kSobol, n, 50);
    std::printf(
        "N %llu: sd random %.2f mm^3 (%.3f %%), sobol %.2f mm^3 (%.3f %%), ratio %.2f; "
        "mean reported stderr ratio %.2f\n",
        static_cast<unsigned long long>(n), random.sd, 100 * random.sd / s.ball.VolumeMm3(),
        sobol.sd, 100 * sobol.sd / s.ball.VolumeMm3(), random.sd / sobol.sd,
        random.mean_stderr / sobol.mean_stderr);
    EXPECT_GT(random.sd / sobol.sd, 1.5) << "N " << n;
    EXPECT_GT(random.mean_stderr / sobol.mean_stderr, 2.5) << "N " << n;
  }
}

TEST(EstimatorTest, AdjustmentMultipliesVolumeAndStandardError) {
  const AnalyticBall s;
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol}) {
    EstimatorParams p = Params(kind, 20000, 4);
    const VolumeEstimate plain = s.Estimate(p);
    p.adjustment = 0.93;
    const VolumeEstimate adjusted = s.Estimate(p);
    EXPECT_EQ(adjusted.hits, plain.hits);
    EXPECT_EQ(adjusted.points, plain.points);
    EXPECT_EQ(adjusted.adjustment, 0.93);
    EXPECT_EQ(plain.adjustment, 1.0);
    EXPECT_DOUBLE_EQ(adjusted.raw_volume_mm3, plain.volume_mm3);
    EXPECT_DOUBLE_EQ(adjusted.raw_stderr_mm3, plain.stderr_mm3);
    EXPECT_DOUBLE_EQ(adjusted.volume_mm3, 0.93 * plain.volume_mm3);
    EXPECT_DOUBLE_EQ(adjusted.stderr_mm3, 0.93 * plain.stderr_mm3);
    EXPECT_DOUBLE_EQ(plain.raw_volume_mm3, plain.volume_mm3);
  }
}

TEST(EstimatorTest, EmptyBoxOrNoPointsGiveZero) {
  const AnalyticBall s;
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol}) {
    const VolumeEstimate e = s.Estimate(Params(kind, 10000, 1));
    ASSERT_GT(e.volume_mm3, 0.0);
    Box empty = s.box;
    empty.z_u = empty.z_l;  // flat
    for (const Box& box : {Box(), empty}) {
      const VolumeEstimate z = EstimateVolume([](const cv::Vec3d&) { return true; }, box,
                                              Params(kind, 10000, 1));
      EXPECT_EQ(z.volume_mm3, 0.0);
      EXPECT_EQ(z.stderr_mm3, 0.0);
      EXPECT_EQ(z.raw_volume_mm3, 0.0);
      EXPECT_EQ(z.points, 0u);
      EXPECT_EQ(z.hits, 0u);
      EXPECT_EQ(z.box_volume_mm3, 0.0);
      EXPECT_EQ(z.hit_fraction(), 0.0);
    }
    const VolumeEstimate none = s.Estimate(Params(kind, 0, 1));
    EXPECT_EQ(none.volume_mm3, 0.0);
    EXPECT_EQ(none.points, 0u);
    const VolumeEstimate no_views = EstimateVolume(std::vector<View>{}, s.box,
                                                   Params(kind, 1000, 1));
    EXPECT_EQ(no_views.volume_mm3, 0.0);
    EXPECT_EQ(no_views.hits, 0u);
  }
}

TEST(EstimatorTest, FullAndEmptyIndicatorsAreExact) {
  const AnalyticBall s;
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol}) {
    const VolumeEstimate all = EstimateVolume([](const cv::Vec3d&) { return true; }, s.box,
                                              Params(kind, 5000, 1));
    EXPECT_DOUBLE_EQ(all.volume_mm3, s.box.VolumeMm3());
    EXPECT_EQ(all.stderr_mm3, 0.0);
    EXPECT_EQ(all.hits, all.points);
    const VolumeEstimate nothing = EstimateVolume([](const cv::Vec3d&) { return false; }, s.box,
                                                  Params(kind, 5000, 1));
    EXPECT_EQ(nothing.volume_mm3, 0.0);
    EXPECT_EQ(nothing.stderr_mm3, 0.0);
  }
}

TEST(EstimatorTest, PointsAreDrawnInWholeReplicates) {
  const AnalyticBall s;
  // Quasi-Monte Carlo: R >= replicates randomizations of 2^k points each,
  // covering N: N <= points < N (1 + 1 / replicates).
  for (uint64_t n : {1000u, 12345u, 100000u}) {
    const EstimatorParams p = Params(SamplerKind::kSobol, n, 1);
    const uint64_t points = s.Estimate(p).points;
    EXPECT_GE(points, n);
    EXPECT_LT(points, n + n / p.replicates + 1) << n;
    uint64_t block = 1;
    while (block * 2 * p.replicates <= n) block *= 2;
    EXPECT_EQ(points % block, 0u) << n;
    EXPECT_GE(points / block, p.replicates) << n;
  }
  EXPECT_EQ(s.Estimate(Params(SamplerKind::kSobol, 100000, 1)).points, 13u * 8192u);
  EXPECT_EQ(s.Estimate(Params(SamplerKind::kRandom, 1001, 1)).points, 1001u);
  EstimatorParams p = Params(SamplerKind::kSobol, 1000, 1);
  p.replicates = 1;  // the spread needs two at least
  const VolumeEstimate e = s.Estimate(p);
  EXPECT_EQ(e.points, 1024u);  // two randomizations of 512
  EXPECT_GT(e.stderr_mm3, 0.0);
  // Every point drawn is in the box.
  const Box& box = s.box;
  std::atomic<int> outside{0};
  EstimateVolume(
      [&](const cv::Vec3d& x) {
        outside += !box.Contains(x);
        return true;
      },
      box, Params(SamplerKind::kSobol, 20000, 2));
  EXPECT_EQ(outside.load(), 0);
}

// The rig's views of the paper's ball, exact masks, made once per binary.
struct BallViews {
  Ellipsoid ball = test::PaperBall();
  std::vector<View> views = test::ExactViews(test::PaperRig(), ball);
  std::vector<View> distorted = test::ExactViews(
      test::PaperRig({-0.2, 0.04, 0.0008, 0.0004, -0.003, 0.02, -0.004, 0.001}), ball);
  Box box = TightBox(views);
};

const BallViews& B() {
  static const BallViews b;
  return b;
}

// The early exit (a point is rejected at the first view it falls outside)
// must not change which points count: any order of the views, and the
// plain all-views InsideSilhouette test, give the same hits on the same
// point sequence. Through lens distortion too.
TEST(EstimatorTest, ViewOrderAndEarlyExitDoNotChangeHits) {
  for (const auto* views : {&B().views, &B().distorted}) {
    for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol}) {
      const EstimatorParams p = Params(kind, 30000, 5);
      const VolumeEstimate base = EstimateVolume(*views, B().box, p);
      ASSERT_GT(base.hits, 0u);
      std::vector<View> order = *views;
      std::reverse(order.begin(), order.end());
      EXPECT_EQ(EstimateVolume(order, B().box, p).hits, base.hits);
      std::rotate(order.begin(), order.begin() + 2, order.end());
      EXPECT_EQ(EstimateVolume(order, B().box, p).hits, base.hits);
      const auto& vs = *views;
      const VolumeEstimate plain = EstimateVolume(
          [&vs](const cv::Vec3d& x) { return InsideAll(vs, x); }, B().box, p);
      EXPECT_EQ(plain.hits, base.hits) << Name(kind);
      EXPECT_EQ(plain.volume_mm3, base.volume_mm3);
    }
  }
}

// Masks that are windows of larger, padded images (a video frame's stride)
// give the same hits as packed ones.
TEST(EstimatorTest, StridedMasksGiveTheSameHits) {
  std::vector<View> strided = B().views;
  for (View& v : strided) {
    cv::Mat padded(v.mask.rows + 5, v.mask.cols + 37, CV_8UC1, cv::Scalar(255));
    v.mask.copyTo(padded(cv::Rect(11, 2, v.mask.cols, v.mask.rows)));
    v.mask = padded(cv::Rect(11, 2, v.mask.cols, v.mask.rows));
    ASSERT_FALSE(v.mask.isContinuous());
  }
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol}) {
    const EstimatorParams p = Params(kind, 30000, 8);
    EXPECT_EQ(EstimateVolume(strided, B().box, p).hits, EstimateVolume(B().views, B().box, p).hits);
  }
}

// Independent answer: the fraction of a regular grid of n^3 cell centres in
// the box that lies inside all silhouettes.
double GridCount(const std::vector<View>& views, const Box& box, int n) {
  std::vector<long> hits(n, 0);
  cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      long h = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          h += InsideAll(views, box.At((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n));
      hits[k] = h;
    }
  });
  long total = 0;
  for (long h : hits) total += h;
  return box.VolumeMm3() * double(total) / (double(n) * n * n);
}

TEST(EstimatorTest, FiveExactViewsMatchADenseGridCountAndExceedTheBall) {
  const Box& box = B().box;
  // Two grid resolutions: their difference bounds the grid's own error,
  // which must be small beside the Monte Carlo standard errors below.
  const double grid_fine = GridCount(B().views, box, 320);
  const double grid_coarse = GridCount(B().views, box, 200);
  const double truth = B().ball.VolumeMm3();
  std::printf(
      "grid 320^3: %.0f mm^3, 200^3: %.0f mm^3 (%.3f %% apart); ball %.0f mm^3, "
      "hull / ball = %.4f\n",
      grid_fine, grid_coarse, 100 * std::abs(grid_fine - grid_coarse) / grid_fine, truth,
      grid_fine / truth);
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol})
    for (uint64_t seed : {1u, 2u}) {
      const VolumeEstimate e = EstimateVolume(B().views, box, Params(kind, 100000, seed));
      std::printf("%s seed %llu: %.0f +- %.0f mm^3 (%.3f %%), hit fraction %.3f\n", Name(kind),
                  static_cast<unsigned long long>(seed), e.volume_mm3, e.stderr_mm3,
                  100 * e.stderr_mm3 / e.volume_mm3, e.hit_fraction());
      EXPECT_LT(std::abs(grid_fine - grid_coarse), 0.5 * e.stderr_mm3) << "grid too coarse";
      EXPECT_LE(std::abs(e.volume_mm3 - grid_fine), 3 * e.stderr_mm3) << Name(kind);
      // A visual hull holds the object: the estimate is above the ball's
      // volume by more than its own uncertainty.
      EXPECT_GT(e.volume_mm3 - truth, 3 * e.stderr_mm3) << Name(kind);
    }
}

}  // namespace
}  // namespace mcv
