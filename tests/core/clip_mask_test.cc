// ClipMaskToBox (core/objects.h), which draws the box's image only over the
// rectangle it can reach, against the same construction over the whole
// frame: random boxes around, inside, across the edge of and beyond the
// paper ball's silhouettes, with and without growth.
#include "core/objects.h"
#include "test_rig.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>

namespace mcv {
namespace {

// The whole-frame construction: the convex hull of the box edges' images
// filled in a frame-sized region, grown, and'ed with the mask.
cv::Mat ClipWholeFrame(const cv::Mat& mask, const Camera& camera, const Box& box, int grow_px) {
  if (box.Empty()) return cv::Mat::zeros(mask.size(), CV_8UC1);
  constexpr int kSteps = 16;
  std::vector<cv::Point> image;
  const double xs[2] = {box.x_l, box.x_u}, ys[2] = {box.y_l, box.y_u}, zs[2] = {box.z_l, box.z_u};
  for (int axis = 0; axis < 3; ++axis)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int k = 0; k <= kSteps; ++k) {
          const double t = double(k) / kSteps;
          cv::Vec3d p;
          if (axis == 0) p = {xs[0] + t * (xs[1] - xs[0]), ys[a], zs[b]};
          if (axis == 1) p = {xs[a], ys[0] + t * (ys[1] - ys[0]), zs[b]};
          if (axis == 2) p = {xs[a], ys[b], zs[0] + t * (zs[1] - zs[0])};
          cv::Point2d px;
          if (!camera.ImgFromWorld(p, &px)) return mask.clone();
          image.emplace_back(cvRound(std::clamp(px.x, -1e6, 1e6)),
                             cvRound(std::clamp(px.y, -1e6, 1e6)));
        }
  std::vector<cv::Point> hull;
  cv::convexHull(image, hull);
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
    Box box;
    const double cx = ball.centre[0] + centre(rng), cy = ball.centre[1] + centre(rng);
    const double hx = half(rng), hy = half(rng);
    box.x_l = cx - hx;
    box.x_u = cx + hx;
    box.y_l = cy - hy;
    box.y_u = cy + hy;
    box.z_l = 0;
    box.z_u = up(rng);
    const int grow = trial % 4;  // 0 .. 3 px
    for (size_t v = 0; v < views.size(); ++v) {
      // A mask that covers the whole frame too, so the clip's own shape shows.
      const cv::Mat& mask = trial % 2 ? views[v].mask : cv::Mat(views[v].mask.size(), CV_8UC1,
                                                                 cv::Scalar(255));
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
