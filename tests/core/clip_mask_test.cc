// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// BoxImageHull (core/objects.h) against the box's image worked out by hand
// for a camera looking straight down; and ClipMaskToBox, which draws that
// image only over the rectangle it can reach, against the same hull drawn
// over the whole frame: random boxes around, inside, across the edge of and
// beyond the paper ball's silhouettes, with and without growth.
#include "core/objects.h"
#include "test_rig.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>

namespace mcv {
namespace {

std::vector<cv::Point> Sorted(std::vector<cv::Point> points) {
  std::sort(points.begin(), points.end(), [](const cv::Point& a, const cv::Point& b) {
    return a.x != b.x ? a.x < b.x : a.y < b.y;
  });
  return points;
}

// A pinhole 1000 mm above the origin looking straight down (fx = fy =
// 1000, principal point (640, 360), image x along world +x, image y along
// world -y): (x, y, z) lands at (640 + 1000 x / (1000 - z),
// 360 - 1000 y / (1000 - z)), exactly in doubles for these boxes.
Camera DownCamera() {
  Camera camera;
  camera.width = 1280;
  camera.height = 720;
  camera.K = cv::Matx33d(1000, 0, 640, 0, 1000, 360, 0, 0, 1);
  camera.R = cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  camera.t = cv::Vec3d(0, 0, 1000);
  return camera;
}

// A box's image under DownCamera is the rectangle of its top face (the
// nearer one, drawn larger); the other edges' images lie inside it.
TEST(BoxImageHull, ABoxUnderAPinholeLooksDownOnItsTopFace) {
  const Camera camera = DownCamera();
  const Box flat{-100, 100, -50, 50, 0, 0};
  std::vector<cv::Point> hull;
  ASSERT_TRUE(BoxImageHull(camera, flat, &hull));
  // 100 mm at 1000 mm is 100 px: the corners are exact, the edge points
  // between them on the rectangle's sides.
  EXPECT_EQ(Sorted(hull), Sorted({{540, 310}, {740, 310}, {740, 410}, {540, 410}}));
  // A box 100 mm high: its top face at 900 mm, scaled by 10 / 9.
  // x: 640 -+ 111.1 = 528.9, 751.1; y: 360 -+ 55.6 = 304.4, 415.6.
  const Box tall{-100, 100, -50, 50, 0, 100};
  ASSERT_TRUE(BoxImageHull(camera, tall, &hull));
  EXPECT_EQ(Sorted(hull), Sorted({{529, 304}, {751, 304}, {751, 416}, {529, 416}}));
}

TEST(BoxImageHull, ABoxReachingBehindTheCameraHasNoBoundedImage) {
  const Camera camera = DownCamera();
  std::vector<cv::Point> hull = {{1, 2}};
  EXPECT_FALSE(BoxImageHull(camera, Box{-10, 10, -10, 10, 0, 1200}, &hull));
  EXPECT_EQ(hull, std::vector<cv::Point>({{1, 2}}));  // unchanged
  // And ClipMaskToBox then keeps the whole mask.
  const cv::Mat mask(720, 1280, CV_8UC1, cv::Scalar(255));
  EXPECT_EQ(cv::countNonZero(ClipMaskToBox(mask, camera, Box{-10, 10, -10, 10, 0, 1200}, 0)),
            720 * 1280);
}

// The whole-frame construction: the box's image (BoxImageHull) filled in a
// frame-sized region, grown, and'ed with the mask.
cv::Mat ClipWholeFrame(const cv::Mat& mask, const Camera& camera, const Box& box, int grow_px) {
  if (box.Empty()) return cv::Mat::zeros(mask.size(), CV_8UC1);
  std::vector<cv::Point> hull;
  if (!BoxImageHull(camera, box, &hull)) return mask.clone();
  cv::Mat region = cv::Mat::zeros(mask.size(), CV_8UC1);
  cv::fillConvexPoly(region, hull, cv::Scalar(255));
  if (grow_px > 0)
    cv::dilate(region, region,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * grow_px + 1, 2 * grow_px + 1}));
  cv::Mat clipped;
  cv::bitwise_and(mask, region, clipped);
  return clipped;
}

TEST(ClipMaskToBox, SameAsOverTheWholeFrame) {
  const test::Ellipsoid ball = test::PaperBall();
  const std::vector<View> views = test::ExactViews(test::PaperRig(), ball);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> centre(-250, 250), half(0.5, 150), up(0, 200);
  int kept = 0, partial = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const double cx = ball.centre[0] + centre(rng), cy = ball.centre[1] + centre(rng);
    const double hx = half(rng), hy = half(rng);
    const Box box{cx - hx, cx + hx, cy - hy, cy + hy, 0, up(rng)};
    const int grow = trial % 4;  // 0 .. 3 px
    for (size_t v = 0; v < views.size(); ++v) {
      // A mask that covers the whole frame too, so the clip's own shape shows.
      const cv::Mat& mask = trial % 2 ? views[v].mask
                                      : cv::Mat(views[v].mask.size(), CV_8UC1, cv::Scalar(255));
      const cv::Mat fast = ClipMaskToBox(mask, views[v].camera, box, grow);
      const cv::Mat whole = ClipWholeFrame(mask, views[v].camera, box, grow);
      ASSERT_EQ(fast.size(), whole.size());
      ASSERT_EQ(fast.type(), whole.type());
      ASSERT_EQ(cv::countNonZero(fast != whole), 0) << "trial " << trial << ", view " << v;
      const int n = cv::countNonZero(whole);
      kept += n > 0;
      partial += n > 0 && n < mask.rows * mask.cols && cv::countNonZero(mask) > n;
    }
  }
  // The trials saw clips that keep something and clips that cut.
  EXPECT_GT(kept, 100);
  EXPECT_GT(partial, 100);
}

}  // namespace
}  // namespace mcv
