// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/estimator.h"

#include "core/carving.h"
#include "core/kernel.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace mcv {

namespace {

// Points per replicate and number of replicates for the points asked for.
// Quasi-Monte Carlo: independent randomizations of 2^k points each (a
// Sobol' sequence is balanced on powers of two), at least params.replicates
// of them, covering the points asked for. Pseudo-random: one run of N.
void Replicates(const EstimatorParams& params, uint32_t* reps, uint64_t* per_rep) {
  *reps = 1;
  *per_rep = params.points;
  if (params.sampler == SamplerKind::kSobol) {
    const uint64_t min_reps = std::max<uint32_t>(2, params.replicates);
    uint64_t n = 1;
    while (n * 2 * min_reps <= params.points) n *= 2;
    *per_rep = n;
    *reps = static_cast<uint32_t>(std::max<uint64_t>(min_reps, (params.points + n - 1) / n));
  }
}

// The estimate from the hits of each replicate (in replicate order, so the
// sums are the same whatever computed the counts).
VolumeEstimate FromHits(const Box& box, const EstimatorParams& params, uint32_t reps,
                        uint64_t per_rep, const uint64_t* rep_hits) {
  VolumeEstimate est;
  est.box = box;
  est.adjustment = params.adjustment;
  est.box_volume_mm3 = box.VolumeMm3();
  const bool qmc = params.sampler == SamplerKind::kSobol;
  double sum = 0, sum_sq = 0;
  for (uint32_t r = 0; r < reps; ++r) {
    const uint64_t hits = rep_hits[r];
    est.hits += hits;
    est.points += per_rep;
    const double f = double(hits) / double(per_rep);
    sum += f;
    sum_sq += f * f;
  }
  const double p = double(est.hits) / double(est.points);
  double se_fraction;
  if (qmc) {
    // Spread of the independent randomizations: the standard error of their
    // mean is s / sqrt(R).
    const double mean = sum / reps;
    const double var = std::max(0.0, (sum_sq - reps * mean * mean) / (reps - 1));
    se_fraction = std::sqrt(var / reps);
  } else {
    se_fraction = std::sqrt(p * (1 - p) / double(est.points));  // binomial
  }
  est.raw_volume_mm3 = est.box_volume_mm3 * p;
  est.raw_stderr_mm3 = est.box_volume_mm3 * se_fraction;
  est.volume_mm3 = est.raw_volume_mm3 * params.adjustment;
  est.stderr_mm3 = est.raw_stderr_mm3 * params.adjustment;
  return est;
}

VolumeEstimate Empty(const Box& box, const EstimatorParams& params) {
  VolumeEstimate est;
  est.box = box;
  est.adjustment = params.adjustment;
  est.box_volume_mm3 = box.VolumeMm3();
  return est;
}

// The straightforward loop, for any indicator.
template <typename Inside>
VolumeEstimate Run(const Inside& inside, const Box& box, const EstimatorParams& params) {
  if (box.Empty() || params.points == 0) return Empty(box, params);
  uint32_t reps;
  uint64_t per_rep;
  Replicates(params, &reps, &per_rep);
  std::unique_ptr<Sampler> sampler = MakeSampler(params.sampler);
  std::vector<uint64_t> rep_hits(reps);
  for (uint32_t r = 0; r < reps; ++r) {
    sampler->Reset(params.seed, r);
    uint64_t hits = 0;
    double u[3];
    for (uint64_t i = 0; i < per_rep; ++i) {
      if ((i & 4095) == 0) ThrowIfCancelled(params.cancel);
      sampler->Next(u);
      if (inside(box.At(u[0], u[1], u[2]))) ++hits;
    }
    rep_hits[r] = hits;
  }
  return FromHits(box, params, reps, per_rep, rep_hits.data());
}

// One kernel per calling thread (an aggregator's streaming thread): its
// buffers and worker threads' state are kept from one frame set to the next.
struct KernelSlot {
  HitKernel kernel;
  std::vector<uint64_t> rep_hits;
};

KernelSlot& ThreadKernel() {
  thread_local KernelSlot slot;
  return slot;
}

}  // namespace

VolumeEstimate EstimateVolume(const std::vector<View>& views, const Box& box,
                              const EstimatorParams& params) {
  if (views.empty()) return Empty(Box(), params);
  if (box.Empty() || params.points == 0) return Empty(box, params);
  uint32_t reps;
  uint64_t per_rep;
  Replicates(params, &reps, &per_rep);
  KernelSlot& slot = ThreadKernel();
  KernelOptions options;
  options.threads = static_cast<int>(params.threads);
  options.cancel = params.cancel;
  slot.kernel.Prepare(views, box, options);
  slot.rep_hits.assign(reps, 0);
  slot.kernel.CountReplicates(params.sampler, params.seed, reps, per_rep, slot.rep_hits.data());
  return FromHits(box, params, reps, per_rep, slot.rep_hits.data());
}

