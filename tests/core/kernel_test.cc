// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The fast Monte Carlo kernel (core/kernel.h) against the straightforward
// per-point projection: the same hits for the same points, except possibly
// for points within 1e-3 px of a pixel edge (checked by computing those
// points' exact projections), for pinhole and distorted cameras, every
// sampler, every instruction-set path (scalar, AVX2, AVX-512 where the CPU
// has them, each forced by core/cpu.h's limit), and any number of threads.
#include "core/bounds.h"
#include "core/cpu.h"
#include "core/estimator.h"
#include "core/kernel.h"
#include "test_rig.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace mcv {
namespace {

const char* Name(SamplerKind k) { return k == SamplerKind::kRandom ? "random" : "sobol"; }

struct Rigs {
  test::Ellipsoid ball = test::PaperBall();
  std::vector<View> pinhole = test::ExactViews(test::PaperRig(), ball);
  std::vector<View> distorted = test::ExactViews(
      test::PaperRig({-0.2, 0.04, 0.0008, 0.0004, -0.003, 0.02, -0.004, 0.001}), ball);
  // One distorted camera among pinhole ones: both paths in one kernel.
  std::vector<View> mixed = [this] {
    std::vector<View> v = pinhole;
    v[2] = distorted[2];
    return v;
  }();
  test::Ellipsoid ellipsoid = test::TiltedEllipsoid();
  std::vector<View> tilted = test::ExactViews(test::PaperRig(), ellipsoid);
};

const Rigs& R() {
  static const Rigs r;
  return r;
}

// Distance (px) from the exact projection of x to the nearest pixel edge in
// the view, +inf when it does not project.
double EdgeDistance(const View& view, const cv::Vec3d& x) {
  double u, v;
  if (!ExactProjector(view).Project(x, &u, &v)) return INFINITY;
  auto dist = [](double q) {
    const double f = (q + 0.5) - std::floor(q + 0.5);
    return std::min(f, 1.0 - f);
  };
  return std::min(dist(u), dist(v));
}

bool ExactInsideAll(const std::vector<View>& views, const cv::Vec3d& x) {
  for (const View& v : views)
    if (!ExactProjector(v).Inside(x)) return false;
  return true;
}

// Every point on which the kernel (held to path `isa`) and the exact test
// disagree lies within 1e-3 px of a pixel edge in some view. Returns the
// number of disagreements.
int CheckAgreement(const std::vector<View>& views, const Box& box, const std::vector<double>& u,
                   KernelIsa isa, const std::string& what) {
  const ScopedCpuPathLimit limit(isa);
  HitKernel kernel;
  kernel.Prepare(views, box);
  EXPECT_EQ(kernel.isa(), isa) << what;
  const size_t n = u.size() / 3;
  std::vector<uint8_t> inside(n);
  const uint64_t hits = kernel.CountPoints(u.data(), n, inside.data());
  uint64_t exact_hits = 0;
  int disagree = 0;
  for (size_t i = 0; i < n; ++i) {
    const cv::Vec3d x = box.At(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
    const bool exact = ExactInsideAll(views, x);
    exact_hits += exact;
    if (exact != (inside[i] != 0)) {
      ++disagree;
      double nearest = INFINITY;
      for (const View& v : views) nearest = std::min(nearest, EdgeDistance(v, x));
      EXPECT_LT(nearest, 1e-3) << what << ": point " << i << " disagrees " << nearest
                               << " px from a pixel edge";
    }
  }
  uint64_t sum = 0;
  for (uint8_t b : inside) sum += b;
  EXPECT_EQ(sum, hits) << what;
  EXPECT_GT(exact_hits, 0u) << what;
  const KernelStats st = kernel.stats();
  std::printf("%s: %zu points, %llu hits, %d disagreements, %.4f exact tests per point\n",
              what.c_str(), n, static_cast<unsigned long long>(hits), disagree,
              double(st.exact_tests) / double(st.points));
  return disagree;
}

std::vector<double> SamplerPoints(SamplerKind kind, uint64_t seed, uint32_t rep, size_t n) {
  std::unique_ptr<Sampler> s = MakeSampler(kind);
  s->Reset(seed, rep);
  std::vector<double> u(3 * n);
  for (size_t i = 0; i < n; ++i) s->Next(&u[3 * i]);
  return u;
}

// The kernel's paths this CPU has (under the limit the test started with).
std::vector<KernelIsa> Isas() {
  std::vector<KernelIsa> isas = {KernelIsa::kScalar};
  if (KernelHasAvx2()) isas.push_back(KernelIsa::kAvx2);
  if (KernelHasAvx512()) isas.push_back(KernelIsa::kAvx512);
  return isas;
}

const char* IsaName(KernelIsa isa) { return CpuPathName(isa); }

TEST(KernelTest, SameHitsAsTheExactProjectionForEverySamplerAndCamera) {
  const struct {
    const char* name;
    const std::vector<View>* views;
  } rigs[] = {{"pinhole", &R().pinhole},
              {"distorted", &R().distorted},
              {"mixed", &R().mixed},
              {"tilted", &R().tilted}};
  for (const auto& rig : rigs) {
    const Box tight = TightBox(*rig.views);
    Box loose = tight;  // a box much larger than the object (more edges, more misses)
    loose.x_l -= 30;
    loose.x_u += 30;
    loose.y_l -= 30;
    loose.y_u += 30;
    loose.z_u += 40;
    for (const Box* box : std::vector<const Box*>{&tight, &loose})
      for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol})
        for (KernelIsa isa : Isas()) {
          const std::vector<double> u = SamplerPoints(kind, 11, 0, 100000);
          CheckAgreement(*rig.views, *box, u, isa,
                         std::string(rig.name) + (box == &tight ? " tight " : " loose ") +
                             Name(kind) + " " + IsaName(isa));
        }
  }
}

