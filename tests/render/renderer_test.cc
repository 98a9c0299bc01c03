// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Renderer: exact silhouettes against the analytic projection of a sphere
// (a conic) and against the independent renderer's masks of the dev data;
// the realistic look; determinism; timings.
#include "core/calibration.h"
#include "render/renderer.h"
#include "devdata.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <set>
#include <string>

namespace mcv {
namespace {

double Millis(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Scene BallScene(SceneStyle style) {
  Scene scene;
  scene.style = style;
  scene.Add(PaperBall());
  return scene;
}

// The analytic silhouette of a sphere: the camera ray with direction d hits
// the sphere (centre c, radius r, camera frame) iff d . c > 0 and
// (d . c)^2 >= |d|^2 (|c|^2 - r^2) -- the quadric cone through the camera
// centre tangent to the sphere, which the pinhole maps to a conic (an
// ellipse here). Returns the mask and, per pixel, the margin |q| of the
// conic's value relative to its scale (0 on the boundary).
void AnalyticSphereMask(const Camera& cam, const cv::Vec3d& centre_world, double r, cv::Mat1b* mask,
                        cv::Mat1d* margin) {
  const cv::Vec3d c = cam.CamFromWorld(centre_world);
  const double k = c.dot(c) - r * r;
  mask->create(cam.height, cam.width);
  margin->create(cam.height, cam.width);
  for (int row = 0; row < cam.height; ++row)
    for (int col = 0; col < cam.width; ++col) {
      const cv::Vec3d d = cam.CamFromImg(cv::Point2d(col, row));
      const double dc = d.dot(c);
      const double q = dc * dc - d.dot(d) * k;
      (*mask)(row, col) = (dc > 0 && q >= 0) ? 255 : 0;
      (*margin)(row, col) = std::fabs(q) / (d.dot(d) * c.dot(c));
    }
}

void ExpectMaskEqualsConic(const Camera& cam, const cv::Vec3d& centre, double r,
                           const std::string& what) {
  Scene scene;
  scene.Add(MakeSphere(centre, r));
  const cv::Mat mask = RenderMask(cam, scene);
  ASSERT_EQ(mask.type(), CV_8UC1);
  ASSERT_EQ(mask.size(), cv::Size(cam.width, cam.height));
  cv::Mat1b expected;
  cv::Mat1d margin;
  AnalyticSphereMask(cam, centre, r, &expected, &margin);
  int differ = 0, differ_off_boundary = 0;
  for (int row = 0; row < cam.height; ++row)
    for (int col = 0; col < cam.width; ++col)
      if (mask.at<uint8_t>(row, col) != expected(row, col)) {
        ++differ;
        if (margin(row, col) > 1e-9) ++differ_off_boundary;
      }
  const int area = cv::countNonZero(expected);
  EXPECT_GT(area, 1000) << what;
  EXPECT_EQ(differ_off_boundary, 0) << what;
  EXPECT_LE(differ, 2) << what;
}

TEST(RendererTest, SphereMaskIsTheAnalyticConic) {
  const std::vector<Camera> rig = DefaultRig();
  for (size_t i = 0; i < rig.size(); ++i)
    ExpectMaskEqualsConic(rig[i], DefaultRigCentre() + cv::Vec3d(0, 0, 36.8), 36.8,
                          "default camera " + std::to_string(i));
  // Off-centre, where the projected ellipse is clearly elongated.
  ExpectMaskEqualsConic(rig[1], cv::Vec3d(150, -150, 20), 20, "off-centre sphere");
  // A camera with lens distortion: the conic holds in undistorted
  // coordinates (CamFromImg removes the distortion).
  Camera distorted = rig[2];
  distorted.distortion = {-0.12, 0.05, 0.001, -0.0008, -0.01};
  ExpectMaskEqualsConic(distorted, cv::Vec3d(60, -90, 25), 25, "distorted camera");
}

// The dev data's true cameras (gt_cameras.yml), none when MCV_DEV_DATA is
// not set or holds no cameras.
std::vector<Camera> DevCameras() {
  const std::string dir = devdata::DirFromEnv();
  if (dir.empty() || !std::filesystem::is_regular_file(dir + "/gt_cameras.yml")) return {};
  return devdata::LoadCameras(dir + "/gt_cameras.yml");
}

// s01_ball_a: the ball mesh (an icosphere of 81920 triangles with the
// sphere's volume, radius 36.80166 at the vertices) resting at (80, -50);
// its image `kind` ("mask_" or "rgb_") from camera i, as Cycles rendered it.
constexpr double kDevBallRadius = 36.80166244506836;
std::string DevBallImage(const char* kind, int i) {
  const char* names[] = {"top", "east", "north", "west", "south"};
  return devdata::DirFromEnv() + "/static/s01_ball_a/" + kind + "cam" + std::to_string(i) + "_" +
         names[i] + ".png";
}

TEST(RendererTest, MasksAgreeWithTheIndependentRenderer) {
  const std::vector<Camera> cams = DevCameras();
  if (cams.empty()) GTEST_SKIP() << "dev data not found (MCV_DEV_DATA)";
  ASSERT_EQ(cams.size(), 5u);
  const double r = kDevBallRadius;
  for (int i = 0; i < 5; ++i) {
    const Camera& cam = cams[i];
    Scene scene;
    scene.Add(MakeSphere(cv::Vec3d(80, -50, r), r));
    const cv::Mat mask = RenderMask(cam, scene);
    const std::string path = DevBallImage("mask_", i);
    const cv::Mat theirs = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(theirs.empty()) << path;
    cv::Mat both, either;
    cv::bitwise_and(mask, theirs > 127, both);
    cv::bitwise_or(mask, theirs > 127, either);
    const double iou = static_cast<double>(cv::countNonZero(both)) / cv::countNonZero(either);
    // Only boundary pixels may differ (the mesh's facets are ~0.5 mm).
    const int differ = cv::countNonZero(either) - cv::countNonZero(both);
    std::printf("dev camera %d: IoU %.5f, %d pixels differ of %d\n", i, iou, differ,
                cv::countNonZero(either));
    EXPECT_GT(iou, 0.995) << path;
    cv::Mat boundary;
    cv::morphologyEx(mask, boundary, cv::MORPH_GRADIENT, cv::Mat());
    cv::Mat differ_mask;
    cv::bitwise_xor(mask, theirs > 127, differ_mask);
    differ_mask.setTo(0, boundary);
    EXPECT_EQ(cv::countNonZero(differ_mask), 0) << "differences off the boundary, " << path;
  }
}

TEST(RendererTest, RealisticLooksLikeTheIndependentRenderer) {
  // The realistic style against Blender Cycles' renders of the same ball
  // from the same cameras: belt, floor, shading and shadow agree to a few
  // grey levels on average (their render noise is 0.5-2.5 levels).
  const std::vector<Camera> cams = DevCameras();
  if (cams.empty()) GTEST_SKIP() << "dev data not found (MCV_DEV_DATA)";
  ASSERT_EQ(cams.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    Scene scene;
    scene.style = SceneStyle::kRealistic;
    scene.Add(MakeSphere(cv::Vec3d(80, -50, kDevBallRadius), kDevBallRadius));
    const std::string path = DevBallImage("rgb_", i);
    const cv::Mat theirs = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(theirs.empty()) << path;
    cv::Mat mine, diff;
    cv::cvtColor(RenderBGR(cams[i], scene), mine, cv::COLOR_BGR2GRAY);
    cv::absdiff(mine, theirs, diff);
    const double mean_diff = cv::mean(diff)[0];
    std::printf("dev camera %d: mean |grey difference| to Cycles %.2f\n", i, mean_diff);
    EXPECT_LT(mean_diff, 6) << path;
  }
}

TEST(RendererTest, SuperquadricWithUnitExponentsRendersLikeTheEllipsoid) {
  const Camera cam = DefaultRig()[3];
  const Pose pose = Pose::FromYawRollPitch(30, 15, -20, DefaultRigCentre() + cv::Vec3d(0, 0, 30));
  Scene a, b;
  a.Add(MakeEllipsoid(pose, cv::Vec3d(40, 25, 20)));
  b.Add(MakeSuperquadric(pose, cv::Vec3d(40, 25, 20), 1, 1));
  cv::Mat diff;
  cv::bitwise_xor(RenderMask(cam, a), RenderMask(cam, b), diff);
  EXPECT_LE(cv::countNonZero(diff), 2);
  EXPECT_GT(cv::countNonZero(RenderMask(cam, a)), 10000);
}

TEST(RendererTest, MasksOfNonConvexShapesAgreeWithTheInsideTest) {
  // Along the ray through each pixel centre, a fine walk with Inside finds
  // the solid iff the mask says so (away from the silhouette boundary).
  const Camera cam = DefaultRig()[2];
  const Pose pose = Pose::FromYawRollPitch(35, 20, 10, DefaultRigCentre() + cv::Vec3d(0, 0, 30));
  const std::shared_ptr<const Shape> shapes[] = {
      MakeSuperquadric(pose, cv::Vec3d(35, 30, 28), 3.0, 2.6),
      MakeSuperquadric(pose, cv::Vec3d(35, 30, 28), 0.4, 0.7),
      MakeMesh(pose, MakeDumbbellMesh(40, 20, 9))};
  for (const auto& shape : shapes) {
    Scene scene;
    scene.Add(shape);
    const cv::Mat mask = RenderMask(cam, scene);
    cv::Mat boundary;
    cv::morphologyEx(mask, boundary, cv::MORPH_GRADIENT, cv::Mat());
    const Aabb b = shape->Bounds();
    int checked = 0, inside_pixels = 0;
    for (int row = 0; row < cam.height; row += 4)
      for (int col = 0; col < cam.width; col += 4) {
        if (boundary.at<uint8_t>(row, col)) continue;
        const Ray ray = cam.WorldRayFromImg(cv::Point2d(col, row));
        double lo = 0, hi = 1e9;
        bool hit = false;
        if (b.ClipRay(ray, &lo, &hi))
          for (int k = 0; k <= 3000 && !hit; ++k)
            hit = shape->Inside(ray.At(lo + (hi - lo) * k / 3000));
        const bool in_mask = mask.at<uint8_t>(row, col) != 0;
        ++checked;
        inside_pixels += in_mask;
        ASSERT_EQ(hit, in_mask) << shape->Describe() << " pixel " << col << "," << row;
      }
    EXPECT_GT(inside_pixels, 500) << shape->Describe();
    EXPECT_GT(checked, 50000);
  }
}

TEST(RendererTest, RealisticLook) {
  const std::vector<Camera> rig = DefaultRig();
  const Scene scene = BallScene(SceneStyle::kRealistic);
  RenderOptions opt;
  opt.supersample = 2;
  // Top view: the belt around the ball is dark grey, sRGB 30-40.
  const cv::Mat top = RenderBGR(rig[0], scene, opt);
  const cv::Mat top_bg = RenderBackground(rig[0], scene, opt);
  ASSERT_EQ(top.type(), CV_8UC3);
  const cv::Vec3b belt = top_bg.at<cv::Vec3b>(360, 640);
  EXPECT_GE(belt[1], 30);
  EXPECT_LE(belt[1], 40);
  EXPECT_EQ(belt[0], belt[2]) << "grey";
  // The ball is bright orange on top.
  const cv::Vec3b ball_top = top.at<cv::Vec3b>(360, 640);
  EXPECT_GT(ball_top[2], 180);
  EXPECT_GT(ball_top[2], ball_top[1] + 50);
  EXPECT_GT(ball_top[1], ball_top[0] + 30);
  // North view: the far belt edge is in view, black beyond it.
  const cv::Mat north_bg = RenderBackground(rig[2], scene, opt);
  cv::Mat grey;
  cv::cvtColor(north_bg, grey, cv::COLOR_BGR2GRAY);
  EXPECT_LT(grey.at<uint8_t>(5, 640), 15) << "floor beyond the belt";
  EXPECT_GT(grey.at<uint8_t>(700, 640), 28) << "belt";
  // Side view: dark underside, bright top.
  const Camera& east = rig[1];
  const cv::Mat side = RenderBGR(east, scene, opt);
  cv::Mat side_grey;
  cv::cvtColor(side, side_grey, cv::COLOR_BGR2GRAY);
  cv::Point2d top_px, bottom_px;
  ASSERT_TRUE(east.ImgFromWorld(cv::Vec3d(80, -50, 70), &top_px));
  ASSERT_TRUE(east.ImgFromWorld(cv::Vec3d(80 + 30, -50, 8), &bottom_px));
  const int lit = side_grey.at<uint8_t>(Camera::PixelOf(top_px));
  const int under = side_grey.at<uint8_t>(Camera::PixelOf(bottom_px));
  EXPECT_GT(lit, 100);
  EXPECT_LT(under, 40) << "dark underside";
  // Soft shadow on the belt: darker than the empty belt right next to the
  // ball, with a gradual penumbra (many grey levels between umbra and belt).
  cv::Mat bg_grey, img_grey;
  cv::cvtColor(RenderBackground(east, scene, opt), bg_grey, cv::COLOR_BGR2GRAY);
  const cv::Mat mask = RenderMask(east, scene);
  cv::Mat darker = (bg_grey - side_grey > 3) & (mask == 0);
  EXPECT_GT(cv::countNonZero(darker), 2000) << "a visible shadow";
  std::set<int> levels;
  for (int row = 0; row < side.rows; ++row)
    for (int col = 0; col < side.cols; ++col)
      if (darker.at<uint8_t>(row, col))
        levels.insert(bg_grey.at<uint8_t>(row, col) - side_grey.at<uint8_t>(row, col));
  EXPECT_GE(levels.size(), 8u) << "a soft, graded shadow";
  // Away from the ball and its shadow, image and background are identical.
  EXPECT_EQ(cv::norm(side(cv::Rect(0, 600, 300, 120)),
                     RenderBackground(east, scene, opt)(cv::Rect(0, 600, 300, 120)), cv::NORM_INF),
            0);
}

TEST(RendererTest, SimpleLookIsBlackBeltBrightObject) {
  const Camera cam = DefaultRig()[4];
  const Scene scene = BallScene(SceneStyle::kSimple);
  const cv::Mat img = RenderBGR(cam, scene);
  const cv::Mat mask = RenderMask(cam, scene);
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  double belt_max;
  cv::minMaxLoc(grey, nullptr, &belt_max, nullptr, nullptr, mask == 0);
  EXPECT_LT(belt_max, 12);
  // Every object pixel is clearly brighter than the belt (ambient light).
  double obj_min;
  cv::minMaxLoc(grey, &obj_min, nullptr, nullptr, nullptr, mask);
  EXPECT_GT(obj_min, belt_max + 20);
}

TEST(RendererTest, SupersamplingAntiAliasesEdges) {
  const Camera cam = DefaultRig()[0];
  const Scene scene = BallScene(SceneStyle::kSimple);
  RenderOptions one, four;
  four.supersample = 4;
  cv::Mat g1, g4;
  cv::cvtColor(RenderBGR(cam, scene, one), g1, cv::COLOR_BGR2GRAY);
  cv::cvtColor(RenderBGR(cam, scene, four), g4, cv::COLOR_BGR2GRAY);
  // Along a row through the ball's left edge: one jump at ss=1, an
  // intermediate value at ss=4 on some rows.
  const cv::Mat mask = RenderMask(cam, scene);
  int edge_intermediate = 0;
  for (int row = 300; row < 420; ++row) {
    int col = 0;
    while (col < cam.width && mask.at<uint8_t>(row, col) == 0) ++col;
    ASSERT_LT(col, cam.width);
    const int inside = g4.at<uint8_t>(row, col + 3), outside = g4.at<uint8_t>(row, col - 3);
    for (int c = col - 1; c <= col; ++c) {
      const int v = g4.at<uint8_t>(row, c);
      if (v > outside + 5 && v < inside - 5) ++edge_intermediate;
    }
  }
  EXPECT_GT(edge_intermediate, 60);
}

TEST(RendererTest, NoiseAndBlurAreSeededAndSized) {
  const Camera cam = DefaultRig()[0];
  const Scene scene = BallScene(SceneStyle::kRealistic);
  RenderOptions clean, noisy;
  noisy.noise_sigma = 2.0;
  noisy.seed = 42;
  const cv::Mat a = RenderBGR(cam, scene, noisy);
  EXPECT_EQ(cv::norm(a, RenderBGR(cam, scene, noisy), cv::NORM_INF), 0) << "same seed";
  RenderOptions other = noisy;
  other.seed = 43;
  EXPECT_GT(cv::norm(a, RenderBGR(cam, scene, other), cv::NORM_INF), 0) << "other seed";
  cv::Mat diff;
  cv::Mat(a).convertTo(diff, CV_32F);
  cv::Mat c;
  RenderBGR(cam, scene, clean).convertTo(c, CV_32F);
  diff -= c;
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff(cv::Rect(0, 0, 300, 200)), mean, stddev);  // flat belt, no clipping
  EXPECT_NEAR(stddev[0], 2.0, 0.25);                             // includes the 8-bit rounding
  EXPECT_NEAR(mean[0], 0, 0.1);
  RenderOptions blurred;
  blurred.blur_sigma = 3;
  cv::Mat sharp_g, blur_g;
  cv::cvtColor(RenderBGR(cam, BallScene(SceneStyle::kSimple), clean), sharp_g, cv::COLOR_BGR2GRAY);
  cv::cvtColor(RenderBGR(cam, BallScene(SceneStyle::kSimple), blurred), blur_g, cv::COLOR_BGR2GRAY);
  cv::Mat gx1, gx2;
  cv::Sobel(sharp_g, gx1, CV_32F, 1, 0);
  cv::Sobel(blur_g, gx2, CV_32F, 1, 0);
  double m1, m2;
  cv::minMaxLoc(cv::abs(gx1), nullptr, &m1);
  cv::minMaxLoc(cv::abs(gx2), nullptr, &m2);
  EXPECT_LT(m2, 0.5 * m1) << "blur softens the silhouette edge";
}

TEST(RendererTest, MultipleObjectsAndOcclusion) {
  const Camera cam = DefaultRig()[1];  // east, looking west
  Scene scene;
  scene.style = SceneStyle::kSimple;
  // A small ball in front of (east of) a large one.
  scene.Add(MakeSphere(cv::Vec3d(80, -50, 30), 30), cv::Vec3d(0.8, 0.1, 0.1));   // blue
  scene.Add(MakeSphere(cv::Vec3d(140, -50, 12), 12), cv::Vec3d(0.1, 0.8, 0.1));  // green
  const cv::Mat img = RenderBGR(cam, scene);
  cv::Point2d px;
  ASSERT_TRUE(cam.ImgFromWorld(cv::Vec3d(140, -50, 12), &px));
  const cv::Vec3b front = img.at<cv::Vec3b>(Camera::PixelOf(px));
  EXPECT_GT(front[1], front[0]) << "the nearer (green) ball occludes the blue one";
  Scene a, b;
  a.Add(scene.objects[0]);
  b.Add(scene.objects[1]);
  cv::Mat either;
  cv::bitwise_or(RenderMask(cam, a), RenderMask(cam, b), either);
  EXPECT_EQ(cv::norm(either, RenderMask(cam, scene), cv::NORM_INF), 0);
}

// A scene of shapes moved by MovedTo renders exactly as the scene built at
// the new places (mcvscenesrc builds its objects once and moves them every
// frame): every pixel of the realistic image (shadows, shading normals,
// supersampling, noise) and of the mask, in a distorted quarter-size view.
TEST(RendererTest, MovedScenesRenderAsScenesBuiltThere) {
  Camera cam = DefaultRig()[1];
  cam.width /= 4;
  cam.height /= 4;
  cam.K = cv::Matx33d(cam.K(0, 0) / 4, 0, (cam.K(0, 2) + 0.5) / 4 - 0.5, 0, cam.K(1, 1) / 4,
                      (cam.K(1, 2) + 0.5) / 4 - 0.5, 0, 0, 1);
  cam.distortion = {-0.05, 0.01, 0.001, -0.0005, 0};
  const Pose turn = Pose::FromYawRollPitch(35, 0, 10, cv::Vec3d(0, 0, 0));
  const TriangleMesh potato = MakeBumpyMesh(25, 0.25, 4, 3);
  const cv::Vec3d axes(30, 20, 16);
  auto posed = [&](double dx, double y, double z) {
    Pose p = turn;
    p.t = cv::Vec3d(20 + dx, y, z);
    return p;
  };
  const std::shared_ptr<const Shape> mesh = MakeMesh(posed(0, -30, 20), potato);
  const std::shared_ptr<const Shape> quadric = MakeSuperquadric(posed(0, -70, 16), axes, 0.5, 0.8);
  const std::shared_ptr<const Shape> ball = MakeSphere(cv::Vec3d(20, -50, 25), 25);
  RenderOptions options;
  options.supersample = 2;
  options.noise_sigma = 1.5;
  for (double travel : {0.0, 12.0, 12.0 * 7 + 1.0 / 3.0}) {
    Scene moved, built;
    moved.style = built.style = SceneStyle::kRealistic;
    moved.Add(mesh->MovedTo(posed(travel, -30, 20).t));
    built.Add(MakeMesh(posed(travel, -30, 20), potato));
    moved.Add(quadric->MovedTo(posed(travel - 110, -70, 16).t));
    built.Add(MakeSuperquadric(posed(travel - 110, -70, 16), axes, 0.5, 0.8));
    moved.Add(ball->MovedTo(cv::Vec3d(20 + travel + 90, -50, 25)));
    built.Add(MakeSphere(cv::Vec3d(20 + travel + 90, -50, 25), 25));
    const cv::Mat a = RenderBGR(cam, moved, options), b = RenderBGR(cam, built, options);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << "travel " << travel;
    const cv::Mat ma = RenderMask(cam, moved), mb = RenderMask(cam, built);
    EXPECT_EQ(cv::norm(ma, mb, cv::NORM_INF), 0) << "travel " << travel;
    EXPECT_GT(cv::countNonZero(mb), 2000) << "travel " << travel << ": the objects are in view";
  }
}

TEST(RendererTest, Timings) {
  // Not a benchmark: prints the times and guards against gross regressions
  // (a broken BVH makes the mesh render take minutes).
  const Camera cam = DefaultRig()[1];
  const Scene ball = BallScene(SceneStyle::kRealistic);
  auto t0 = std::chrono::steady_clock::now();
  RenderMask(cam, ball);
  const double mask_ms = Millis(t0);
  t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  RenderBGR(cam, ball);
  const double ss1_ms = Millis(t0);
  const double ss1_cpu_ms = 1000.0 * (std::clock() - cpu0) / CLOCKS_PER_SEC;
  RenderOptions ss2;
  ss2.supersample = 2;
  t0 = std::chrono::steady_clock::now();
  RenderBGR(cam, ball, ss2);
  const double ss2_ms = Millis(t0);
  Scene mesh_scene;
  mesh_scene.style = SceneStyle::kRealistic;
  const TriangleMesh dumbbell = MakeDumbbellMesh(45, 22, 10, 160, 160);
  mesh_scene.Add(MakeMesh(
      Pose::FromYawRollPitch(25, 0, 0, DefaultRigCentre() + cv::Vec3d(0, 0, 22)), dumbbell));
  t0 = std::chrono::steady_clock::now();
  RenderBGR(cam, mesh_scene);
  const double mesh_ms = Millis(t0);
  std::printf(
      "1280x720 sphere: mask %.0f ms, realistic ss=1 %.0f ms (%.0f ms CPU), ss=2 %.0f ms; "
      "%zu-triangle mesh realistic ss=1 %.0f ms\n",
      mask_ms, ss1_ms, ss1_cpu_ms, ss2_ms, dumbbell.triangles.size(), mesh_ms);
  EXPECT_LT(ss1_ms, 5000);
  EXPECT_LT(mesh_ms, 20000);
}

}  // namespace
}  // namespace mcv
