// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/camera.h"

#include <cmath>

namespace mcv {

namespace {

// Coefficient i of OpenCV's distortion vector, 0 past its end.
inline double Coef(const std::vector<double>& d, size_t i) { return i < d.size() ? d[i] : 0.0; }

// OpenCV's tilted-sensor model (coefficients tau_x, tau_y): the projection
// matrix applied to distorted normalized coordinates (calib3d's
// computeTiltProjectionMatrix, written out).
cv::Matx33d TiltMatrix(double tau_x, double tau_y) {
  const double cx = std::cos(tau_x), sx = std::sin(tau_x);
  const double cy = std::cos(tau_y), sy = std::sin(tau_y);
  const cv::Matx33d rot_x(1, 0, 0, 0, cx, sx, 0, -sx, cx);
  const cv::Matx33d rot_y(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
  const cv::Matx33d rot_xy = rot_y * rot_x;
  const cv::Matx33d proj_z(rot_xy(2, 2), 0, -rot_xy(0, 2), 0, rot_xy(2, 2), -rot_xy(1, 2), 0, 0, 1);
  return proj_z * rot_xy;
}

}  // namespace

bool Camera::HasDistortion() const {
  for (double c : distortion)
    if (c != 0.0) return true;
  return false;
}

cv::Point2d Camera::Distort(const cv::Point2d& xy) const {
  if (!HasDistortion()) return xy;
  const auto& d = distortion;
  const double x = xy.x, y = xy.y;
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1 + Coef(d, 0) * r2 + Coef(d, 1) * r4 + Coef(d, 4) * r6) /
                        (1 + Coef(d, 5) * r2 + Coef(d, 6) * r4 + Coef(d, 7) * r6);
  const double p1 = Coef(d, 2), p2 = Coef(d, 3);
  double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) + Coef(d, 8) * r2 +
              Coef(d, 9) * r4;
  double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y + Coef(d, 10) * r2 +
              Coef(d, 11) * r4;
  const double tau_x = Coef(d, 12), tau_y = Coef(d, 13);
  if (tau_x != 0.0 || tau_y != 0.0) {
    const cv::Vec3d v = TiltMatrix(tau_x, tau_y) * cv::Vec3d(xd, yd, 1.0);
    xd = v[0] / v[2];
    yd = v[1] / v[2];
  }
  return {xd, yd};
}

cv::Point2d Camera::Undistort(const cv::Point2d& xy_distorted) const {
  if (!HasDistortion()) return xy_distorted;
  // Newton's method on Distort(p) = target with a numerical Jacobian: converges
  // to machine precision in a few steps for any model OpenCV calibrates,
  // where plain fixed-point iteration is slow for strong distortion.
  const cv::Point2d target = xy_distorted;
  cv::Point2d p = target;
  for (int it = 0; it < 50; ++it) {
    const cv::Point2d f = Distort(p) - target;
    if (std::abs(f.x) < 1e-14 && std::abs(f.y) < 1e-14) break;
    const double h = 1e-7;
    const cv::Point2d fx = (Distort({p.x + h, p.y}) - target - f) / h;
    const cv::Point2d fy = (Distort({p.x, p.y + h}) - target - f) / h;
    const double det = fx.x * fy.y - fy.x * fx.y;
    if (std::abs(det) < 1e-300) break;
    const cv::Point2d step((fy.y * f.x - fy.x * f.y) / det, (-fx.y * f.x + fx.x * f.y) / det);
    p -= step;
    if (std::abs(step.x) < 1e-15 && std::abs(step.y) < 1e-15) break;
  }
  return p;
}

cv::Point2d Camera::ImgFromCam(const cv::Vec3d& x_cam) const {
  const cv::Point2d xd = Distort({x_cam[0] / x_cam[2], x_cam[1] / x_cam[2]});
  return {K(0, 0) * xd.x + K(0, 1) * xd.y + K(0, 2), K(1, 1) * xd.y + K(1, 2)};
}

cv::Vec3d Camera::CamFromImg(const cv::Point2d& px) const {
  const double yd = (px.y - K(1, 2)) / K(1, 1);
  const double xd = (px.x - K(0, 2) - K(0, 1) * yd) / K(0, 0);
  const cv::Point2d xy = Undistort({xd, yd});
  return {xy.x, xy.y, 1.0};
}

bool Camera::ImgFromWorld(const cv::Vec3d& x_world, cv::Point2d* px) const {
  const cv::Vec3d x_cam = CamFromWorld(x_world);
  if (x_cam[2] <= 0) return false;
  *px = ImgFromCam(x_cam);
  return true;
}

Ray Camera::WorldRayFromImg(const cv::Point2d& px) const {
  const cv::Vec3d d = R.t() * CamFromImg(px);
  return {Centre(), d / cv::norm(d)};
}

cv::Point Camera::PixelOf(const cv::Point2d& px) {
  // A point projected next to the camera plane lands arbitrarily far away:
  // clamped to a pixel far outside any image (and NaN to one before it),
  // never a conversion out of int's range.
  constexpr double kFar = 1 << 30;
  auto index = [](double v) {
    const double p = std::floor(v + 0.5);
    if (!(p > -kFar)) return -static_cast<int>(kFar);  // NaN too
    return p < kFar ? static_cast<int>(p) : static_cast<int>(kFar);
  };
  return {index(px.x), index(px.y)};
}

bool IntersectPlane(const Ray& ray, const cv::Vec3d& n, double d, cv::Vec3d* hit) {
  const double denom = n.dot(ray.direction);
  if (std::abs(denom) < 1e-15) return false;
  const double s = (d - n.dot(ray.origin)) / denom;
  if (s < 0) return false;
  *hit = ray.At(s);
  return true;
}

}  // namespace mcv
