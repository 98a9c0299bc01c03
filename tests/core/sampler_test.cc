// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Samplers: reproducible, independent across seeds and replicates, in
// [0, 1)^3, uniform; the scrambled Sobol' points keep the digital net
// structure (a linear scramble with unit diagonal plus a digital shift maps
// every elementary interval onto one of the same shape).
#include "core/sampler.h"

#include "core/cpu.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <vector>

namespace mcv {
namespace {

struct Point {
  double u[3];
};

std::vector<Point> Draw(Sampler& s, uint64_t seed, uint32_t replicate, size_t n) {
  s.Reset(seed, replicate);
  std::vector<Point> pts(n);
  for (Point& p : pts) s.Next(p.u);
  return pts;
}

// The 32 digits of a Sobol' coordinate: Next returns (state + 0.5) / 2^32.
uint32_t Digits(double u) { return static_cast<uint32_t>(std::floor(u * 4294967296.0)); }

class BothSamplers : public ::testing::TestWithParam<SamplerKind> {
 protected:
  std::unique_ptr<Sampler> Make() const { return MakeSampler(GetParam()); }
};

TEST_P(BothSamplers, SameSeedAndReplicateGiveTheSameSequence) {
  auto a = Make(), b = Make();
  const auto pa = Draw(*a, 42, 3, 10000), pb = Draw(*b, 42, 3, 10000);
  for (size_t i = 0; i < pa.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(pa[i].u[d], pb[i].u[d]) << "point " << i;
}

TEST_P(BothSamplers, ResetRestartsTheSequence) {
  auto s = Make();
  const auto first = Draw(*s, 7, 0, 1000);
  double u[3];
  for (int i = 0; i < 12345; ++i) s->Next(u);
  const auto again = Draw(*s, 7, 0, 1000);
  for (size_t i = 0; i < first.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(first[i].u[d], again[i].u[d]) << "point " << i;
}

TEST_P(BothSamplers, OtherSeedsAndReplicatesGiveOtherSequences) {
  auto s = Make();
  const auto base = Draw(*s, 42, 0, 4096);
  for (const auto& [seed, replicate] : std::vector<std::pair<uint64_t, uint32_t>>{
           {43, 0}, {42, 1}, {0, 0}, {42, 15}, {1ull << 40, 0}}) {
    const auto other = Draw(*s, seed, replicate, 4096);
    int same = 0;
    for (size_t i = 0; i < base.size(); ++i)
      for (int d = 0; d < 3; ++d) same += base[i].u[d] == other[i].u[d];
    EXPECT_EQ(same, 0) << "seed " << seed << " replicate " << replicate;
  }
}

TEST_P(BothSamplers, PointsAreInTheHalfOpenUnitCube) {
  auto s = Make();
  for (uint64_t seed : {0ull, 1ull, 99ull}) {
    s->Reset(seed, 0);
    double u[3], lo = 1, hi = 0;
    for (int i = 0; i < 300000; ++i) {
      s->Next(u);
      for (double x : u) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
      }
    }
    EXPECT_LT(lo, 1e-4);  // and they fill it
    EXPECT_GT(hi, 1 - 1e-4);
  }
}

// Each point of either sampler is uniform on the cube: over many independent
// randomizations, the k-th point's coordinates have mean 1/2 and variance
// 1/12 (checked to 4.5 standard errors of those estimates).
TEST_P(BothSamplers, EveryPointIsUniformOverRandomizations) {
  auto s = Make();
  const int n = 4000;
  for (int k : {0, 1, 5, 100}) {
    double sum[3] = {0, 0, 0}, sum_sq[3] = {0, 0, 0};
    for (int r = 0; r < n; ++r) {
      s->Reset(1000 + r, static_cast<uint32_t>(r % 7));
      double u[3];
      for (int i = 0; i <= k; ++i) s->Next(u);
      for (int d = 0; d < 3; ++d) {
        sum[d] += u[d];
        sum_sq[d] += (u[d] - 0.5) * (u[d] - 0.5);
      }
    }
    for (int d = 0; d < 3; ++d) {
      // mean: sd sqrt(1/12 / n); second moment about 1/2: (u-1/2)^2 has mean
      // 1/12 and variance 1/80 - 1/144 = 1/180.
      EXPECT_NEAR(sum[d] / n, 0.5, 4.5 * std::sqrt(1.0 / 12 / n)) << "point " << k << " dim " << d;
      EXPECT_NEAR(sum_sq[d] / n, 1.0 / 12, 4.5 * std::sqrt(1.0 / 180 / n))
          << "point " << k << " dim " << d;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, BothSamplers,
                         ::testing::Values(SamplerKind::kRandom, SamplerKind::kSobol),
                         [](const ::testing::TestParamInfo<SamplerKind>& info) {
                           return info.param == SamplerKind::kRandom ? "Random" : "Sobol";
                         });

TEST(RandomSamplerTest, MomentsAndIndependenceOfCoordinates) {
  RandomSampler s;
  s.Reset(5, 0);
  const int n = 1 << 20;
  double sum[3] = {0, 0, 0}, cross01 = 0, cross12 = 0;
  for (int i = 0; i < n; ++i) {
    double u[3];
    s.Next(u);
    for (int d = 0; d < 3; ++d) sum[d] += u[d];
    cross01 += (u[0] - 0.5) * (u[1] - 0.5);
    cross12 += (u[1] - 0.5) * (u[2] - 0.5);
  }
  const double se_mean = std::sqrt(1.0 / 12 / n), se_cross = std::sqrt(1.0 / 144 / n);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(sum[d] / n, 0.5, 4.5 * se_mean) << "dim " << d;
  EXPECT_NEAR(cross01 / n, 0.0, 4.5 * se_cross);
  EXPECT_NEAR(cross12 / n, 0.0, 4.5 * se_cross);
}

// Every aligned block of 2^k consecutive Sobol' points puts exactly one point
// in each of the 2^k equal cells of every coordinate, so its mean is within
// 2^-(k+1) of 1/2.
TEST(SobolSamplerTest, EveryBlockStratifiesEachCoordinate) {
  SobolSampler s;
  for (const auto& [seed, replicate] :
       std::vector<std::pair<uint64_t, uint32_t>>{{0, 0}, {17, 3}, {123456789, 15}}) {
    const auto pts = Draw(s, seed, replicate, 1 << 16);
    for (int k = 0; k <= 16; ++k) {
      const size_t block = size_t{1} << k;
      const size_t blocks = std::min<size_t>(pts.size() / block, 8);
      for (size_t b = 0; b < blocks; ++b)
        for (int d = 0; d < 3; ++d) {
          std::vector<bool> seen(block, false);
          double mean = 0;
          for (size_t i = b * block; i < (b + 1) * block; ++i) {
            const size_t cell = static_cast<size_t>(pts[i].u[d] * block);
            ASSERT_FALSE(seen[cell])
                << "k " << k << " block " << b << " dim " << d << " cell " << cell;
            seen[cell] = true;
            mean += pts[i].u[d];
          }
          EXPECT_LE(std::abs(mean / block - 0.5), std::ldexp(1.0, -(k + 1)))
              << "k " << k << " block " << b << " dim " << d;
        }
    }
  }
}

// Number of points of pts[begin, begin + 2^m) in each elementary interval
// with d[j] binary digits in coordinate j (dims = which coordinates).
std::map<uint64_t, int> CountCells(const std::vector<Point>& pts, size_t begin, int m,
                                   const std::vector<int>& dims, const std::vector<int>& d) {
  std::map<uint64_t, int> counts;
  for (size_t i = begin; i < begin + (size_t{1} << m); ++i) {
    uint64_t key = 0;
    for (size_t j = 0; j < dims.size(); ++j)
      if (d[j] > 0) key = (key << d[j]) | (Digits(pts[i].u[dims[j]]) >> (32 - d[j]));
    ++counts[key];
  }
  return counts;
}

// The first two Sobol' coordinates form a (0, 2)-sequence: 2^m aligned
// points put exactly one in every elementary interval of area 2^-m. The
// three form a (1, 3)-sequence (t = sum of the polynomial degrees minus one
// = 0 + 0 + 1): exactly two points in every interval of volume 2^(1-m).
// A wrong direction number breaks one of these at some m.
TEST(SobolSamplerTest, ScrambledPointsKeepTheNetProperty) {
  SobolSampler s;
  for (const auto& [seed, replicate] :
       std::vector<std::pair<uint64_t, uint32_t>>{{0, 0}, {99, 7}}) {
    const auto pts = Draw(s, seed, replicate, 1 << 13);
    for (int m = 1; m <= 12; ++m)
      for (size_t begin : {size_t{0}, size_t{1} << m}) {
        for (int d0 = 0; d0 <= m; ++d0) {
          const auto counts = CountCells(pts, begin, m, {0, 1}, {d0, m - d0});
          EXPECT_EQ(counts.size(), size_t{1} << m) << "m " << m << " split " << d0;
          for (const auto& [cell, count] : counts)
            ASSERT_EQ(count, 1) << "m " << m << " split " << d0;
        }
        for (int d0 = 0; d0 <= m - 1; ++d0)
          for (int d1 = 0; d0 + d1 <= m - 1; ++d1) {
            const int d2 = m - 1 - d0 - d1;
            const auto counts = CountCells(pts, begin, m, {0, 1, 2}, {d0, d1, d2});
            EXPECT_EQ(counts.size(), size_t{1} << (m - 1)) << "m " << m << " " << d0 << d1 << d2;
            for (const auto& [cell, count] : counts)
              ASSERT_EQ(count, 2) << "m " << m << " split " << d0 << "," << d1 << "," << d2;
          }
      }
  }
}

// The randomization is more than a digital shift: a shift alone would make
// the digits of two randomizations differ by the same XOR at every point.
TEST(SobolSamplerTest, LinearScrambleIsActive) {
  SobolSampler s;
  const auto a = Draw(s, 1, 0, 256), b = Draw(s, 1, 1, 256);
  for (int d = 0; d < 3; ++d) {
    std::set<uint32_t> xors;
    for (size_t i = 0; i < a.size(); ++i) xors.insert(Digits(a[i].u[d]) ^ Digits(b[i].u[d]));
    EXPECT_GT(xors.size(), 1u) << "dim " << d;
  }
}

// Points are the centres of 2^-32 cells: never 0 or 1 exactly.
TEST(SobolSamplerTest, PointsAreCellCentres) {
  SobolSampler s;
  const auto pts = Draw(s, 3, 0, 1000);
  for (const Point& p : pts)
    for (double x : p.u) EXPECT_EQ(std::fmod(x * 4294967296.0, 1.0), 0.5);
}

// Fill is a batch form of Next: the same bits, whatever the mix of Fill and
// Next calls, the batch sizes (aligned to eight or not), the scramble, the
// replicate and the instruction set (AVX2 where the CPU has it, scalar:
// core/cpu.h's limit).
TEST(SobolSamplerTest, FillGivesExactlyTheNextSequence) {
  const size_t batches[] = {1, 7, 8, 9, 64, 1000, 3, 4096, 13, 0, 8191, 5};
  size_t total = 0;
  for (size_t b : batches) total += b;
  for (Scramble scramble : {Scramble::kOwen, Scramble::kLinear}) {
    for (bool simd : {true, false}) {
      const ScopedCpuPathLimit limit(simd ? CpuPath::kAvx2 : CpuPath::kScalar);
      if (!simd) {
        ASSERT_FALSE(SobolSampler().FillUsesAvx2());
      }
      for (uint32_t replicate : {0u, 1u, 12u}) {
        SobolSampler ref(scramble), batch(scramble);
        const uint64_t seed = 0x1234567ull + replicate;
        const auto expect = Draw(ref, seed, replicate, total + 100);
        batch.Reset(seed, replicate);
        std::vector<double> got(3 * (total + 100));
        size_t at = 0;
        for (size_t b : batches) {
          batch.Fill(got.data() + 3 * at, b);
          at += b;
          if (b % 2) {  // interleave single Next calls
            batch.Next(got.data() + 3 * at);
            ++at;
          }
        }
        batch.Fill(got.data() + 3 * at, total + 100 - at);
        for (size_t i = 0; i < total + 100; ++i)
          for (int d = 0; d < 3; ++d)
            ASSERT_EQ(got[3 * i + d], expect[i].u[d])
                << "point " << i << " dim " << d << " simd " << simd << " replicate " << replicate
                << (scramble == Scramble::kOwen ? " owen" : " linear");
      }
    }
  }
}

// FillPlanar: the same points, one array per coordinate.
TEST(SobolSamplerTest, FillPlanarGivesExactlyTheNextSequence) {
  const size_t batches[] = {3, 8, 1024, 5, 1000, 16, 1};
  for (Scramble scramble : {Scramble::kOwen, Scramble::kLinear}) {
    // simd 2: AVX-512 where the CPU has it; 1: AVX2 at most; 0: scalar.
    for (int simd : {2, 1, 0}) {
      const ScopedCpuPathLimit limit(simd == 2   ? CpuPath::kAvx512
                                     : simd == 1 ? CpuPath::kAvx2
                                                 : CpuPath::kScalar);
      SobolSampler ref(scramble), batch(scramble);
      if (simd < 2) {
        ASSERT_FALSE(batch.FillUsesAvx512());
      }
      if (simd == 0) {
        ASSERT_FALSE(batch.FillUsesAvx2());
      }
      size_t total = 0;
      for (size_t b : batches) total += b;
      const auto expect = Draw(ref, 77, 4, total);
      batch.Reset(77, 4);
      std::vector<double> x(total), y(total), z(total);
      size_t at = 0;
      for (size_t b : batches) {
        batch.FillPlanar(x.data() + at, y.data() + at, z.data() + at, b);
        at += b;
      }
      for (size_t i = 0; i < total; ++i) {
        ASSERT_EQ(x[i], expect[i].u[0]) << "point " << i << " simd " << simd;
        ASSERT_EQ(y[i], expect[i].u[1]) << "point " << i << " simd " << simd;
        ASSERT_EQ(z[i], expect[i].u[2]) << "point " << i << " simd " << simd;
      }
    }
  }
}

// The same long run through FillPlanar (the AVX-512 path where the CPU has
// it, two blocks a step, so both carries within and between the pairs).
TEST(SobolSamplerTest, FillPlanarMatchesNextOverAMillionPoints) {
  SobolSampler ref, batch;
  ref.Reset(99, 5);
  batch.Reset(99, 5);
  std::vector<double> x(1000), y(1000), z(1000);
  double u[3];
  for (size_t done = 0; done < (1u << 20); done += 1000) {
    batch.FillPlanar(x.data(), y.data(), z.data(), 1000);
    for (size_t i = 0; i < 1000; ++i) {
      ref.Next(u);
      ASSERT_EQ(x[i], u[0]) << "point " << done + i;
      ASSERT_EQ(y[i], u[1]) << "point " << done + i;
      ASSERT_EQ(z[i], u[2]) << "point " << done + i;
    }
  }
}

// A long run: 2^20 points in blocks of 1000 (past many carries of the Gray
// code's index), bit for bit.
TEST(SobolSamplerTest, FillMatchesNextOverAMillionPoints) {
  SobolSampler ref, batch;
  ref.Reset(99, 3);
  batch.Reset(99, 3);
  std::vector<double> got(3 * 1000);
  double u[3];
  for (size_t done = 0; done < (1u << 20); done += 1000) {
    batch.Fill(got.data(), 1000);
    for (size_t i = 0; i < 1000; ++i) {
      ref.Next(u);
      for (int d = 0; d < 3; ++d) ASSERT_EQ(got[3 * i + d], u[d]) << "point " << done + i;
    }
  }
}

// The default Fill (pseudo-random points) is Next repeated.
TEST(RandomSamplerTest, FillGivesTheNextSequence) {
  RandomSampler a, b;
  const auto expect = Draw(a, 5, 2, 1000);
  b.Reset(5, 2);
  std::vector<double> got(3 * 1000);
  b.Fill(got.data(), 1000);
  for (size_t i = 0; i < 1000; ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(got[3 * i + d], expect[i].u[d]) << "point " << i;
}

TEST(SamplerTest, MakeSamplerGivesTheKindAsked) {
  EXPECT_NE(dynamic_cast<RandomSampler*>(MakeSampler(SamplerKind::kRandom).get()), nullptr);
  EXPECT_NE(dynamic_cast<SobolSampler*>(MakeSampler(SamplerKind::kSobol).get()), nullptr);
}

TEST(SamplerTest, MixSeedSpreadsNearbySeeds) {
  std::set<uint64_t> seen;
  for (uint64_t x = 0; x < 1000; ++x) seen.insert(MixSeed(x));
  EXPECT_EQ(seen.size(), 1000u);
  // Neighbouring inputs differ in about half of the output bits.
  int bits = 0;
  for (uint64_t x = 0; x < 1000; ++x) bits += __builtin_popcountll(MixSeed(x) ^ MixSeed(x + 1));
  EXPECT_NEAR(bits / 1000.0, 32.0, 1.0);
}

}  // namespace
}  // namespace mcv
