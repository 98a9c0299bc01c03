// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/kernel.h"

#include "core/kernel_internal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace mcv {

using kernel_internal::kBlock;

// ---------------------------------------------------------------------------
// The exact reference.

ExactProjector::ExactProjector(const View& view) : camera_(&view.camera) {
  const Camera& cam = view.camera;
  distorted_ = cam.HasDistortion();
  const cv::Matx33d KR = cam.K * cam.R;
  const cv::Vec3d Kt = cam.K * cam.t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) P_[r][c] = KR(r, c);
    P_[r][3] = Kt[r];
  }
  mask_ = view.mask.ptr<uint8_t>();
  step_ = view.mask.step[0];
  cols_ = view.mask.cols;
  rows_ = view.mask.rows;
}

bool ExactProjector::Project(const cv::Vec3d& x, double* u, double* v) const {
  if (!distorted_) {
    const double w = P_[2][0] * x[0] + P_[2][1] * x[1] + P_[2][2] * x[2] + P_[2][3];
    if (w <= 0) return false;
    *u = (P_[0][0] * x[0] + P_[0][1] * x[1] + P_[0][2] * x[2] + P_[0][3]) / w;
    *v = (P_[1][0] * x[0] + P_[1][1] * x[1] + P_[1][2] * x[2] + P_[1][3]) / w;
    return true;
  }
  cv::Point2d px;
  if (!camera_->ImgFromWorld(x, &px)) return false;
  *u = px.x;
  *v = px.y;
  return true;
}

bool ExactProjector::Inside(const cv::Vec3d& x) const {
  double u, v;
  if (!Project(x, &u, &v)) return false;
  const double col = std::floor(u + 0.5), row = std::floor(v + 0.5);
  if (!(col >= 0 && row >= 0 && col < cols_ && row < rows_)) return false;
  return mask_[static_cast<size_t>(row) * step_ + static_cast<size_t>(col)] != 0;
}

// ---------------------------------------------------------------------------
// Kernel state.

struct HitKernel::Worker {
  std::unique_ptr<Sampler> sampler[2];
  std::unique_ptr<FastRandom> fast_random;
  std::vector<double> u = std::vector<double>(3 * kBlock);  // interleaved, for copies
  // The block's points in unit-box coordinates, one array per coordinate.
  std::vector<double> ux = std::vector<double>(kBlock), uy = std::vector<double>(kBlock),
                      uz = std::vector<double>(kBlock);
  std::vector<float> x = std::vector<float>(kBlock), y = std::vector<float>(kBlock),
                     z = std::vector<float>(kBlock);
  std::vector<uint32_t> id = std::vector<uint32_t>(kBlock), flags = std::vector<uint32_t>(kBlock);
  KernelStats stats;
};

struct HitKernel::FastRandom {
  kernel_internal::FastMt64 mt;
};

bool KernelHasAvx2() {
  const CpuFeatures cpu = CpuUsable();
  return cpu.avx2 && cpu.fma;
}

bool KernelHasAvx512() { return KernelHasAvx2() && CpuUsable().avx512f; }

HitKernel::HitKernel() = default;
HitKernel::~HitKernel() = default;

namespace {

// Packs row `r` of a byte mask window into bits (1 = non-zero byte).
void PackRow(const uint8_t* src, int n, uint32_t* dst) {
  int c = 0;
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  for (; c + 32 <= n; c += 32) {
    const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + c));
    const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + c + 16));
    const uint32_t zlo = static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(lo, zero)));
    const uint32_t zhi = static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(hi, zero)));
    dst[c >> 5] = ~(zlo | (zhi << 16));
  }
#endif
  for (; c < n; ++c) {
    if (src[c]) dst[c >> 5] |= 1u << (c & 31);
  }
}

