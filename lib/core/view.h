// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// What the volume estimator works on: calibrated views with their silhouette
// masks, and the axis-aligned box the points are drawn in.
#pragma once

#include "core/camera.h"

#include <opencv2/core.hpp>

#include <vector>

namespace mcv {

// One camera's silhouette: mask is CV_8UC1 of the camera's image size,
// non-zero inside the object.
struct View {
  Camera camera;
  cv::Mat mask;
};

// Axis-aligned box in the world frame, mm.
struct Box {
  double x_l = 0, x_u = 0, y_l = 0, y_u = 0, z_l = 0, z_u = 0;

  bool Empty() const { return !(x_u > x_l && y_u > y_l && z_u > z_l); }
  double VolumeMm3() const { return Empty() ? 0.0 : (x_u - x_l) * (y_u - y_l) * (z_u - z_l); }
  bool Contains(const cv::Vec3d& p) const {
    return p[0] >= x_l && p[0] <= x_u && p[1] >= y_l && p[1] <= y_u && p[2] >= z_l && p[2] <= z_u;
  }
  // Point of the box at unit coordinates u in [0, 1)^3.
  cv::Vec3d At(double u0, double u1, double u2) const {
    return {x_l + u0 * (x_u - x_l), y_l + u1 * (y_u - y_l), z_l + u2 * (z_u - z_l)};
  }
};

// True when the world point projects into a non-zero pixel of the view's mask
// (the pixel it falls in, README "Units and frames"); false when behind the camera or outside
// the image.
bool InsideSilhouette(const View& view, const cv::Vec3d& x_world);

}  // namespace mcv
