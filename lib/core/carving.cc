#include "core/carving.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace mcv {

VoxelGrid MakeVoxelGrid(const Box& box, uint64_t voxels) {
  VoxelGrid g;
  if (box.Empty() || voxels == 0) return g;
  const double ex = box.x_u - box.x_l, ey = box.y_u - box.y_l, ez = box.z_u - box.z_l;
  const double h = std::cbrt(ex * ey * ez / double(voxels));
  g.nx = std::max(1, static_cast<int>(std::lround(ex / h)));
  g.ny = std::max(1, static_cast<int>(std::lround(ey / h)));
  g.nz = std::max(1, static_cast<int>(std::lround(ez / h)));
  g.dx = ex / g.nx;
  g.dy = ey / g.ny;
  g.dz = ez / g.nz;
  return g;
}

VolumeEstimate CarveVolume(const std::vector<View>& views, const Box& box, uint64_t voxels) {
  VolumeEstimate est;
  est.box = box;
  est.box_volume_mm3 = box.VolumeMm3();
  const VoxelGrid g = MakeVoxelGrid(box, voxels);
  if (views.empty() || g.count() == 0) return est;
  std::atomic<uint64_t> kept{0};
  // One z slice per task: every voxel centre tested against every view,
  // stopping at the first view it falls outside of.
  cv::parallel_for_(cv::Range(0, g.nz), [&](const cv::Range& range) {
    uint64_t local = 0;
    for (int k = range.start; k < range.end; ++k) {
      const double z = box.z_l + (k + 0.5) * g.dz;
      for (int j = 0; j < g.ny; ++j) {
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
  est.points = g.count();
  est.hits = kept.load();
  est.raw_volume_mm3 = double(est.hits) * g.voxel_volume_mm3();
  est.volume_mm3 = est.raw_volume_mm3;
  return est;
}

}  // namespace mcv
