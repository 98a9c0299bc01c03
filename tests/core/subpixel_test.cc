// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Sub-pixel silhouettes (core/subpixel.h): the finer-grid camera keeps the
// pixel-centre convention, the fine hard mask is the soft mask's bilinear
// interpolation at one half, and on a sphere seen by the paper's rig the
// visual hull through soft (coverage) masks is closer to the exact hull than
// the hull through the usual pixel-centre masks. Known answer: the exact
// hull, the intersection of the five silhouette cones of the sphere (a
// point is inside a view when the ray from the camera centre through it
// hits the sphere), counted on the same points, so the differences are
// paired and their standard errors come from the points where the two
// verdicts differ.
#include "core/subpixel.h"

#include "inside_all.h"
#include "test_rig.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace mcv {
namespace {

using test::InsideAll;

TEST(FinerGridCamera, KeepsPixelCentresAtIntegers) {
  Camera cam = test::LookAt(cv::Vec3d(300, -40, 250), cv::Vec3d(80, -50, 20), 950, 640, 480,
                            {-0.12, 0.05, 0.001, -0.002, 0.0});
  cam.K(0, 1) = 0.7;  // a skewed camera, too
  for (int f : {1, 2, 4, 7}) {
    const Camera fine = FinerGridCamera(cam, f);
    EXPECT_EQ(fine.width, f * 640);
    EXPECT_EQ(fine.height, f * 480);
    EXPECT_EQ(fine.distortion, cam.distortion);
    std::mt19937_64 rng(f);
    std::uniform_real_distribution<double> d(-30, 30);
    for (int i = 0; i < 200; ++i) {
      const cv::Vec3d x(80 + d(rng), -50 + d(rng), 30 + d(rng));
      cv::Point2d p, q;
      ASSERT_TRUE(cam.ImgFromWorld(x, &p));
      ASSERT_TRUE(fine.ImgFromWorld(x, &q));
      EXPECT_NEAR(q.x, f * (p.x + 0.5) - 0.5, 1e-9 * f * 1000);
      EXPECT_NEAR(q.y, f * (p.y + 0.5) - 0.5, 1e-9 * f * 1000);
    }
  }
  EXPECT_THROW(FinerGridCamera(cam, 0), std::invalid_argument);
}

// Bilinear interpolation of a CV_8UC1 image at (u, v), pixel centres at
// integers, the outermost pixels replicated beyond them.
double Bilinear(const cv::Mat& m, double u, double v) {
  u = std::clamp(u, 0.0, m.cols - 1.0);
  v = std::clamp(v, 0.0, m.rows - 1.0);
  const int c = std::min(static_cast<int>(u), m.cols - 2),
            r = std::min(static_cast<int>(v), m.rows - 2);
  const double a = u - c, b = v - r;
  return (1 - a) * (1 - b) * m.at<uint8_t>(r, c) + a * (1 - b) * m.at<uint8_t>(r, c + 1) +
         (1 - a) * b * m.at<uint8_t>(r + 1, c) + a * b * m.at<uint8_t>(r + 1, c + 1);
}

TEST(SubpixelView, IsTheSoftMaskInterpolatedAtOneHalf) {
  // A random soft mask with a blob of partial coverage, and one pixel of the
  // top row so the image border's replication is exercised.
  Camera cam = test::LookAt(cv::Vec3d(0, 0, 300), cv::Vec3d(0, 0, 0), 300, 64, 48);
  cv::Mat soft = cv::Mat::zeros(48, 64, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(soft(cv::Rect(20, 10, 20, 15)), cv::RNG::UNIFORM, 0, 256);
  soft.at<uint8_t>(0, 5) = 200;
  const int f = 5;
  const View fine = SubpixelView(View{cam, soft}, f);
  ASSERT_EQ(fine.mask.size(), cv::Size(64 * f, 48 * f));
  int inside = 0;
  for (int r = 0; r < fine.mask.rows; ++r) {
    for (int c = 0; c < fine.mask.cols; ++c) {
      const double value = Bilinear(soft, (c + 0.5) / f - 0.5, (r + 0.5) / f - 0.5);
      if (std::abs(value - 128) < 1e-3) continue;  // float rounding at the level itself
      ASSERT_EQ(fine.mask.at<uint8_t>(r, c) != 0, value >= 128) << c << "," << r << " " << value;
      inside += value >= 128;
    }
  }
  EXPECT_GT(inside, 100);
  // A hard mask keeps its pixels: every fine pixel centre inside a coarse
  // pixel is inside exactly when that pixel is, except at convex corners,
  // which the interpolation rounds: at f = 4 the fine pixel nearest the
  // corner has (1 - 3/8)^2 < 1/2 and is outside, one per corner.
  cv::Mat hard = cv::Mat::zeros(48, 64, CV_8UC1);
  cv::rectangle(hard, cv::Rect(10, 12, 30, 20), 255, cv::FILLED);
  const View hard_fine = SubpixelView(View{cam, hard}, 4);
  cv::Mat nearest;
  cv::resize(hard, nearest, hard_fine.mask.size(), 0, 0, cv::INTER_NEAREST);
  EXPECT_EQ(cv::countNonZero(nearest != hard_fine.mask), 4);

  EXPECT_THROW(SubpixelView(View{cam, soft}, 0), std::invalid_argument);
  EXPECT_THROW(SubpixelView(View{cam, soft}, 17), std::invalid_argument);
  EXPECT_THROW(SubpixelView(View{cam, cv::Mat::zeros(47, 64, CV_8UC1)}, 2), std::invalid_argument);
  EXPECT_THROW(SubpixelView(View{cam, cv::Mat::zeros(48, 64, CV_16UC1)}, 2), std::invalid_argument);
}

// Coverage (0..255) of each pixel by the sphere's silhouette: the mean of
// the exact mask over s x s sub-pixel centres, rendered only in a window
// around the pixel-centre silhouette (a camera whose principal point is
// shifted to the window's corner).
cv::Mat CoverageMask(const Camera& cam, const cv::Mat& hard, const test::Ellipsoid& shape, int s) {
  cv::Rect roi = cv::boundingRect(hard);
  roi -= cv::Point(3, 3);
  roi += cv::Size(6, 6);
  roi &= cv::Rect(0, 0, cam.width, cam.height);
  Camera window = FinerGridCamera(cam, s);
  window.K(0, 2) -= s * roi.x;
  window.K(1, 2) -= s * roi.y;
  window.width = s * roi.width;
  window.height = s * roi.height;
  const cv::Mat fine = test::ExactMask(window, shape);
  cv::Mat coverage = cv::Mat::zeros(cam.height, cam.width, CV_8UC1);
  cv::resize(fine, coverage(roi), roi.size(), 0, 0, cv::INTER_AREA);
  return coverage;
}

// At factor 1 the view is the soft mask thresholded at one half (>= 128),
// whole-frame cv::threshold's answer, though only the rectangle of its
// non-zero pixels is thresholded: blobs, pixels on the border, all zeros.
TEST(SubpixelView, FactorOneIsTheThresholdOfTheWholeMask) {
  Camera cam = test::LookAt(cv::Vec3d(0, 0, 300), cv::Vec3d(0, 0, 0), 300, 64, 48);
  cv::RNG rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat soft = cv::Mat::zeros(48, 64, CV_8UC1);
    if (trial > 0) {
      const int x = rng.uniform(0, 50), y = rng.uniform(0, 40);
      rng.fill(soft(cv::Rect(x, y, rng.uniform(1, 64 - x), rng.uniform(1, 48 - y))),
               cv::RNG::UNIFORM, 0, 256);
    }
    if (trial % 3 == 1) soft.at<uint8_t>(47, rng.uniform(0, 64)) = 128;
    if (trial % 3 == 2) soft.at<uint8_t>(rng.uniform(0, 48), 0) = 127;
    cv::Mat expected;
    cv::threshold(soft, expected, 127, 255, cv::THRESH_BINARY);
    const View hard = SubpixelView(View{cam, soft}, 1);
    ASSERT_EQ(hard.mask.size(), soft.size());
    ASSERT_EQ(hard.mask.type(), CV_8UC1);
    EXPECT_EQ(cv::countNonZero(hard.mask != expected), 0) << "trial " << trial;
  }
}

TEST(SubpixelView, SoftMasksLocateTheSphereHullBetterThanPixelCentres) {
  const std::vector<Camera> rig = test::PaperRig();
  const test::Ellipsoid ball = test::PaperBall();
  constexpr int kSupersample = 8;  // coverage in steps of 1/64
  constexpr int kFactor = 4;
  std::vector<View> hard = test::ExactViews(rig, ball), soft;
  for (const View& v : hard)
    soft.push_back(
        SubpixelView(View{v.camera, CoverageMask(v.camera, v.mask, ball, kSupersample)}, kFactor));

  // The exact hull: inside every silhouette cone (and inside the image).
  auto exact = [&](const cv::Vec3d& x) {
    for (const Camera& cam : rig) {
      cv::Point2d px;
      if (!cam.ImgFromWorld(x, &px) || px.x < -0.5 || px.y < -0.5 || px.x >= cam.width - 0.5 ||
          px.y >= cam.height - 0.5)
        return false;
      const cv::Vec3d c = cam.Centre();
      if (!ball.Hits(Ray{c, (x - c) / cv::norm(x - c)})) return false;
    }
    return true;
  };

  // Pseudo-random points in a box holding the hull; paired counts.
  const double r = ball.semi_axes[0];
  const cv::Vec3d lo = ball.centre - cv::Vec3d(1.5 * r, 1.5 * r, 1.5 * r);
  const double side = 3 * r, box = side * side * side;
  constexpr int kPoints = 500000;
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  long exact_hits = 0, hard_minus = 0, soft_minus = 0, hard_discord = 0, soft_discord = 0;
  for (int i = 0; i < kPoints; ++i) {
    const cv::Vec3d x = lo + side * cv::Vec3d(u(rng), u(rng), u(rng));
    const int e = exact(x), h = InsideAll(hard, x), s = InsideAll(soft, x);
    exact_hits += e;
    hard_minus += h - e;
    soft_minus += s - e;
    hard_discord += h != e;
    soft_discord += s != e;
  }
  const double scale = box / kPoints;
  const double v_exact = exact_hits * scale;
  const double e_hard = hard_minus * scale, e_soft = soft_minus * scale;
  // Standard errors of the paired differences (variance of h - e per point
  // is at most the discordant fraction).
  const double se_hard = std::sqrt(static_cast<double>(hard_discord)) * scale;
  const double se_soft = std::sqrt(static_cast<double>(soft_discord)) * scale;
  std::printf(
      "exact hull %.1f mm^3; pixel-centre masks %+.1f (SE %.1f, %+.3f %%), soft masks x%d "
      "%+.1f (SE %.1f, %+.3f %%)\n",
      v_exact, e_hard, se_hard, 100 * e_hard / v_exact, kFactor, e_soft, se_soft,
      100 * e_soft / v_exact);
  // Fewer points disagree with the exact hull through the soft masks (the
  // boundary is located to a fraction of a pixel), by more than the binomial
  // spread of the discordance counts.
  EXPECT_LT(soft_discord + 3 * std::sqrt(static_cast<double>(hard_discord)), hard_discord);
  // And the volume itself is closer: |e_soft| below |e_hard| by 3 SE of the
  // difference, or both within 3 SE of zero.
  const double se_diff = std::hypot(se_hard, se_soft);
  EXPECT_LT(std::abs(e_soft), std::max(std::abs(e_hard) - 3 * se_diff, 3 * se_soft));
}

}  // namespace
}  // namespace mcv
