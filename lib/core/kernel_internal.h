// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The measurement kernel's parts, shared by its three files; for them
// alone (callers use core/kernel.h):
//   kernel.cc         the views prepared, blocks of points through the views'
//                     passes, the exact re-tests, the replicates on threads;
//   kernel_random.cc  the pseudo-random point generator (std::mt19937_64's
//                     stream a state at a time: scalar, AVX2 or AVX-512);
//   kernel_pass.cc    the float pass of one view over a block, the block's
//                     start and the survivors' count (scalar, AVX2, AVX-512).
// Every path gives the scalar path's bits; core/cpu.h chooses among them.
#pragma once

#include "core/cpu.h"
#include "core/kernel.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mcv {

struct HitKernel::ViewState {
  int index = 0;  // position in Prepare's views
  ExactProjector exact;
  bool fast = false;   // float path (pinhole, box in front, small error)
  bool inner = false;  // the box's window lies inside the image (not clipped)
  // Window pixel coordinates (q_u, q_v) = (A0 . p, A1 . p) / (A2 . p) for
  // p = (u - 0.5, 1), u the unit-box coordinates; pixel (floor q_u, floor q_v)
  // of the window is image pixel (wx0 + floor q_u, wy0 + floor q_v).
  float a[3][4] = {};
  float den_min = 0;  // a point with A2 . p below this is tested exactly
  float guard = 0;    // px: closer to a pixel edge than this: tested exactly
  int wx0 = 0, wy0 = 0, ww = 0, wh = 0;
  int row_bits = 0;            // bits per window row (a multiple of 32)
  std::vector<uint32_t> bits;  // window mask, 1 bit per pixel, capacity kept
  double reject = 0;           // estimated fraction of the box's points it rejects
};

namespace kernel_internal {

constexpr size_t kBlock = 1024;  // points per block (a multiple of 16: whole SIMD passes)

// std::mt19937_64's sequence through std::uniform_real_distribution<double>
// (libstdc++: generate_canonical = double(x) / 2^64, clamped below 1), a
// whole state of 312 outputs at a time: what RandomSampler draws, without a
// virtual call, a distribution object and a branch per coordinate.
class FastMt64 {
 public:
  static constexpr int kN = 312, kM = 156;
  void Seed(uint64_t s) {
    mt_[0] = s;
    for (int i = 1; i < kN; ++i)
      mt_[i] = 6364136223846793005ull * (mt_[i - 1] ^ (mt_[i - 1] >> 62)) + i;
    next_ = kN;
  }
  // The next n values in [0, 1).
  void Fill(double* out, size_t n);
  // The twist's instruction set (the kernel's path: scalar, AVX2, AVX-512).
  KernelIsa isa = KernelIsa::kScalar;

 private:
  void Twist();
  uint64_t mt_[kN];
  double ready_[kN];
  int next_ = kN;
};

// The float pass of view s (the k-th tried) over the block's surviving
// points, compacting them in place: of the n points (X, Y, Z, id)[0 .. n),
// those the view surely rejects are dropped, the others are moved to the
// front in order; the ones the float path cannot decide get bit k in
// flags[id] (tested exactly afterwards; flags stay indexed by the point's
// place in the block). Returns how many survive. The quotients use one
// correctly rounded reciprocal and two products (bounded as such at
// Prepare). By `isa`: sixteen points at a time (AVX-512), eight (AVX2) or
// one; the same verdicts on every path.
size_t Pass(KernelIsa isa, const HitKernel::ViewState& s, int k, float* X, float* Y, float* Z,
            uint32_t* id, uint32_t* flags, size_t n);

// The block's start: centred float coordinates (float(u - 0.5), u - 0.5
// exact in double), the points' ids 0 .. n - 1 and their flags cleared; the
// SIMD paths write n rounded up to eight (lanes past n: never kept).
void StartBlock(KernelIsa isa, const double* ux, const double* uy, const double* uz, float* X,
                float* Y, float* Z, uint32_t* id, uint32_t* flags, size_t n);

// On the SIMD paths, eight survivors id[0 .. live) at a time: *clear gets
// how many have no flag, and the ids of the flagged ones move to
// id[0 .. *flagged) (in place: never ahead of the reading position). False,
// with nothing done, on the scalar path (its caller counts them one by one).
bool CountUnflagged(KernelIsa isa, uint32_t* id, const uint32_t* flags, size_t live,
                    size_t* flagged, uint64_t* clear);

}  // namespace kernel_internal
}  // namespace mcv