// Every SIMD path runs when asked (on a CPU that has it) and gives the
// scalar path's verdict for every point, flagged edge points included: they
// compute the same float operations in the same order, so the same floats.
// Block tails of every length 1 .. 16 come from the odd point count.
TEST(KernelTest, SimdPathsGiveTheScalarPathsVerdicts) {
  const std::vector<View>& views = R().pinhole;
  Box box = TightBox(views);
  box.x_l -= 10;
  box.x_u += 10;
  box.z_u += 10;  // looser: more edges and misses
  for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol}) {
    const size_t n = 50000 + 1023;
    const std::vector<double> u = SamplerPoints(kind, 5, 1, n);
    std::vector<uint8_t> want(n), got(n);
    HitKernel scalar;
    {
      const ScopedCpuPathLimit limit(KernelIsa::kScalar);
      scalar.Prepare(views, box);
    }
    ASSERT_EQ(scalar.isa(), KernelIsa::kScalar);
    const uint64_t want_hits = scalar.CountPoints(u.data(), n, want.data());
    ASSERT_GT(want_hits, n / 10);
    for (KernelIsa isa : Isas()) {
      const ScopedCpuPathLimit limit(isa);
      HitKernel k;
      k.Prepare(views, box);
      EXPECT_EQ(k.isa(), isa) << IsaName(isa);
      // Several block lengths: whole blocks and the tails.
      uint64_t hits = 0;
      for (size_t i = 0; i < n;) {
        const size_t m = std::min<size_t>(n - i, 1 + (i * 7919) % 3000);
        hits += k.CountPoints(u.data() + 3 * i, m, got.data() + i);
        i += m;
      }
      EXPECT_EQ(hits, want_hits) << Name(kind) << " " << IsaName(isa);
      size_t differ = 0;
      for (size_t i = 0; i < n; ++i) differ += want[i] != got[i];
      EXPECT_EQ(differ, 0u) << Name(kind) << " " << IsaName(isa);
      const KernelStats st = k.stats();
      EXPECT_GT(st.exact_tests, 0u) << "no edge points were flagged: the test lost its point";
    }
  }
}

