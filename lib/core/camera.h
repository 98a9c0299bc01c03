// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// A calibrated camera: OpenCV's pinhole model with lens distortion, in the
// world frame of README, "Units and frames" (belt plane z = 0, z up, millimetres).
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace mcv {

// A ray in the world frame: origin + s * direction, s >= 0, direction unit.
struct Ray {
  cv::Vec3d origin;
  cv::Vec3d direction;
  cv::Vec3d At(double s) const { return origin + s * direction; }
};

struct Camera {
  int width = 0;  // image size in pixels
  int height = 0;
  cv::Matx33d K = cv::Matx33d::eye();  // camera matrix
  // OpenCV's distortion model: (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]]),
  // empty or all zeros for an ideal pinhole.
  std::vector<double> distortion;
  // cam_from_world: x_cam = R * X_world + t (t in mm).
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t = cv::Vec3d(0, 0, 0);
  double rms_reprojection_error = -1;  // px, < 0 when unknown

  bool HasDistortion() const;

  cv::Vec3d CamFromWorld(const cv::Vec3d& x_world) const { return R * x_world + t; }
  cv::Vec3d WorldFromCam(const cv::Vec3d& x_cam) const { return R.t() * (x_cam - t); }
  // Camera centre in the world frame: C = -R^T t.
  cv::Vec3d Centre() const { return -(R.t() * t); }
  // Optical axis (camera +z) in the world frame.
  cv::Vec3d ViewingDirection() const { return R.t() * cv::Vec3d(0, 0, 1); }

  // Normalized image coordinates (x/z, y/z) -> distorted normalized coordinates.
  cv::Point2d Distort(const cv::Point2d& xy) const;
  // Inverse of Distort by fixed-point iteration (as cv::undistortPoints).
  cv::Point2d Undistort(const cv::Point2d& xy_distorted) const;

  // Camera-frame point -> pixel, with distortion. Requires z > 0.
  cv::Point2d ImgFromCam(const cv::Vec3d& x_cam) const;
  // Pixel -> camera-frame direction with z = 1 (distortion removed).
  cv::Vec3d CamFromImg(const cv::Point2d& px) const;

  // World point -> pixel. Returns false when the point is not in front of
  // the camera (z_cam <= 0); *px is then left unchanged.
  bool ImgFromWorld(const cv::Vec3d& x_world, cv::Point2d* px) const;
  // Pixel -> world ray from the camera centre.
  Ray WorldRayFromImg(const cv::Point2d& px) const;

  // The pixel a projected point falls in: (floor(u + 0.5), floor(v + 0.5)),
  // each clamped to +-2^30 (NaN to -2^30): outside every image.
  static cv::Point PixelOf(const cv::Point2d& px);
  bool InImage(const cv::Point& pixel) const {
    return pixel.x >= 0 && pixel.y >= 0 && pixel.x < width && pixel.y < height;
  }
};

// Intersection of a ray with the plane n . X = d; returns false when the ray
// is parallel to it or the plane lies behind the origin.
bool IntersectPlane(const Ray& ray, const cv::Vec3d& n, double d, cv::Vec3d* hit);

}  // namespace mcv