// Set bits of n words. The plain build's __builtin_popcount is a library
// call (a third of Prepare's time); with the popcnt instruction, where
// core/cpu.h allows it, one instruction a word.
uint64_t CountBitsPlain(const uint32_t* w, size_t n) {
  uint64_t set = 0;
  for (size_t k = 0; k < n; ++k) set += static_cast<uint64_t>(__builtin_popcount(w[k]));
  return set;
}

#if MCV_CPU_X86
__attribute__((target("popcnt"))) uint64_t CountBitsPopcnt(const uint32_t* w, size_t n) {
  uint64_t set = 0;
  for (size_t k = 0; k < n; ++k) set += static_cast<uint64_t>(__builtin_popcount(w[k]));
  return set;
}
#endif

uint64_t CountBits(const uint32_t* w, size_t n, bool popcnt) {
#if MCV_CPU_X86
  if (popcnt) return CountBitsPopcnt(w, n);
#endif
  (void)popcnt;
  return CountBitsPlain(w, n);
}

}  // namespace

void HitKernel::Prepare(const std::vector<View>& views, const Box& box,
                        const KernelOptions& options) {
  options_ = options;
  box_ = box;
  // The best path this CPU has and core/cpu.h allows, down to scalar.
  isa_ = KernelHasAvx512() ? KernelIsa::kAvx512
         : KernelHasAvx2() ? KernelIsa::kAvx2
                           : KernelIsa::kScalar;
  const bool popcnt = CpuUsable().popcnt;
  view_count_ = views.size();
  if (views_.size() < views.size()) views_.resize(views.size());
  for (auto& w : workers_) w->stats = KernelStats();

  const double ext[3] = {box.x_u - box.x_l, box.y_u - box.y_l, box.z_u - box.z_l};
  const double mid[3] = {box.x_l + 0.5 * ext[0], box.y_l + 0.5 * ext[1], box.z_l + 0.5 * ext[2]};
  constexpr double kEps = 1.0 / 16777216.0;  // float's unit roundoff, 2^-24

  for (size_t i = 0; i < views.size(); ++i) {
    ViewState& s = views_[i];
    const View& view = views[i];
    s.index = static_cast<int>(i);
    s.exact = ExactProjector(view);
    s.fast = false;
    s.guard = -1;
    s.reject = 0;
    const Camera& cam = view.camera;
    const int cols = view.mask.cols, rows = view.mask.rows;
    if (cam.HasDistortion() || box.Empty() || cols <= 0 || rows <= 0) continue;

    // P = K [R | t], as the exact projector has it.
    const cv::Matx33d KR = cam.K * cam.R;
    const cv::Vec3d Kt = cam.K * cam.t;
    double P[3][4];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) P[r][c] = KR(r, c);
      P[r][3] = Kt[r];
    }
    // The box's corners: all in front, and the window they span.
    double d_min = std::numeric_limits<double>::infinity();
    double umin = d_min, vmin = d_min, umax = -d_min, vmax = -d_min;
    for (int c = 0; c < 8; ++c) {
      const double X[3] = {c & 1 ? box.x_u : box.x_l, c & 2 ? box.y_u : box.y_l,
                           c & 4 ? box.z_u : box.z_l};
      const double w = P[2][0] * X[0] + P[2][1] * X[1] + P[2][2] * X[2] + P[2][3];
      d_min = std::min(d_min, w);
      if (!(w > 0)) break;
      const double u = (P[0][0] * X[0] + P[0][1] * X[1] + P[0][2] * X[2] + P[0][3]) / w;
      const double v = (P[1][0] * X[0] + P[1][1] * X[1] + P[1][2] * X[2] + P[1][3]) / w;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
    if (!(d_min > 0) || !std::isfinite(umin + umax + vmin + vmax)) continue;
    // Pixels the box can reach, with a margin of two, inside the image.
    const double lim = 1e7;
    const int c0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, umin) + 0.5) - 2));
    const int c1 = static_cast<int>(
        std::min<double>(cols, std::floor(std::min(lim, umax) + 0.5) + 3));
    const int r0 = static_cast<int>(std::max(0.0, std::floor(std::max(-lim, vmin) + 0.5) - 2));
    const int r1 = static_cast<int>(
        std::min<double>(rows, std::floor(std::min(lim, vmax) + 0.5) + 3));
    s.wx0 = c0;
    s.wy0 = r0;
    s.ww = std::max(0, c1 - c0);
    s.wh = std::max(0, r1 - r0);
    // Unclipped, the window holds the pixel of every point of the box with
    // two pixels to spare on each side (the box's projection is the convex
    // hull of its corners'), so a point the float path decides (clear of
    // pixel edges, hence in the exact pixel) needs no window test.
    s.inner = std::floor(std::max(-lim, umin) + 0.5) - 2 >= 0 &&
              std::floor(std::min(lim, umax) + 0.5) + 3 <= cols &&
              std::floor(std::max(-lim, vmin) + 0.5) - 2 >= 0 &&
              std::floor(std::min(lim, vmax) + 0.5) + 3 <= rows;

    // The projection on centred unit coordinates p = u - 0.5, giving window
    // coordinates shifted by half a pixel so that floor() picks the pixel.
    double A[3][4];
    for (int r = 0; r < 3; ++r) {
      double at_mid = P[r][3];
      for (int c = 0; c < 3; ++c) {
        A[r][c] = P[r][c] * ext[c];
        at_mid += P[r][c] * mid[c];
      }
      A[r][3] = at_mid;
    }
    const double shift[2] = {0.5 - c0, 0.5 - r0};
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c) A[r][c] += shift[r] * A[2][c];
    // Rounding error bound of the float evaluation for points of the box:
    // numerator and denominator each within 8 eps of the sum of their terms'
    // magnitudes (coefficient and input rounding, four operations), then the
    // quotient's: a rounded reciprocal and a rounded product, within
    // (2 eps + eps^2) |q|, taken as 3 eps Q.
    double S[3];
    for (int r = 0; r < 3; ++r)
      S[r] = 0.5 * (std::abs(A[r][0]) + std::abs(A[r][1]) + std::abs(A[r][2])) + std::abs(A[r][3]);
    const double Q = std::max(s.ww, s.wh) + 4.0;
    const double bound = 8 * kEps * (std::max(S[0], S[1]) + Q * S[2]) / d_min + 3 * kEps * Q;
    const double guard = options.guard_factor * bound;
    if (!(guard < 0.05)) continue;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) s.a[r][c] = static_cast<float>(A[r][c]);
    s.den_min = static_cast<float>(0.5 * d_min);
    s.guard = static_cast<float>(guard);
    s.fast = true;

    // The window's mask, one bit per pixel.
    s.row_bits = (s.ww + 31) & ~31;
    const size_t words = static_cast<size_t>(s.row_bits / 32) * s.wh + 1;
    s.bits.assign(words, 0u);
    uint64_t set = 0;
    for (int r = 0; r < s.wh; ++r) {
      uint32_t* dst = s.bits.data() + static_cast<size_t>(r) * (s.row_bits / 32);
      PackRow(view.mask.ptr<uint8_t>(r0 + r) + c0, s.ww, dst);
      set += CountBits(dst, static_cast<size_t>(s.row_bits / 32), popcnt);
    }
    const double area = double(s.ww) * double(s.wh);
    s.reject = area > 0 ? 1.0 - double(set) / area : 1.0;
  }
  // Fast views first, each group most rejecting first.
  std::stable_sort(views_.begin(), views_.begin() + views.size(),
                   [](const ViewState& a, const ViewState& b) {
                     if (a.fast != b.fast) return a.fast;
                     return a.reject > b.reject;
                   });
}

