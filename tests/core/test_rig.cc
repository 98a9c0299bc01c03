// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "test_rig.h"

#include <opencv2/core/utility.hpp>

#include <cmath>

namespace mcv::test {

Camera LookAt(const cv::Vec3d& centre, const cv::Vec3d& target, double fx, int width, int height,
              const std::vector<double>& distortion) {
  const cv::Vec3d forward = cv::normalize(target - centre);
  // Straight down, "right" is world +x and "down" in the image is world -y.
  cv::Vec3d up(0, 0, 1);
  if (std::abs(forward.dot(up)) > 0.999) up = cv::Vec3d(0, 1, 0);
  const cv::Vec3d right = cv::normalize(forward.cross(up));
  const cv::Vec3d down = forward.cross(right);
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.K = cv::Matx33d(fx, 0, (width - 1) / 2.0, 0, fx, (height - 1) / 2.0, 0, 0, 1);
  cam.distortion = distortion;
  cam.R = cv::Matx33d(right[0], right[1], right[2], down[0], down[1], down[2], forward[0],
                      forward[1], forward[2]);
  cam.t = -(cam.R * centre);
  return cam;
}

std::vector<Camera> PaperRig(const std::vector<double>& distortion) {
  std::vector<Camera> rig;
  rig.push_back(LookAt({80, -50, 365}, {80, -50, 0}, 1000, 1280, 720, distortion));
  const cv::Vec3d target(80, -50, 35);
  const double elevation = 40 * CV_PI / 180, distance = 350;
  for (int k = 0; k < 4; ++k) {
    const double azimuth = k * CV_PI / 2;
    const cv::Vec3d offset(std::cos(elevation) * std::cos(azimuth),
                           std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    rig.push_back(LookAt(target + distance * offset, target, 1000, 1280, 720, distortion));
  }
  return rig;
}

Ellipsoid Ellipsoid::Sphere(const cv::Vec3d& centre, double radius) {
  Ellipsoid e;
  e.centre = centre;
  e.semi_axes = cv::Vec3d(radius, radius, radius);
  return e;
}

bool Ellipsoid::Inside(const cv::Vec3d& x) const {
  const cv::Vec3d u = Q.t() * (x - centre);
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (u[i] / semi_axes[i]) * (u[i] / semi_axes[i]);
  return s <= 1.0;
}

bool Ellipsoid::Hits(const Ray& ray) const {
  cv::Vec3d o = Q.t() * (ray.origin - centre), d = Q.t() * ray.direction;
  for (int i = 0; i < 3; ++i) {
    o[i] /= semi_axes[i];
    d[i] /= semi_axes[i];
  }
  const double a = d.dot(d), b = 2 * o.dot(d), c = o.dot(o) - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return false;
  const double far = (-b + std::sqrt(disc)) / (2 * a);
  return far >= 0;
}

double Ellipsoid::VolumeMm3() const {
  return 4.0 / 3.0 * CV_PI * semi_axes[0] * semi_axes[1] * semi_axes[2];
}

cv::Vec3d Ellipsoid::HalfExtent() const {
  cv::Vec3d h;
  for (int j = 0; j < 3; ++j) {
    double s = 0;
    for (int i = 0; i < 3; ++i) s += (Q(j, i) * semi_axes[i]) * (Q(j, i) * semi_axes[i]);
    h[j] = std::sqrt(s);
  }
  return h;
}

std::vector<cv::Vec3d> Ellipsoid::SurfacePoints(int n) const {
  // Fibonacci points on the unit sphere, mapped by Q diag(a); plus the six
  // points where the surface touches its axis-aligned bounding box.
  std::vector<cv::Vec3d> pts;
  const double golden = CV_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = golden * i;
    const cv::Vec3d u(r * std::cos(phi), r * std::sin(phi), z);
    pts.push_back(centre +
                  Q * cv::Vec3d(semi_axes[0] * u[0], semi_axes[1] * u[1], semi_axes[2] * u[2]));
  }
  // The extreme point along world axis j: centre +- A A^T e_j / |A^T e_j|.
  const cv::Matx33d A = Q * cv::Matx33d::diag(semi_axes);
  for (int j = 0; j < 3; ++j) {
    cv::Vec3d e(0, 0, 0);
    e[j] = 1;
    const cv::Vec3d at = A.t() * e;
    const cv::Vec3d p = A * (at / cv::norm(at));
    pts.push_back(centre + p);
    pts.push_back(centre - p);
  }
  return pts;
}

Ellipsoid PaperBall() { return Ellipsoid::Sphere({80, -50, 36.8}, 36.8); }

Ellipsoid TiltedEllipsoid() {
  Ellipsoid e;
  e.semi_axes = cv::Vec3d(45, 30, 22);
  // Rz(35 deg) * Rx(25 deg): a yawed, rolled ellipsoid.
  const double a = 35 * CV_PI / 180, b = 25 * CV_PI / 180;
  const cv::Matx33d rz(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1);
  const cv::Matx33d rx(1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b));
  e.Q = rz * rx;
  e.centre = cv::Vec3d(75, -45, 0);
  e.centre[2] = e.HalfExtent()[2];  // resting on the belt
  return e;
}

cv::Mat ExactMask(const Camera& camera, const Ellipsoid& shape) {
  cv::Mat mask(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  cv::parallel_for_(cv::Range(0, camera.height), [&](const cv::Range& rows) {
    for (int row = rows.start; row < rows.end; ++row) {
      uint8_t* out = mask.ptr<uint8_t>(row);
      for (int col = 0; col < camera.width; ++col)
        out[col] = shape.Hits(camera.WorldRayFromImg(cv::Point2d(col, row))) ? 255 : 0;
    }
  });
  return mask;
}

std::vector<View> ExactViews(const std::vector<Camera>& cameras, const Ellipsoid& shape) {
  std::vector<View> views;
  for (const Camera& cam : cameras) views.push_back({cam, ExactMask(cam, shape)});
  return views;
}

}  // namespace mcv::test
