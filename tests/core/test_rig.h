// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Shared fixtures of the core tests: a synthetic five-camera rig of known
// parameters, exact analytic shapes, and their exact silhouette masks (a
// pixel is inside when the ray through its centre hits the shape).
#pragma once

#include "core/camera.h"
#include "core/view.h"

#include <opencv2/core.hpp>

#include <vector>

namespace mcv::test {

// A camera at `centre` looking at `target`, image x to the right of the
// viewing direction, y down (OpenCV), principal point in the image centre.
Camera LookAt(const cv::Vec3d& centre, const cv::Vec3d& target, double fx = 1000, int width = 1280,
              int height = 720, const std::vector<double>& distortion = {});

// The paper's rig: camera 0 looks straight down from 365 mm above
// (80, -50, 0); cameras 1..4 stand around it at azimuths 0, 90, 180, 270
// degrees, 350 mm from (80, -50, 35), looking at it 40 degrees below the
// horizontal. fx = fy = 1000, 1280x720, optional distortion on every camera.
std::vector<Camera> PaperRig(const std::vector<double>& distortion = {});

// An ellipsoid (a sphere when the semi-axes are equal): X = centre + Q diag(a) u,
// |u| <= 1, Q a rotation whose columns are the axes in the world frame.
struct Ellipsoid {
  cv::Vec3d centre;
  cv::Matx33d Q = cv::Matx33d::eye();
  cv::Vec3d semi_axes;

  static Ellipsoid Sphere(const cv::Vec3d& centre, double radius);
  bool Inside(const cv::Vec3d& x) const;
  // True when the ray meets the solid at some s >= 0.
  bool Hits(const Ray& ray) const;
  double VolumeMm3() const;
  // Exact axis-aligned bounds: half-extent along axis j is |row j of Q diag(a)|.
  cv::Vec3d HalfExtent() const;
  // Points on the surface, quasi-uniform over the unit sphere's parametrisation.
  std::vector<cv::Vec3d> SurfacePoints(int n) const;
};

// The paper's ball (r = 36.8 mm) resting on the belt under the top camera.
Ellipsoid PaperBall();
// A rotated ellipsoid (semi-axes 45, 30, 22 mm) resting on the belt.
Ellipsoid TiltedEllipsoid();

// Exact silhouette: pixel (col, row) is 255 when the ray through (col, row)
// hits the shape. Computed in parallel.
cv::Mat ExactMask(const Camera& camera, const Ellipsoid& shape);
std::vector<View> ExactViews(const std::vector<Camera>& cameras, const Ellipsoid& shape);

}  // namespace mcv::test