double HitKernel::guard_px(size_t view) const {
  for (size_t i = 0; i < view_count_; ++i)
    if (views_[i].index == static_cast<int>(view)) return views_[i].fast ? views_[i].guard : -1.0;
  return -1.0;
}

std::vector<int> HitKernel::view_order() const {
  std::vector<int> order;
  for (size_t i = 0; i < view_count_; ++i) order.push_back(views_[i].index);
  return order;
}

KernelStats HitKernel::stats() const {
  KernelStats total;
  for (const auto& w : workers_) {
    total.points += w->stats.points;
    total.exact_tests += w->stats.exact_tests;
    total.float_tests += w->stats.float_tests;
  }
  return total;
}

namespace {

// The exact test of a fast view: the double projection, as ExactProjector
// does, and the pixel looked up in the view's bit window (the mask's own
// bits, 1 for a non-zero byte) when it falls there, which it does for every
// point of the box; else in the full mask.
inline bool ExactInside(const HitKernel::ViewState& s, const cv::Vec3d& x) {
  double u, v;
  if (!s.exact.Project(x, &u, &v)) return false;
  const double col = std::floor(u + 0.5) - s.wx0, row = std::floor(v + 0.5) - s.wy0;
  if (col >= 0 && row >= 0 && col < s.ww && row < s.wh) {
    const uint32_t idx = static_cast<uint32_t>(row) * static_cast<uint32_t>(s.row_bits) +
                         static_cast<uint32_t>(col);
    return (s.bits[idx >> 5] >> (idx & 31)) & 1u;
  }
  return s.exact.Inside(x);
}

}  // namespace

