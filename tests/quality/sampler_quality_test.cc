// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Randomized quasi-Monte Carlo against pseudo-random points on the paper's
// ball (exact masks, tight box): at equal N the Sobol' spread is several
// times smaller, its reported standard error matches its spread, and the
// Owen scramble is exactly uniform and keeps the net structure.
#include "core/bounds.h"
#include "core/estimator.h"
#include "core/sampler.h"
#include "quality_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mcv {
namespace {

struct Spread {
  double mean = 0, sd = 0, mean_se = 0;
};

Spread Repeat(SamplerKind kind, uint64_t n, int runs) {
  const std::vector<View>& views = quality::BallViews();
  const Box box = TightBox(views);
  std::vector<double> v;
  Spread s;
  for (int r = 0; r < runs; ++r) {
    EstimatorParams p;
    p.sampler = kind;
    p.points = n;
    p.seed = MixSeed(300 + r);
    const VolumeEstimate e = EstimateVolume(views, box, p);
    v.push_back(e.volume_mm3);
    s.mean_se += e.stderr_mm3 / runs;
  }
  for (double x : v) s.mean += x / runs;
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean) / (runs - 1);
  s.sd = std::sqrt(s.sd);
  return s;
}

// With 30 runs each, the ratio of two sample standard deviations of equal
// true spread exceeds 0.6 with probability above 0.99 (F(29, 29) at 0.36 is
// far in its tail); the measured ratio is about 0.25 at 2^15 points.
TEST(QmcQuality, SobolSpreadIsSmallerThanRandomAtEqualN) {
  for (uint64_t n : {8192u, 32768u}) {
    const Spread random = Repeat(SamplerKind::kRandom, n, 30);
    const Spread sobol = Repeat(SamplerKind::kSobol, n, 30);
    std::printf("N %llu: random sd %.1f mm^3, Sobol' sd %.1f mm^3 (ratio %.3f)\n",
                (unsigned long long)n, random.sd, sobol.sd, sobol.sd / random.sd);
    EXPECT_LT(sobol.sd, 0.6 * random.sd) << "N " << n;
    // Both estimate the same hull: means within 4 standard errors of each other.
    const double se = std::hypot(random.sd, sobol.sd) / std::sqrt(30.0);
    EXPECT_LE(std::abs(random.mean - sobol.mean), 4 * se);
  }
}

// The reported standard error of Sobol' matches the observed spread: with
// 40 runs s / sigma is within [0.66, 1.38] at 0.1 %; the mean reported SE is
// slightly low (c4 of 13 randomizations, 0.98) and noisy by about 3 %.
TEST(QmcQuality, SobolStandardErrorMatchesItsSpread) {
  const Spread sobol = Repeat(SamplerKind::kSobol, 100000, 40);
  std::printf("N 1e5: Sobol' sd %.1f mm^3 (%.4f %%), mean reported SE %.1f mm^3\n", sobol.sd,
              100 * sobol.sd / sobol.mean, sobol.mean_se);
  EXPECT_GT(sobol.sd, 0.62 * sobol.mean_se);
  EXPECT_LT(sobol.sd, 1.45 * sobol.mean_se);
  // And it agrees with the dense hull within 4 of its standard errors.
  double hull_se;
  const double hull = quality::BallHullMm3(&hull_se);
  EXPECT_LE(std::abs(sobol.mean - hull), 4 * std::hypot(sobol.sd / std::sqrt(40.0), hull_se));
}

// Owen scrambling is a nested permutation: digit j of the output depends
// only on digits 0..j of the input, and it is a bijection on each prefix.
TEST(QmcQuality, OwenScrambleIsANestedPermutation) {
  for (uint64_t seed : {1ull, 0x123456789abcdefull}) {
    for (int j = 1; j <= 12; ++j) {
      const uint32_t top = 0xffffffffu << (32 - j);
      std::vector<bool> seen(size_t{1} << j, false);
      for (uint32_t prefix = 0; prefix < (1u << j); ++prefix) {
        const uint32_t x = prefix << (32 - j);
        const uint32_t y = OwenScramble(x, seed) & top;
        // Changing lower digits never changes the first j output digits.
        EXPECT_EQ(OwenScramble(x | 0x12345u >> j, seed) & top, y);
        ASSERT_FALSE(seen[y >> (32 - j)]) << "j " << j;
        seen[y >> (32 - j)] = true;
      }
    }
  }
}

}  // namespace
}  // namespace mcv
