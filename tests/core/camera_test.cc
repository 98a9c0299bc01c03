// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Camera model: projection against OpenCV's own, round trips through the
// inverse, the pixel convention of the README's "Units and frames".
#include "core/camera.h"
#include "core/view.h"
#include "test_rig.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <functional>
#include <random>
#include <string>
#include <vector>

namespace mcv {
namespace {

struct Model {
  std::string name;
  std::vector<double> distortion;
};

// One realistic set of coefficients per length OpenCV knows; each model is
// monotonic (invertible) over the whole 1280x720, fx = 1000 image.
std::vector<Model> Models() {
  return {
      {"pinhole", {}},
      {"zeros5", {0, 0, 0, 0, 0}},
      {"k1k2p1p2", {-0.21, 0.05, 0.0012, -0.0007}},
      {"k1k2p1p2k3", {-0.28, 0.07, 0.001, -0.0005, -0.008}},
      {"rational8", {0.1, -0.05, 0.001, -0.0005, 0.01, 0.05, -0.01, 0.002}},
      {"thinprism12",
       {-0.2, 0.04, 0.0008, 0.0004, -0.003, 0.02, -0.004, 0.001, 0.002, -0.001, 0.0015, -0.0005}},
      {"tilted14",
       {-0.2, 0.04, 0.0008, 0.0004, -0.003, 0.02, -0.004, 0.001, 0.002, -0.001, 0.0015, -0.0005,
        0.01, -0.015}},
  };
}

// ImgFromWorld of each point against cv::projectPoints with these
// distortion coefficients, within 1e-8 px; what(i) names point i in a
// failure. A point ImgFromWorld refuses is a fatal failure.
void ExpectImgFromWorldMatchesProjectPoints(const Camera& cam, const std::vector<cv::Vec3d>& pts,
                                            const std::vector<double>& distortion,
                                            const std::function<std::string(size_t)>& what) {
  cv::Mat rvec;
  cv::Rodrigues(cv::Mat(cam.R), rvec);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(pts, rvec, cv::Mat(cam.t), cv::Mat(cam.K), distortion, expected);
  ASSERT_EQ(expected.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    cv::Point2d px;
    ASSERT_TRUE(cam.ImgFromWorld(pts[i], &px));
    EXPECT_NEAR(px.x, expected[i].x, 1e-8) << what(i);
    EXPECT_NEAR(px.y, expected[i].y, 1e-8) << what(i);
  }
}

class CameraModelTest : public ::testing::TestWithParam<Model> {
 protected:
  // A side camera of the paper's rig, with this model's distortion.
  Camera Cam() const { return test::PaperRig(GetParam().distortion)[2]; }

