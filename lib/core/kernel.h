// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The Monte Carlo hit kernel: counts the points of a sampler's sequence that
// project into every silhouette, fast, and with the same answer as the
// straightforward per-point projection (estimator.cc's reference).
//
// How it is fast (docs/PERFORMANCE.md has the figures):
//   - Each silhouette is bit-packed (1 bit per pixel) over the window the box
//     projects into, so all five fit in L1/L2 cache.
//   - Each pinhole view's projection is folded into one single-precision 3x4
//     matrix acting on the point's unit-box coordinates and giving window
//     pixel coordinates directly. Sixteen points go through it at once
//     (AVX-512) or eight (AVX2), as core/cpu.h allows on the running CPU;
//     one at a time elsewhere (the scalar path).
//   - Views are tried in order of how much of their window they reject.
//     After each view the surviving points are compacted (an AVX2 permute
//     per eight points), so later views only see the points still inside.
//   - Points come from the sampler in blocks, into buffers kept between
//     measurements (no allocation per frame set once warm). Sobol' points
//     come from SobolSampler::FillPlanar (eight per Gray-code step, the Owen
//     hash in AVX2); pseudo-random ones from the kernel's own copy of the
//     same std::mt19937_64 stream, a state (312 values) at a time.
//   - Replicates (independent randomizations) run on several threads, each
//     into its own slot, so the result does not depend on the thread count.
//
// How it stays exact: the float projection's rounding error (one reciprocal
// and two products for the quotients) is bounded per view at Prepare(). Any
// point whose float pixel coordinate lies within that bound (times a safety
// factor) of a pixel edge or of the window's border is re-tested with the
// exact double-precision projection, its pixel looked up in the same bits.
// Views with lens distortion always use the exact projection (the full
// model per point).
//
// Every path gives the same verdict for every point; tests hold one to a
// path with core/cpu.h's SetCpuPathLimit.
#pragma once

#include "core/cancel.h"
#include "core/cpu.h"
#include "core/sampler.h"
#include "core/view.h"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace mcv {

// The straightforward test of one point against one view, in double
// precision: the pinhole projection K [R | t] with a division, or the full
// camera model when the view has distortion; then the pixel the point falls in
// (README, "Units and frames") and the mask byte. This is the reference the kernel agrees with.
class ExactProjector {
 public:
  ExactProjector() = default;
  explicit ExactProjector(const View& view);
  bool Inside(const cv::Vec3d& x_world) const;
  // The pixel coordinate (u, v) of the point; false when behind the camera.
  bool Project(const cv::Vec3d& x_world, double* u, double* v) const;

 private:
  const Camera* camera_ = nullptr;
  bool distorted_ = false;
  double P_[3][4] = {};
  const uint8_t* mask_ = nullptr;
  size_t step_ = 0;
  int cols_ = 0, rows_ = 0;
};

// The kernel's instruction set, chosen at Prepare(): AVX-512 where the CPU
// has it and core/cpu.h's limit allows it, else AVX2, else scalar.
using KernelIsa = CpuPath;

struct KernelOptions {
  // Threads for the replicates: 0 = automatic (every core, up to 2 per
  // replicate pair, for measurements of at least kParallelPoints points).
  int threads = 0;
  // Pixel-edge guard of the float path, in multiples of its error bound.
  double guard_factor = 2.0;
  // Pseudo-random points from the kernel's own copy of RandomSampler's
  // stream (std::mt19937_64, checked against the sampler's first point).
  bool fast_random = true;
  // CountReplicates looks at it between blocks of points and throws
  // Cancelled once it is set (after every worker has stopped).
  CancelFlag cancel = nullptr;
};

// Measurements with at least this many points use several threads by default.
constexpr uint64_t kParallelPoints = 1u << 19;

struct KernelStats {
  uint64_t points = 0;       // points tested
  uint64_t exact_tests = 0;  // point-view tests redone (or done) in double
  uint64_t float_tests = 0;  // point-view tests in the float path
};

class HitKernel {
 public:
  HitKernel();
  ~HitKernel();
  HitKernel(const HitKernel&) = delete;
  HitKernel& operator=(const HitKernel&) = delete;

  // Prepares the views and the box of one frame set. The views (and their
  // masks) must outlive the calls that follow. Reuses its buffers.
  void Prepare(const std::vector<View>& views, const Box& box,
               const KernelOptions& options = KernelOptions());

  // Hits of `reps` replicates of `per_rep` points each: replicate r is the
  // sampler of `kind` reset to (seed, r), its first per_rep points mapped
  // into the box by Box::At. hits[r] gets replicate r's count.
  void CountReplicates(SamplerKind kind, uint64_t seed, uint32_t reps, uint64_t per_rep,
                       uint64_t* hits);

  // Hits among n points given in unit-box coordinates (u[3 i .. 3 i + 2]),
  // on the calling thread; for tests and benchmarks. If inside is not null,
  // inside[i] is set to the point's verdict.
  uint64_t CountPoints(const double* u, size_t n, uint8_t* inside = nullptr);

  // The threads CountReplicates will use for this work.
  int ThreadsFor(uint32_t reps, uint64_t per_rep) const;
  // The instruction set in use after Prepare().
  KernelIsa isa() const { return isa_; }
  // Statistics summed over the calls since Prepare().
  KernelStats stats() const;
  // The guard band (px) of view i's float path; < 0 for views tested exactly.
  double guard_px(size_t view) const;
  // The order the views are tried in (indices into Prepare's views).
  std::vector<int> view_order() const;

  struct ViewState;
  struct Worker;
  struct FastRandom;

 private:
  uint64_t CountBlock(Worker& w, size_t n, uint8_t* inside);
  void RunWorker(int index, SamplerKind kind, uint64_t seed, uint32_t reps, uint64_t per_rep,
                 int stride, uint64_t* hits);

  KernelOptions options_;
  KernelIsa isa_ = KernelIsa::kScalar;
  Box box_;
  std::vector<ViewState> views_;  // in test order; capacity kept
  std::vector<std::unique_ptr<Worker>> workers_;
  size_t view_count_ = 0;
};

// True when Prepare() may take the AVX2 path now: the CPU has AVX2 and FMA,
// and core/cpu.h's limit allows them.
bool KernelHasAvx2();
// True when Prepare() may take the AVX-512 path now (AVX-512F, and AVX2 for
// the helpers it shares with the AVX2 path).
bool KernelHasAvx512();

}  // namespace mcv
