// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The default five-camera rig (see renderer.h), shaped like the paper's and
// like the development rig the accuracy tests measure against.
#include "render/renderer.h"

#include <cmath>
#include <stdexcept>

namespace mcv {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kWidth = 1280;
constexpr int kHeight = 720;
constexpr double kFocalPx = 1000;
constexpr double kTopHeightMm = 365;
constexpr double kSideDistanceMm = 350;
// Degrees below horizontal of cameras 1..4 (east, north, west, south).
constexpr double kSideElevationDeg[4] = {40, 39, 41, 42};

Camera BaseCamera() {
  Camera cam;
  cam.width = kWidth;
  cam.height = kHeight;
  cam.K = cv::Matx33d(kFocalPx, 0, (kWidth - 1) / 2.0, 0, kFocalPx, (kHeight - 1) / 2.0, 0, 0, 1);
  cam.distortion = {0, 0, 0, 0, 0};
  return cam;
}

// A camera at `centre` aimed at `target` with the image's up as close to
// world +z as possible: rows of R are the camera axes in world coordinates.
Camera LookAt(const cv::Vec3d& centre, const cv::Vec3d& target) {
  Camera cam = BaseCamera();
  const cv::Vec3d z = cv::normalize(target - centre);              // forward
  const cv::Vec3d x = cv::normalize(z.cross(cv::Vec3d(0, 0, 1)));  // right
  const cv::Vec3d y = z.cross(x);                                  // down
  cam.R = cv::Matx33d(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);
  cam.t = -(cam.R * centre);
  return cam;
}

}  // namespace

cv::Vec3d DefaultRigCentre() { return cv::Vec3d(80, -50, 0); }

std::vector<Camera> DefaultRig() {
  const cv::Vec3d centre = DefaultRigCentre();
  std::vector<Camera> rig;
  // Camera 0: straight down, image right = world +x, image down = world -y.
  Camera top = BaseCamera();
  top.R = cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  top.t = -(top.R * (centre + cv::Vec3d(0, 0, kTopHeightMm)));
  rig.push_back(top);
  for (int i = 0; i < 4; ++i) {
    const double azimuth = i * kPi / 2;  // east (+x), north (+y), west, south
    const double elevation = kSideElevationDeg[i] * kPi / 180;
    const cv::Vec3d offset(std::cos(elevation) * std::cos(azimuth),
                           std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    rig.push_back(LookAt(centre + kSideDistanceMm * offset, centre));
  }
  return rig;
}

const char* DefaultRigCameraName(int index) {
  static const char* const kNames[] = {"top", "east", "north", "west", "south"};
  if (index < 0 || index >= 5) throw std::out_of_range("default rig has cameras 0..4");
  return kNames[index];
}

std::unique_ptr<Shape> PaperBall() {
  const double radius = 36.8;
  return MakeSphere(DefaultRigCentre() + cv::Vec3d(0, 0, radius), radius);
}

}  // namespace mcv