VolumeEstimate EstimateVolumeReference(const std::vector<View>& views, const Box& box,
                                       const EstimatorParams& params) {
  std::vector<ExactProjector> projectors;
  projectors.reserve(views.size());
  for (const View& v : views) projectors.emplace_back(v);
  auto inside = [&projectors](const cv::Vec3d& x) {
    for (const ExactProjector& p : projectors)
      if (!p.Inside(x)) return false;  // early exit on the first rejecting view
    return true;
  };
  if (views.empty()) return Run([](const cv::Vec3d&) { return false; }, Box(), params);
  return Run(inside, box, params);
}

VolumeEstimate EstimateVolume(const std::function<bool(const cv::Vec3d&)>& inside, const Box& box,
                              const EstimatorParams& params) {
  return Run(inside, box, params);
}

std::vector<CellClass> ClassifyCells(const std::vector<View>& views, const Box& box, int nx, int ny,
                                     int nz, CancelFlag cancel) {
  const size_t count = size_t(nx) * size_t(ny) * size_t(nz);
  std::vector<CellClass> cls(count, CellClass::kInside);
  if (views.empty() || count == 0 || box.Empty()) {
    std::fill(cls.begin(), cls.end(), CellClass::kOutside);
    return cls;
  }
  const double dx = (box.x_u - box.x_l) / nx, dy = (box.y_u - box.y_l) / ny,
               dz = (box.z_u - box.z_l) / nz;
  const int vx = nx + 1, vy = ny + 1, vz = nz + 1;
  std::vector<double> pu(size_t(vx) * vy * vz), pv(pu.size());
  std::vector<uint8_t> front(pu.size());
  std::vector<int> lo_u(pu.size()), hi_u(pu.size()), lo_v(pu.size()), hi_v(pu.size());
  // Far beyond any rounding of the corners' projections (about 1e-10 px
  // here), and far below a pixel.
  constexpr double kMargin = 1e-6;
  for (const View& view : views) {
    ThrowIfCancelled(cancel);
    const Camera& cam = view.camera;
    if (cam.HasDistortion()) {  // decides nothing
      for (CellClass& c : cls)
        if (c == CellClass::kInside) c = CellClass::kBoundary;
      continue;
    }
    const cv::Matx33d KR = cam.K * cam.R;
    const cv::Vec3d Kt = cam.K * cam.t;
    for (int k = 0; k < vz; ++k)
      for (int j = 0; j < vy; ++j) {
        if ((j & 63) == 0) ThrowIfCancelled(cancel);
        for (int i = 0; i < vx; ++i) {
          const cv::Vec3d X(box.x_l + i * dx, box.y_l + j * dy, box.z_l + k * dz);
          const cv::Vec3d q = KR * X + Kt;
          const size_t at = size_t(i) + size_t(vx) * (size_t(j) + size_t(vy) * k);
          front[at] = q[2] > 0;
          pu[at] = front[at] ? q[0] / q[2] : 0;
          pv[at] = front[at] ? q[1] / q[2] : 0;
        }
      }
    // Only the pixels the grid can reach: the rectangle of all its vertices'
    // projections (every cell's lies inside it), clipped to the image.
    const int cols_img = view.mask.cols, rows_img = view.mask.rows;
    double gu0 = 1e300, gu1 = -1e300, gv0 = 1e300, gv1 = -1e300;
    bool all_front = true;
    for (size_t at = 0; at < pu.size(); ++at) {
      all_front = all_front && front[at];
      gu0 = std::min(gu0, pu[at]);
      gu1 = std::max(gu1, pu[at]);
      gv0 = std::min(gv0, pv[at]);
      gv1 = std::max(gv1, pv[at]);
    }
    cv::Rect roi(0, 0, cols_img, rows_img);
    if (all_front) {
      const double lim = 1e7;
      const int x0 = static_cast<int>(
          std::max(0.0, std::floor(std::max(-lim, gu0 - kMargin) + 0.5)));
      const int x1 = static_cast<int>(
          std::min<double>(cols_img - 1, std::floor(std::min(lim, gu1 + kMargin) + 0.5)));
      const int y0 = static_cast<int>(
          std::max(0.0, std::floor(std::max(-lim, gv0 - kMargin) + 0.5)));
      const int y1 = static_cast<int>(
          std::min<double>(rows_img - 1, std::floor(std::min(lim, gv1 + kMargin) + 0.5)));
      roi = x0 <= x1 && y0 <= y1 ? cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) : cv::Rect();
    }
    cv::Mat sum;
    if (roi.area() > 0) {
      cv::Mat ones = view.mask(roi) != 0;  // 255 where set
      ones /= 255;
      cv::integral(ones, sum, CV_32S);
    }
    // Pixel (c, r) of the image is (c - roi.x, r - roi.y) of the sums; the
    // cells' rectangles are clipped to the ROI (the image's reachable part).
    const int ox = roi.x, oy = roi.y, cols = roi.x + roi.width, rows = roi.y + roi.height;
    // Per vertex, the pixels its neighbourhood can fall in (README:
    // pixel floor(u + 0.5)), widened by the margin; a vertex behind the
    // camera marks its cells undecided. Then per cell the extremes over its
    // eight vertices, by three separable passes (min of lows, max of highs).
    constexpr int kBehind = -(1 << 30);
    const double lim = 1e7;
    for (size_t at = 0; at < pu.size(); ++at) {
      if (!front[at]) {
        lo_u[at] = lo_v[at] = kBehind;
        hi_u[at] = hi_v[at] = 0;
        continue;
      }
      lo_u[at] = static_cast<int>(std::floor(std::max(-lim, pu[at] - kMargin) + 0.5));
      hi_u[at] = static_cast<int>(std::floor(std::min(lim, pu[at] + kMargin) + 0.5));
      lo_v[at] = static_cast<int>(std::floor(std::max(-lim, pv[at] - kMargin) + 0.5));
      hi_v[at] = static_cast<int>(std::floor(std::min(lim, pv[at] + kMargin) + 0.5));
    }
    int* arrays[4] = {lo_u.data(), hi_u.data(), lo_v.data(), hi_v.data()};
    for (int q = 0; q < 4; ++q) {
      int* A = arrays[q];
      const bool low = q % 2 == 0;
      auto pick = [low](int x, int y) { return low ? std::min(x, y) : std::max(x, y); };
      // In place on the vertex layout: after the passes, entry (i, j, k)
      // holds the extreme over vertices (i..i+1, j..j+1, k..k+1).
      for (int k = 0; k < vz; ++k)
        for (int j = 0; j < vy; ++j) {
          int* row = A + size_t(vx) * (size_t(j) + size_t(vy) * k);
          for (int i = 0; i < nx; ++i) row[i] = pick(row[i], row[i + 1]);
        }
      for (int k = 0; k < vz; ++k)
        for (int j = 0; j < ny; ++j) {
          int* row = A + size_t(vx) * (size_t(j) + size_t(vy) * k);
          const int* next = row + vx;
          for (int i = 0; i < nx; ++i) row[i] = pick(row[i], next[i]);
        }
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
          int* row = A + size_t(vx) * (size_t(j) + size_t(vy) * k);
          const int* next = row + size_t(vx) * vy;
          for (int i = 0; i < nx; ++i) row[i] = pick(row[i], next[i]);
        }
    }
    ThrowIfCancelled(cancel);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          CellClass& c = cls[size_t(i) + size_t(nx) * (size_t(j) + size_t(ny) * k)];
          if (c == CellClass::kOutside) continue;
          const size_t at = size_t(i) + size_t(vx) * (size_t(j) + size_t(vy) * k);
          const int c0 = lo_u[at], c1 = hi_u[at], r0 = lo_v[at], r1 = hi_v[at];
          if (c0 == kBehind || r0 == kBehind) {  // a part of the cell may be behind
            if (c == CellClass::kInside) c = CellClass::kBoundary;
            continue;
          }
          const double reach = (double(c1) - c0 + 1) * (double(r1) - r0 + 1);
          const int cc0 = std::max(ox, c0) - ox, cc1 = std::min(cols - 1, c1) - ox;
          const int rr0 = std::max(oy, r0) - oy, rr1 = std::min(rows - 1, r1) - oy;
          double set = 0;
          if (!sum.empty() && cc0 <= cc1 && rr0 <= rr1)
            set = double(sum.at<int>(rr1 + 1, cc1 + 1)) - sum.at<int>(rr0, cc1 + 1) -
                  sum.at<int>(rr1 + 1, cc0) + sum.at<int>(rr0, cc0);
          if (set == 0) {
            c = CellClass::kOutside;
          } else if (set < reach && c == CellClass::kInside) {
            c = CellClass::kBoundary;  // some reachable pixel unset or off the image
          }
        }
  }
  return cls;
}

