// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/carving.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace mcv {

VoxelGrid MakeVoxelGrid(const Box& box, uint64_t voxels) {
  VoxelGrid g;
  if (box.Empty() || voxels == 0) return g;
  const double ex = box.x_u - box.x_l, ey = box.y_u - box.y_l, ez = box.z_u - box.z_l;
  // The edge h of a cube of the box's volume / voxels; a side that would
  // round to no voxel at all holds one, and the other sides share the count
  // between them (else a flat box would get far more voxels than asked).
  double sides[3] = {ex, ey, ez};
  int n[3] = {0, 0, 0};
  double spread = double(voxels), volume = ex * ey * ez;
  int free_sides = 3;
  auto edge = [&] {
    return free_sides == 3 ? std::cbrt(volume / spread)
                           : std::pow(volume / spread, 1.0 / free_sides);
  };
  for (int pass = 0; pass < 3; ++pass) {
    const double h = edge();
    bool clamped = false;
    for (int a = 0; a < 3; ++a)
      if (n[a] == 0 && sides[a] / h < 0.5) {
        n[a] = 1;
        volume /= sides[a];
        --free_sides;
        clamped = true;
      }
    if (!clamped || free_sides == 0) break;
  }
  if (free_sides > 0) {
    const double h = edge();
    for (int a = 0; a < 3; ++a)
      if (n[a] == 0)
        n[a] = static_cast<int>(std::clamp<double>(std::round(sides[a] / h), 1.0,
                                                   double(std::numeric_limits<int>::max())));
  }
  g.nx = n[0];
  g.ny = n[1];
  g.nz = n[2];
  g.dx = ex / g.nx;
  g.dy = ey / g.ny;
  g.dz = ez / g.nz;
  return g;
}

VolumeEstimate CarveVolume(const std::vector<View>& views, const Box& box, uint64_t voxels,
                           CancelFlag cancel) {
  VolumeEstimate est;
  est.box = box;
  est.box_volume_mm3 = box.VolumeMm3();
  const VoxelGrid g = MakeVoxelGrid(box, voxels);
  if (views.empty() || g.count() == 0) return est;
  std::atomic<uint64_t> kept{0};
  std::atomic<bool> stopped{false};
  // One z slice per task: every voxel centre tested against every view,
  // stopping at the first view it falls outside of.
  cv::parallel_for_(cv::Range(0, g.nz), [&](const cv::Range& range) {
    uint64_t local = 0;
    for (int k = range.start; k < range.end; ++k) {
      const double z = box.z_l + (k + 0.5) * g.dz;
      for (int j = 0; j < g.ny; ++j) {
        if (IsCancelled(cancel)) {
          stopped = true;
          return;
        }
        const double y = box.y_l + (j + 0.5) * g.dy;
        for (int i = 0; i < g.nx; ++i) {
          const cv::Vec3d x(box.x_l + (i + 0.5) * g.dx, y, z);
          bool inside = true;
          for (const View& v : views)
            if (!InsideSilhouette(v, x)) {
              inside = false;
              break;
            }
          local += inside;
        }
      }
    }
    kept += local;
  });
  if (stopped) throw Cancelled();
  est.points = g.count();
  est.hits = kept.load();
  est.raw_volume_mm3 = double(est.hits) * g.voxel_volume_mm3();
  est.volume_mm3 = est.raw_volume_mm3;
  return est;
}

}  // namespace mcv
