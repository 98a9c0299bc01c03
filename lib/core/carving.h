// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Space carving by voxel counting: the comparison method of the paper
// (section 5, after Chalidabhongse et al.), available on the same
// silhouettes so the comparison can be rerun.
#pragma once

#include "core/estimator.h"
#include "core/view.h"

#include <cstdint>
#include <vector>

namespace mcv {

// Regular grid geometry for about `voxels` near-cubic voxels filling `box`
// (each side's count rounded), also when the box is so flat or so thin that
// one or two of its sides hold a single voxel.
struct VoxelGrid {
  int nx = 0, ny = 0, nz = 0;
  double dx = 0, dy = 0, dz = 0;  // voxel edges, mm
  uint64_t count() const { return uint64_t(nx) * uint64_t(ny) * uint64_t(nz); }
  double voxel_volume_mm3() const { return dx * dy * dz; }
};
VoxelGrid MakeVoxelGrid(const Box& box, uint64_t voxels);

// Volume of the views' visual hull inside `box` by voxel counting: the box
// is divided into about `voxels` near-cubic voxels (MakeVoxelGrid), a voxel
// is counted when its centre projects into a non-zero mask pixel in every
// view (the pixel rule of README, "Units and frames"), and the volume is the count times the
// voxel volume. Deterministic: stderr is 0; points is the voxel count, hits
// the voxels kept; no adjustment (1). Parallel over slices. Throws
// Cancelled (core/cancel.h) when `cancel` is set while it runs.
VolumeEstimate CarveVolume(const std::vector<View>& views, const Box& box, uint64_t voxels,
                           CancelFlag cancel = nullptr);

}  // namespace mcv