VolumeEstimate EstimateVolumeStratified(const std::vector<View>& views, const Box& box,
                                        const EstimatorParams& params, uint64_t cells,
                                        StratifiedInfo* info) {
  if (views.empty()) return Empty(Box(), params);
  if (box.Empty() || params.points == 0 || cells == 0) return Empty(box, params);
  const VoxelGrid g = MakeVoxelGrid(box, cells);
  const std::vector<CellClass> cls = ClassifyCells(views, box, g.nx, g.ny, g.nz, params.cancel);
  std::vector<uint32_t> boundary;
  uint64_t inside = 0;
  for (size_t c = 0; c < cls.size(); ++c) {
    if (cls[c] == CellClass::kInside) ++inside;
    if (cls[c] == CellClass::kBoundary) boundary.push_back(static_cast<uint32_t>(c));
  }
  const double cell_mm3 = g.voxel_volume_mm3();
  const double inside_mm3 = double(inside) * cell_mm3;
  const double boundary_mm3 = double(boundary.size()) * cell_mm3;
  if (info) {
    info->nx = g.nx;
    info->ny = g.ny;
    info->nz = g.nz;
    info->inside = inside;
    info->boundary = boundary.size();
    info->outside = cls.size() - inside - boundary.size();
    info->inside_mm3 = inside_mm3;
    info->boundary_mm3 = boundary_mm3;
  }
  VolumeEstimate est = Empty(box, params);
  if (boundary.empty()) {
    est.raw_volume_mm3 = inside_mm3;
    est.volume_mm3 = inside_mm3 * params.adjustment;
    return est;
  }
  uint32_t reps;
  uint64_t per_rep;
  Replicates(params, &reps, &per_rep);
  KernelSlot& slot = ThreadKernel();
  KernelOptions options;
  options.threads = 1;
  slot.kernel.Prepare(views, box, options);
  std::unique_ptr<Sampler> sampler = MakeSampler(params.sampler);
  constexpr size_t kChunk = 4096;
  std::vector<double> u(3 * kChunk);
  std::vector<uint64_t> rep_hits(reps);
  const double m = double(boundary.size());
  for (uint32_t r = 0; r < reps; ++r) {
    sampler->Reset(params.seed, r);
    uint64_t hits = 0;
    for (uint64_t done = 0; done < per_rep;) {
      ThrowIfCancelled(params.cancel);
      const size_t n = static_cast<size_t>(std::min<uint64_t>(kChunk, per_rep - done));
      sampler->Fill(u.data(), n);
      for (size_t i = 0; i < n; ++i) {
        double* p = &u[3 * i];
        // u0 in [0, 1) -> cell index and the position along x inside it
        // (for Sobol' points, 33-bit cell centres, u0 m is exact in double
        // while m < 2^20, and so is its fractional part).
        const double s = p[0] * m;
        const double idx = std::min(m - 1, std::floor(s));
        const uint32_t c = boundary[static_cast<size_t>(idx)];
        const uint32_t ci = c % static_cast<uint32_t>(g.nx);
        const uint32_t cj = (c / static_cast<uint32_t>(g.nx)) % static_cast<uint32_t>(g.ny);
        const uint32_t ck = c / (static_cast<uint32_t>(g.nx) * static_cast<uint32_t>(g.ny));
        p[0] = (ci + (s - idx)) / g.nx;
        p[1] = (cj + p[1]) / g.ny;
        p[2] = (ck + p[2]) / g.nz;
      }
      hits += slot.kernel.CountPoints(u.data(), n);
      done += n;
    }
    rep_hits[r] = hits;
  }
  // The fraction and its error as the plain estimator has them, on the
  // boundary cells' volume.
  Box unit;
  unit.x_u = unit.y_u = unit.z_u = 1;  // volume 1: FromHits gives the fraction
  EstimatorParams plain = params;
  plain.adjustment = 1;
  const VolumeEstimate f = FromHits(unit, plain, reps, per_rep, rep_hits.data());
  est.points = f.points;
  est.hits = f.hits;
  est.raw_volume_mm3 = inside_mm3 + boundary_mm3 * f.raw_volume_mm3;
  est.raw_stderr_mm3 = boundary_mm3 * f.raw_stderr_mm3;
  est.volume_mm3 = est.raw_volume_mm3 * params.adjustment;
  est.stderr_mm3 = est.raw_stderr_mm3 * params.adjustment;
  return est;
}

}  // namespace mcv