// Points placed on purpose at 1e-6 .. 1e-2 px from pixel edges of one view
// (on rays through edge points of silhouette pixels), where float rounding
// would flip a naive test: the kernel must still agree, or disagree only
// within 1e-3 px.
TEST(KernelTest, PointsNearPixelEdgesAgree) {
  const std::vector<View>& views = R().pinhole;
  const Box box = TightBox(views);
  const cv::Vec3d lo(box.x_l, box.y_l, box.z_l),
      ext(box.x_u - box.x_l, box.y_u - box.y_l, box.z_u - box.z_l);
  std::vector<double> u;
  for (size_t vi = 0; vi < views.size(); ++vi) {
    const View& view = views[vi];
    const Camera& cam = view.camera;
    for (int row = 0; row < view.mask.rows; row += 3)
      for (int col = 1; col < view.mask.cols; ++col) {
        // A silhouette edge between pixels col - 1 and col.
        if ((view.mask.at<uint8_t>(row, col - 1) != 0) == (view.mask.at<uint8_t>(row, col) != 0))
          continue;
        for (double d : {-1e-2, -1e-3, -1e-4, -1e-5, -1e-6, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2}) {
          const Ray ray = cam.WorldRayFromImg({col - 0.5 + d, double(row)});
          for (double s = 0; s < 2000; s += 7.3) {
            const cv::Vec3d x = ray.At(s);
            if (!box.Contains(x)) continue;
            for (int k = 0; k < 3; ++k) u.push_back((x[k] - lo[k]) / ext[k]);
          }
        }
      }
  }
  ASSERT_GT(u.size() / 3, 10000u);
  for (KernelIsa isa : Isas())
    CheckAgreement(views, box, u, isa, std::string("edges ") + IsaName(isa));
}

// The float path's guard band (twice its rounding error bound) is below
// 1e-3 px on the rig's pinhole views: points closer than that to a pixel
// edge are re-tested in double, so any disagreement is within 1e-3 px of an
// edge. Distorted views go exact, and last.
TEST(KernelTest, GuardBandsAndViewOrder) {
  HitKernel kernel;
  kernel.Prepare(R().mixed, TightBox(R().mixed));
  for (size_t i = 0; i < R().mixed.size(); ++i) {
    const double g = kernel.guard_px(i);
    if (i == 2) {
      EXPECT_LT(g, 0.0) << "distorted view " << i;
    } else {
      EXPECT_GT(g, 0.0) << i;
      EXPECT_LT(g, 1e-3) << i;
    }
  }
  const std::vector<int> order = kernel.view_order();
  ASSERT_EQ(order.size(), R().mixed.size());
  EXPECT_EQ(order.back(), 2);  // the exact-only view last
}

// EstimateVolume (the kernel) and the straightforward estimator give the
// same estimate: same points, same hits, same standard error.
TEST(KernelTest, EstimateVolumeMatchesTheReferenceEstimator) {
  for (const auto* views : {&R().pinhole, &R().distorted, &R().mixed}) {
    const Box box = TightBox(*views);
    for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol})
      for (uint64_t n : {1000u, 30000u, 100000u}) {
        EstimatorParams p;
        p.sampler = kind;
        p.points = n;
        p.seed = 3;
        const VolumeEstimate ref = EstimateVolumeReference(*views, box, p);
        const VolumeEstimate fast = EstimateVolume(*views, box, p);
        SCOPED_TRACE(std::string(Name(kind)) + " N " + std::to_string(n));
        EXPECT_EQ(fast.points, ref.points);
        // Equal up to points within 1e-3 px of an edge (none expected here).
        EXPECT_LE(std::abs(double(fast.hits) - double(ref.hits)), 2.0);
        if (fast.hits == ref.hits) {
          EXPECT_EQ(fast.volume_mm3, ref.volume_mm3);
          EXPECT_EQ(fast.stderr_mm3, ref.stderr_mm3);
        }
      }
  }
}

