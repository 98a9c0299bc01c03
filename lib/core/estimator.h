// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The Monte Carlo volume (paper section 4, equation 1): points in a box, the
// fraction inside every silhouette, times the box volume, times an
// adjustment; with its standard error.
#pragma once

#include "core/cancel.h"
#include "core/sampler.h"
#include "core/view.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace mcv {

struct EstimatorParams {
  uint64_t points = 100000;
  SamplerKind sampler = SamplerKind::kSobol;
  uint64_t seed = 0;
  double adjustment = 1.0;
  // Fewest independent randomizations for quasi-Monte Carlo; their spread
  // is the standard error. Each has a power of two of points, so the points
  // drawn are between N and N (1 + 1 / replicates), and reported.
  // Pseudo-random points take their standard error from the binomial
  // formula instead.
  uint32_t replicates = 8;
  // Threads for the replicates of one measurement: 0 = automatic (every
  // core for measurements of 2^19 points or more, else one). Any count gives
  // the same result.
  uint32_t threads = 0;
  // Set by another thread to stop the measurement: the estimators then
  // throw Cancelled (core/cancel.h). Null: never stopped.
  CancelFlag cancel = nullptr;
};

struct VolumeEstimate {
  double volume_mm3 = 0;      // adjustment applied
  double stderr_mm3 = 0;      // adjustment applied
  double raw_volume_mm3 = 0;  // before adjustment
  double raw_stderr_mm3 = 0;
  double adjustment = 1;
  uint64_t points = 0;  // points actually drawn
  uint64_t hits = 0;    // inside every silhouette
  Box box;
  double box_volume_mm3 = 0;
  double hit_fraction() const { return points ? double(hits) / double(points) : 0.0; }
};

// Volume of the intersection of the views' silhouette cones inside `box`.
// Counted by the fast kernel (core/kernel.h): the same points and the same
// hits as projecting each point into each view in double precision, except
// possibly for points within 1e-3 px of a pixel edge.
VolumeEstimate EstimateVolume(const std::vector<View>& views, const Box& box,
                              const EstimatorParams& params);

// The same estimate by the straightforward loop: each point projected into
// each view in double precision, one at a time (the reference the fast
// kernel of core/kernel.h agrees with, and the benchmarks' yardstick).
VolumeEstimate EstimateVolumeReference(const std::vector<View>& views, const Box& box,
                                       const EstimatorParams& params);

// Opt-in variance reduction by stratification on a coarse grid. It is not
// the default: its volume is not box volume x hits / points.
//
// The box is divided into about `cells` near-cubic cells (MakeVoxelGrid of
// core/carving.h). Each cell is classified by conservative tests on the
// masks:
//   - For a pinhole view, the cell's projection lies inside the bounding
//     rectangle of its eight corners' projections. When every pixel that
//     rectangle can reach is set in every view, the whole cell is inside
//     the hull; when none is set in some view (or the cell is behind it),
//     the whole cell is outside.
//   - Views with distortion decide nothing.
// Only the boundary cells are sampled. The sampler's point u is mapped onto
// their union (u0 picks the cell and, scaled, the position along x inside
// it), a measure-preserving map, so each randomization's hit fraction f is
// an unbiased estimate of the hull's share of the boundary cells, and
//   volume = (V_inside + V_boundary x f) x adjustment,
// with the standard error V_boundary x (that of f: the spread of the
// randomizations, or binomial). points and hits are those of the boundary
// cells; hit_fraction() is f, not volume / box volume.
enum class CellClass : uint8_t { kOutside = 0, kBoundary = 1, kInside = 2 };

struct StratifiedInfo {
  int nx = 0, ny = 0, nz = 0;                      // the grid
  uint64_t inside = 0, boundary = 0, outside = 0;  // cells of each class
  double inside_mm3 = 0, boundary_mm3 = 0;
};

// The classification alone, cell (i, j, k) at index i + nx (j + ny k).
// Throws Cancelled when `cancel` is set while it runs.
std::vector<CellClass> ClassifyCells(const std::vector<View>& views, const Box& box, int nx, int ny,
                                     int nz, CancelFlag cancel = nullptr);

VolumeEstimate EstimateVolumeStratified(const std::vector<View>& views, const Box& box,
                                        const EstimatorParams& params, uint64_t cells = 32768,
                                        StratifiedInfo* info = nullptr);

// The same estimator on any indicator function (for tests with exact shapes).
VolumeEstimate EstimateVolume(const std::function<bool(const cv::Vec3d&)>& inside, const Box& box,
                              const EstimatorParams& params);

}  // namespace mcv