// The block's n points are in w.ux, w.uy, w.uz.
uint64_t HitKernel::CountBlock(Worker& w, size_t n, uint8_t* inside) {
  float* X = w.x.data();
  float* Y = w.y.data();
  float* Z = w.z.data();
  uint32_t* id = w.id.data();
  uint32_t* flags = w.flags.data();
  const double* ux = w.ux.data();
  const double* uy = w.uy.data();
  const double* uz = w.uz.data();
  kernel_internal::StartBlock(isa_, ux, uy, uz, X, Y, Z, id, flags, n);
  size_t fast_views = 0;
  while (fast_views < view_count_ && views_[fast_views].fast) ++fast_views;
  size_t live = n;
  for (size_t k = 0; k < fast_views && live > 0; ++k) {
    w.stats.float_tests += live;
    live = kernel_internal::Pass(isa_, views_[k], static_cast<int>(k), X, Y, Z, id, flags, live);
  }
  // The survivors: counted as they are unless a view flagged them (rare) or
  // views without a float path remain; those are tested exactly.
  if (inside) std::memset(inside, 0, n);
  const bool all_fast = fast_views == view_count_;
  uint64_t hits = 0;
  uint64_t exact = 0;

  // On the SIMD paths, eight survivors at a time: unflagged ones count as
  // hits; the few flagged ones are listed (compacted into id[0 ..)) for the
  // loop below.
  size_t flagged = 0;
  if (all_fast && !inside &&
      kernel_internal::CountUnflagged(isa_, id, flags, live, &flagged, &hits))
    live = flagged;
  for (size_t j = 0; j < live; ++j) {
    const uint32_t i = id[j];
    bool in = true;
    if (flags[i] || !all_fast) {
      const cv::Vec3d x = box_.At(ux[i], uy[i], uz[i]);
      for (uint32_t f = flags[i]; in && f; f &= f - 1) {
        ++exact;
        in = ExactInside(views_[__builtin_ctz(f)], x);
      }
      for (size_t k = fast_views; in && k < view_count_; ++k) {
        ++exact;
        in = views_[k].exact.Inside(x);
      }
    }
    hits += in;
    if (inside) inside[i] = in;
  }
  w.stats.exact_tests += exact;
  w.stats.points += n;
  return hits;
}

namespace {

void Deinterleave(const double* u, size_t n, double* x, double* y, double* z) {
  for (size_t i = 0; i < n; ++i) {
    x[i] = u[3 * i];
    y[i] = u[3 * i + 1];
    z[i] = u[3 * i + 2];
  }
}

}  // namespace