// Replicates run on several threads, each into its own slot: 1, 2 and 3
// threads (and the automatic choice for a large N) give bit-identical
// estimates.
TEST(KernelTest, ThreadCountDoesNotChangeTheResult) {
  for (const auto* views : {&R().pinhole, &R().mixed}) {
    const Box box = TightBox(*views);
    for (SamplerKind kind : {SamplerKind::kRandom, SamplerKind::kSobol})
      for (uint64_t n : {100000u, 600000u}) {
        EstimatorParams p;
        p.sampler = kind;
        p.points = n;
        p.seed = 5;
        p.threads = 1;
        const VolumeEstimate one = EstimateVolume(*views, box, p);
        for (uint32_t t : {2u, 3u, 0u}) {
          p.threads = t;
          const VolumeEstimate e = EstimateVolume(*views, box, p);
          SCOPED_TRACE(std::string(Name(kind)) + " N " + std::to_string(n) + " threads " +
                       std::to_string(t));
          EXPECT_EQ(e.points, one.points);
          EXPECT_EQ(e.hits, one.hits);
          EXPECT_EQ(e.volume_mm3, one.volume_mm3);
          EXPECT_EQ(e.stderr_mm3, one.stderr_mm3);
        }
      }
  }
  HitKernel kernel;
  kernel.Prepare(R().pinhole, TightBox(R().pinhole));
  EXPECT_EQ(kernel.ThreadsFor(13, 8192), 1);  // N = 1e5 stays on one core
  if (std::thread::hardware_concurrency() >= 2) {
    EXPECT_GE(kernel.ThreadsFor(16, 65536), 2);
  }
}

// The kernel's own copy of the pseudo-random stream gives the points of
// RandomSampler: the same hits per replicate with and without it.
TEST(KernelTest, FastRandomStreamIsTheSamplers) {
  const Box box = TightBox(R().pinhole);
  // Every path's copy of the stream (its twist follows the kernel's path).
  for (KernelIsa isa : Isas())
    for (uint64_t seed : {0u, 1u, 77u}) {
      const ScopedCpuPathLimit limit(isa);
      uint64_t with[1], without[1];
      HitKernel kernel;
      KernelOptions opt;
      kernel.Prepare(R().pinhole, box, opt);
      ASSERT_EQ(kernel.isa(), isa);
      kernel.CountReplicates(SamplerKind::kRandom, seed, 1, 200003, with);
      opt.fast_random = false;
      kernel.Prepare(R().pinhole, box, opt);
      kernel.CountReplicates(SamplerKind::kRandom, seed, 1, 200003, without);
      EXPECT_EQ(with[0], without[0]) << seed << " " << IsaName(isa);
      // And point by point on the sampler's own points.
      const std::vector<double> u = SamplerPoints(SamplerKind::kRandom, seed, 0, 200003);
      EXPECT_EQ(kernel.CountPoints(u.data(), u.size() / 3), with[0]) << seed << " " << IsaName(isa);
    }
}

// A box that sticks out of the images and behind no camera, and one that
// reaches behind a camera: correct, through the exact path where needed.
TEST(KernelTest, BoxesReachingOutOfTheImagesAgree) {
  const std::vector<View>& views = R().pinhole;
  const Box tight = TightBox(views);
  Box wide = tight;
  wide.x_l -= 400;
  wide.x_u += 400;
  wide.y_l -= 400;
  wide.y_u += 400;
  wide.z_u += 150;
  Box behind = tight;
  behind.z_u += 600;  // above the top camera (365 mm)
  for (const Box* box : std::vector<const Box*>{&wide, &behind})
    for (KernelIsa isa : Isas()) {
      const std::vector<double> u = SamplerPoints(SamplerKind::kSobol, 2, 1, 50000);
      EXPECT_EQ(CheckAgreement(views, *box, u, isa,
                               std::string(box == &wide ? "wide " : "behind ") + IsaName(isa)),
                0);
    }
}

}  // namespace
}  // namespace mcv