  // World points that project all over the image, at depths 150..600 mm.
  std::vector<cv::Vec3d> WorldPoints(const Camera& cam) const {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> x(-0.62, 0.62), y(-0.35, 0.35), z(150, 600);
    std::vector<cv::Vec3d> pts;
    for (int i = 0; i < 500; ++i) {
      const double depth = z(rng);
      pts.push_back(cam.WorldFromCam(cv::Vec3d(x(rng) * depth, y(rng) * depth, depth)));
    }
    return pts;
  }
};

TEST_P(CameraModelTest, PixelRayPassesThroughThePoint) {
  Camera cam = Cam();
  cam.K(0, 1) = 0.8;  // a little skew: the round trip must invert it too
  for (const cv::Vec3d& X : WorldPoints(cam)) {
    cv::Point2d px;
    ASSERT_TRUE(cam.ImgFromWorld(X, &px));
    const Ray ray = cam.WorldRayFromImg(px);
    EXPECT_NEAR(cv::norm(ray.direction), 1.0, 1e-12);
    EXPECT_NEAR(cv::norm(ray.origin - cam.Centre()), 0.0, 1e-9);
    const cv::Vec3d to_point = X - ray.origin;
    const double dist = cv::norm(to_point);
    EXPECT_GT(to_point.dot(ray.direction), 0.0);  // in front, not behind
    // Distance of X from the ray, relative to its distance from the camera.
    EXPECT_LT(cv::norm(to_point.cross(ray.direction)) / dist, 1e-9)
        << "point " << X << " pixel " << px;
  }
}

TEST_P(CameraModelTest, ImgFromWorldMatchesProjectPoints) {
  const Camera cam = Cam();  // no skew: projectPoints ignores K(0, 1)
  ASSERT_NO_FATAL_FAILURE(ExpectImgFromWorldMatchesProjectPoints(
      cam, WorldPoints(cam), cam.distortion,
      [](size_t i) { return "point " + std::to_string(i); }));
}

TEST_P(CameraModelTest, UndistortInvertsDistort) {
  const Camera cam = Cam();
  // The normalized coordinates of the whole image, corners included.
  for (double x = -0.66; x <= 0.66; x += 0.03)
    for (double y = -0.38; y <= 0.38; y += 0.02) {
      const cv::Point2d p(x, y);
      const cv::Point2d back = cam.Undistort(cam.Distort(p));
      EXPECT_NEAR(back.x, x, 1e-12) << "at " << p;
      EXPECT_NEAR(back.y, y, 1e-12) << "at " << p;
      const cv::Point2d forth = cam.Distort(cam.Undistort(p));
      EXPECT_NEAR(forth.x, x, 1e-12) << "at " << p;
      EXPECT_NEAR(forth.y, y, 1e-12) << "at " << p;
    }
}

TEST_P(CameraModelTest, HasDistortionOnlyForNonZeroCoefficients) {
  bool any = false;
  for (double c : GetParam().distortion) any = any || c != 0.0;
  EXPECT_EQ(Cam().HasDistortion(), any);
}

INSTANTIATE_TEST_SUITE_P(AllModels, CameraModelTest, ::testing::ValuesIn(Models()),
                         [](const ::testing::TestParamInfo<Model>& info) {
                           return info.param.name;
                         });

TEST(CameraTest, EachCoefficientMatchesProjectPointsAlone) {
  // One coefficient at a time, so a swapped index cannot hide behind others.
  const std::vector<double> values = {-0.2, 0.05,  0.002,  -0.003, -0.01,  0.03, -0.02,
                                      0.01, 0.004, -0.003, 0.002,  -0.001, 0.02, -0.03};
  for (size_t i = 0; i < values.size(); ++i) {
    std::vector<double> d(14, 0.0);
    d[i] = values[i];
    const Camera cam = test::PaperRig(d)[1];
    const std::vector<cv::Vec3d> pts = {cam.WorldFromCam({0.5 * 300, 0.3 * 300, 300}),
                                        cam.WorldFromCam({-0.4 * 200, 0.2 * 200, 200}),
                                        cam.WorldFromCam({0.1 * 400, -0.33 * 400, 400})};
    ASSERT_NO_FATAL_FAILURE(ExpectImgFromWorldMatchesProjectPoints(
        cam, pts, d, [i](size_t) { return "coefficient " + std::to_string(i); }));
  }
}

TEST(CameraTest, PixelOfFollowsOpenCvCentres) {
  EXPECT_EQ(Camera::PixelOf({2.49, 0.0}), cv::Point(2, 0));
  EXPECT_EQ(Camera::PixelOf({2.5, 0.0}), cv::Point(3, 0));
  EXPECT_EQ(Camera::PixelOf({2.0, 7.0}), cv::Point(2, 7));
  EXPECT_EQ(Camera::PixelOf({1.5, 6.51}), cv::Point(2, 7));
  EXPECT_EQ(Camera::PixelOf({-0.5, -0.49}), cv::Point(0, 0));
  EXPECT_EQ(Camera::PixelOf({-0.51, -0.5}), cv::Point(-1, 0));
  EXPECT_EQ(Camera::PixelOf({-1.6, 3.49999}), cv::Point(-2, 3));
}

TEST(CameraTest, CentreIsMinusRTransposeT) {
  for (const Camera& cam : test::PaperRig()) {
    const cv::Vec3d expected = -(cam.R.t() * cam.t);
    EXPECT_NEAR(cv::norm(cam.Centre() - expected), 0.0, 1e-12);
    EXPECT_NEAR(cv::norm(cam.CamFromWorld(cam.Centre())), 0.0, 1e-9);
    // The viewing direction maps to the camera's +z axis.
    const cv::Vec3d z = cam.R * cam.ViewingDirection();
    EXPECT_NEAR(cv::norm(z - cv::Vec3d(0, 0, 1)), 0.0, 1e-12);
  }
  // The rig as built: the top camera 365 mm above (80, -50, 0), looking down.
  const Camera top = test::PaperRig()[0];
  EXPECT_NEAR(cv::norm(top.Centre() - cv::Vec3d(80, -50, 365)), 0.0, 1e-9);
  EXPECT_NEAR(top.ViewingDirection()[2], -1.0, 1e-12);
}

TEST(CameraTest, WorldFromCamInvertsCamFromWorld) {
  const Camera cam = test::PaperRig()[3];
  const cv::Vec3d X(12.5, -40.25, 17);
  EXPECT_NEAR(cv::norm(cam.WorldFromCam(cam.CamFromWorld(X)) - X), 0.0, 1e-12);
}

TEST(CameraTest, PointsBehindTheCameraDoNotProject) {
  const Camera cam = test::PaperRig()[0];
  cv::Point2d px(-7, -7);
  EXPECT_FALSE(cam.ImgFromWorld({80, -50, 400}, &px));  // above the top camera
  EXPECT_FALSE(cam.ImgFromWorld(cam.Centre(), &px));    // z_cam = 0
  EXPECT_EQ(px, cv::Point2d(-7, -7));                   // left unchanged
  EXPECT_TRUE(cam.ImgFromWorld({80, -50, 0}, &px));
  EXPECT_NEAR(px.x, 639.5, 1e-9);  // the principal point
  EXPECT_NEAR(px.y, 359.5, 1e-9);
}

TEST(CameraTest, IntersectPlane) {
  const Ray down{{1, 2, 10}, {0, 0, -1}};
  cv::Vec3d hit;
  ASSERT_TRUE(IntersectPlane(down, {0, 0, 1}, 0, &hit));
  EXPECT_NEAR(cv::norm(hit - cv::Vec3d(1, 2, 0)), 0.0, 1e-12);
  EXPECT_FALSE(IntersectPlane(down, {0, 0, 1}, 20, &hit));  // behind the origin
  const Ray sideways{{1, 2, 10}, {1, 0, 0}};
  EXPECT_FALSE(IntersectPlane(sideways, {0, 0, 1}, 0, &hit));  // parallel
  ASSERT_TRUE(IntersectPlane(sideways, {2, 0, 0}, 8, &hit));   // 2x = 8
  EXPECT_NEAR(cv::norm(hit - cv::Vec3d(4, 2, 10)), 0.0, 1e-12);
}

// A camera whose pixel coordinates are the world x, y of points at z = 1:
// K = I, R = I, t = 0, so InsideSilhouette's pixel choice can be read off.
View UnitView() {
  View v;
  v.camera.width = 6;
  v.camera.height = 5;
  v.mask = cv::Mat::zeros(5, 6, CV_8UC1);
  v.mask.at<uint8_t>(3, 2) = 1;  // row 3, col 2: covers u in [1.5, 2.5), v in [2.5, 3.5)
  return v;
}

TEST(ViewTest, InsideSilhouetteUsesThePixelAPointFallsIn) {
  const View v = UnitView();
  EXPECT_TRUE(InsideSilhouette(v, {2.0, 3.0, 1}));
  EXPECT_TRUE(InsideSilhouette(v, {2.49, 3.49, 1}));
  EXPECT_TRUE(InsideSilhouette(v, {1.5, 2.5, 1}));
  EXPECT_FALSE(InsideSilhouette(v, {2.5, 3.0, 1}));   // column 3
  EXPECT_FALSE(InsideSilhouette(v, {1.49, 3.0, 1}));  // column 1
  EXPECT_FALSE(InsideSilhouette(v, {2.0, 3.5, 1}));   // row 4
  EXPECT_FALSE(InsideSilhouette(v, {2.0, 2.49, 1}));  // row 2
  // Scale-invariant along the ray; behind the camera it is outside.
  EXPECT_TRUE(InsideSilhouette(v, {20.0, 30.0, 10}));
  EXPECT_FALSE(InsideSilhouette(v, {-2.0, -3.0, -1}));
}

TEST(ViewTest, InsideSilhouetteIsFalseOutsideTheImage) {
  View v = UnitView();
  v.mask.setTo(255);
  EXPECT_TRUE(InsideSilhouette(v, {-0.5, -0.5, 1}));  // pixel (0, 0)
  EXPECT_FALSE(InsideSilhouette(v, {-0.51, 0, 1}));   // pixel (-1, 0)
  EXPECT_TRUE(InsideSilhouette(v, {5.49, 4.49, 1}));  // pixel (5, 4)
  EXPECT_FALSE(InsideSilhouette(v, {5.5, 0, 1}));     // pixel (6, 0)
  EXPECT_FALSE(InsideSilhouette(v, {0, 4.5, 1}));     // pixel (0, 5)
}

}  // namespace
}  // namespace mcv