uint64_t HitKernel::CountPoints(const double* u, size_t n, uint8_t* inside) {
  if (workers_.empty()) workers_.push_back(std::make_unique<Worker>());
  Worker& w = *workers_[0];
  uint64_t hits = 0;
  for (size_t i = 0; i < n; i += kBlock) {
    const size_t m = std::min(kBlock, n - i);
    Deinterleave(u + 3 * i, m, w.ux.data(), w.uy.data(), w.uz.data());
    hits += CountBlock(w, m, inside ? inside + i : nullptr);
  }
  return hits;
}

int HitKernel::ThreadsFor(uint32_t reps, uint64_t per_rep) const {
  int threads = options_.threads;
  if (threads <= 0) {
    const uint64_t total = uint64_t(reps) * per_rep;
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = total >= kParallelPoints ? cores : 1;
  }
  return static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, reps)));
}

void HitKernel::RunWorker(int index, SamplerKind kind, uint64_t seed, uint32_t reps,
                          uint64_t per_rep, int stride, uint64_t* hits) {
  Worker& w = *workers_[index];
  std::unique_ptr<Sampler>& sampler = w.sampler[kind == SamplerKind::kRandom ? 0 : 1];
  if (!sampler) sampler = MakeSampler(kind);
  double* u = w.u.data();
  for (uint32_t r = static_cast<uint32_t>(index); r < reps; r += static_cast<uint32_t>(stride)) {
    sampler->Reset(seed, r);
    // Pseudo-random points: the same stream without the per-point calls,
    // when it is the sampler's (its first point is checked; were
    // RandomSampler seeded differently, the sampler itself is used).
    bool fast = false;
    if (kind == SamplerKind::kRandom && options_.fast_random) {
      if (!w.fast_random) w.fast_random = std::make_unique<FastRandom>();
      w.fast_random->mt.isa = isa_;
      w.fast_random->mt.Seed(MixSeed(seed ^ MixSeed(r)));
      double a[3], b[3];
      sampler->Next(a);
      w.fast_random->mt.Fill(b, 3);
      fast = std::memcmp(a, b, sizeof a) == 0;
      if (fast) {
        w.fast_random->mt.Seed(MixSeed(seed ^ MixSeed(r)));
      } else {
        sampler->Reset(seed, r);
      }
    }
    uint64_t h = 0;
    for (uint64_t done = 0; done < per_rep;) {
      if (IsCancelled(options_.cancel)) return;  // CountReplicates throws
      const size_t m = static_cast<size_t>(std::min<uint64_t>(kBlock, per_rep - done));
      if (fast) {
        w.fast_random->mt.Fill(u, 3 * m);
        Deinterleave(u, m, w.ux.data(), w.uy.data(), w.uz.data());
      } else {
        sampler->FillPlanar(w.ux.data(), w.uy.data(), w.uz.data(), m);
      }
      h += CountBlock(w, m, nullptr);
      done += m;
    }
    hits[r] = h;
  }
}

void HitKernel::CountReplicates(SamplerKind kind, uint64_t seed, uint32_t reps, uint64_t per_rep,
                                uint64_t* hits) {
  const int threads = ThreadsFor(reps, per_rep);
  while (workers_.size() < static_cast<size_t>(threads))
    workers_.push_back(std::make_unique<Worker>());
  if (threads == 1) {
    RunWorker(0, kind, seed, reps, per_rep, 1, hits);
    ThrowIfCancelled(options_.cancel);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(&HitKernel::RunWorker, this, t, kind, seed, reps, per_rep, threads, hits);
  RunWorker(0, kind, seed, reps, per_rep, threads, hits);
  for (std::thread& t : pool) t.join();
  ThrowIfCancelled(options_.cancel);
}

}  // namespace mcv
