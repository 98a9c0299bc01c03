// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The default rig: its geometry as documented, and the shipped calibration
// files (calibration/rig/) equal to DefaultRig().
#include "core/calibration.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace mcv {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string SourceRoot() {
  const char* root = std::getenv("MCV_SOURCE_ROOT");
  return root ? root : ".";
}

void ExpectSameCamera(const Camera& a, const Camera& b, const std::string& what) {
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(a.K(r, c), b.K(r, c), 1e-9) << what;
      EXPECT_NEAR(a.R(r, c), b.R(r, c), 1e-12) << what;
    }
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.t[i], b.t[i], 1e-9) << what;
  EXPECT_EQ(a.HasDistortion(), b.HasDistortion()) << what;
  ASSERT_EQ(a.distortion.size(), b.distortion.size()) << what;
  for (size_t i = 0; i < a.distortion.size(); ++i)
    EXPECT_EQ(a.distortion[i], b.distortion[i]) << what;
}

TEST(RigTest, DefaultRigGeometry) {
  const std::vector<Camera> rig = DefaultRig();
  ASSERT_EQ(rig.size(), 5u);
  const cv::Vec3d centre = DefaultRigCentre();
  EXPECT_EQ(centre, cv::Vec3d(80, -50, 0));
  for (size_t i = 0; i < rig.size(); ++i) {
    const Camera& cam = rig[i];
    SCOPED_TRACE("camera " + std::to_string(i));
    EXPECT_NO_THROW(ValidateCamera(cam, "DefaultRig()"));
    EXPECT_EQ(cam.width, 1280);
    EXPECT_EQ(cam.height, 720);
    EXPECT_FALSE(cam.HasDistortion());
    const double hfov = 2 * std::atan(cam.width / 2.0 / cam.K(0, 0)) * 180 / kPi;
    EXPECT_NEAR(hfov, 65, 1);
    // Aimed at the rig centre: it projects onto the principal point.
    cv::Point2d px;
    ASSERT_TRUE(cam.ImgFromWorld(centre, &px));
    EXPECT_NEAR(px.x, cam.K(0, 2), 1e-9);
    EXPECT_NEAR(px.y, cam.K(1, 2), 1e-9);
    EXPECT_NEAR(cam.K(0, 2), 639.5, 1e-12);
    EXPECT_NEAR(cam.K(1, 2), 359.5, 1e-12);
    // Image up is world up (side cameras) or north (top camera): a point
    // above the rig centre projects higher in the image (smaller v).
    const cv::Vec3d up = i == 0 ? cv::Vec3d(0, 10, 0) : cv::Vec3d(0, 0, 10);
    cv::Point2d px_up;
    ASSERT_TRUE(cam.ImgFromWorld(centre + up, &px_up));
    EXPECT_LT(px_up.y, px.y - 5);
    EXPECT_NEAR(px_up.x, px.x, 1e-6);
  }
  // Camera 0 straight down, 365 mm up.
  EXPECT_LT(cv::norm(rig[0].Centre() - (centre + cv::Vec3d(0, 0, 365))), 1e-9);
  EXPECT_LT(cv::norm(rig[0].ViewingDirection() - cv::Vec3d(0, 0, -1)), 1e-12);
  // Cameras 1..4: east, north, west, south, 350 mm away, 38-42 degrees down.
  const cv::Vec3d compass[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  for (int i = 1; i <= 4; ++i) {
    SCOPED_TRACE("camera " + std::to_string(i));
    const cv::Vec3d offset = rig[i].Centre() - centre;
    EXPECT_NEAR(cv::norm(offset), 350, 1e-9);
    const cv::Vec3d horizontal(offset[0], offset[1], 0);
    EXPECT_GT(cv::normalize(horizontal).dot(compass[i - 1]), 1 - 1e-12);
    const double elevation = std::atan2(offset[2], cv::norm(horizontal)) * 180 / kPi;
    EXPECT_GE(elevation, 38 - 1e-9);
    EXPECT_LE(elevation, 42 + 1e-9);
    // Looking down at the same angle.
    EXPECT_NEAR(std::asin(-rig[i].ViewingDirection()[2]) * 180 / kPi, elevation, 1e-9);
  }
  EXPECT_STREQ(DefaultRigCameraName(0), "top");
  EXPECT_STREQ(DefaultRigCameraName(4), "south");
}

TEST(RigTest, PaperBallRestsOnTheBeltAtTheRigCentre) {
  const auto ball = PaperBall();
  EXPECT_NEAR(ball->VolumeMm3() / 1000, 208.75, 0.005);
  const Aabb b = ball->Bounds();
  EXPECT_NEAR(b.lo[2], 0, 1e-12);
  EXPECT_NEAR(b.hi[2], 73.6, 1e-12);
  EXPECT_NEAR(0.5 * (b.lo[0] + b.hi[0]), 80, 1e-12);
  EXPECT_NEAR(0.5 * (b.lo[1] + b.hi[1]), -50, 1e-12);
  EXPECT_TRUE(ball->Inside(cv::Vec3d(80, -50, 1e-6)));
  EXPECT_FALSE(ball->Inside(cv::Vec3d(80, -50, -1e-6)));
}

TEST(RigTest, ShippedRigFileEqualsDefaultRig) {
  const std::string path = SourceRoot() + "/calibration/rig/default-rig.yml";
  const std::vector<Camera> shipped = LoadRig(path);
  const std::vector<Camera> rig = DefaultRig();
  ASSERT_EQ(shipped.size(), rig.size()) << path;
  for (size_t i = 0; i < rig.size(); ++i)
    ExpectSameCamera(shipped[i], rig[i], path + " camera_" + std::to_string(i));
}

TEST(RigTest, ShippedCameraFilesEqualDefaultRig) {
  const std::vector<Camera> rig = DefaultRig();
  for (size_t i = 0; i < rig.size(); ++i) {
    const std::string path = SourceRoot() + "/calibration/rig/cam" + std::to_string(i) + ".yml";
    ExpectSameCamera(LoadCamera(path), rig[i], path);
  }
}

}  // namespace
}  // namespace mcv
