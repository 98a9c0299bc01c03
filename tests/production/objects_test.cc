// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Several objects in view at once: each measured on its own must agree with
// the same object measured alone, within their standard errors (the union's
// phantom regions must not leak into either object's volume).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/measure.h"
#include "core/objects.h"
#include "render/renderer.h"
#include "render/shapes.h"
#include "production_params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace mcv {
namespace {

std::vector<View> Views(const std::vector<Camera>& rig,
                        const std::vector<std::shared_ptr<const Shape>>& shapes) {
  Scene scene;
  scene.objects = shapes;
  std::vector<View> views;
  for (const Camera& cam : rig) views.push_back({cam, RenderMask(cam, scene)});
  return views;
}

struct Layout {
  const char* name;
  cv::Vec3d offset_a, offset_b;  // from the rig centre, mm
  double radius_a, radius_b;
  bool overlap;  // some view sees one partly behind the other
};

class TwoObjects : public ::testing::TestWithParam<Layout> {};

// Where no view sees the two silhouettes overlap, the union's phantom regions
// (where one object's cone in one view crosses the other's in another) are
// cut away by each object's box and must not leak: together = alone within
// the standard errors. Where a view sees one object partly behind the other,
// the merged silhouette cannot say which pixels are whose; the object's hull
// can then only grow (its own silhouette is inside the merged one and inside
// its box's image), never shrink: together >= alone.
TEST_P(TwoObjects, EachMeasuresAsIfAlone) {
  const Layout& l = GetParam();
  const std::vector<Camera> rig = DefaultRig();
  const cv::Vec3d c = DefaultRigCentre();
  const std::vector<std::shared_ptr<const Shape>> shapes = {
      MakeSphere(c + l.offset_a + cv::Vec3d(0, 0, l.radius_a), l.radius_a),
      MakeSphere(c + l.offset_b + cv::Vec3d(0, 0, l.radius_b), l.radius_b)};

  const std::vector<View> both = Views(rig, shapes);
  const std::vector<View> alone[2] = {Views(rig, {shapes[0]}), Views(rig, {shapes[1]})};
  int overlapping_views = 0;
  for (size_t v = 0; v < rig.size(); ++v) {
    cv::Mat common;
    cv::bitwise_and(alone[0][v].mask, alone[1][v].mask, common);
    overlapping_views += cv::countNonZero(common) > 0;
  }
  EXPECT_EQ(overlapping_views > 0, l.overlap) << l.name << ": the layout is not as described";

  const int top = FindTopView(both);
  const std::vector<ObjectViews> objects = SeparateObjects(both, top);
  ASSERT_EQ(objects.size(), 2u) << l.name;
  EXPECT_GE(objects[0].footprint_mm.x, objects[1].footprint_mm.x);  // furthest along first

  for (const ObjectViews& obj : objects) {
    ASSERT_TRUE(obj.bounded) << obj.note;
    // Which ball: the one whose centre is nearest the footprint (the top
    // view sees the ball's outline in perspective, so the footprint lies
    // a few mm outward of the centre, away from the camera's nadir).
    int k = -1;
    double best = 1e9;
    for (int i = 0; i < 2; ++i) {
      const Aabb bb = shapes[i]->Bounds();
      const cv::Vec3d centre = 0.5 * (bb.lo + bb.hi);
      const double d = std::hypot(obj.footprint_mm.x - centre[0], obj.footprint_mm.y - centre[1]);
      if (d < best) {
        best = d;
        k = i;
      }
    }
    EXPECT_LT(best, 0.2 * shapes[k]->Bounds().hi[2]) << l.name;
    // Every view where the neighbour's silhouette has pixels in this
    // object's mask is named shared (the detector may name more: it sees
    // only the merged masks, so it names a view where the object's mask
    // lies partly inside the neighbour's box image too).
    for (size_t v = 0; v < rig.size(); ++v) {
      cv::Mat common;
      cv::bitwise_and(obj.views[v].mask, alone[1 - k][v].mask, common);
      if (cv::countNonZero(common) > 0)
        EXPECT_NE(std::find(obj.shared_views.begin(), obj.shared_views.end(), int(v)),
                  obj.shared_views.end())
            << l.name << " ball " << k << ": view " << v << " holds the neighbour";
    }
    if (l.overlap) EXPECT_FALSE(obj.shared_views.empty()) << l.name << " ball " << k;
    const MeasurementRecord together = Measure(obj.views, {}, Params(10 + k));
    const MeasurementRecord solo = Measure(alone[k], {}, Params(20 + k));
    const double se = std::hypot(together.estimate.stderr_mm3, solo.estimate.stderr_mm3);
    const double excess = together.estimate.volume_mm3 - solo.estimate.volume_mm3;
    if (!l.overlap) {
      EXPECT_NEAR(excess, 0.0, 3 * se)
          << l.name << " ball " << k << ": with its neighbour " << together.estimate.volume_mm3
          << " +- " << together.estimate.stderr_mm3 << " mm^3, alone " << solo.estimate.volume_mm3
          << " +- " << solo.estimate.stderr_mm3;
    } else {
      EXPECT_GT(excess, -3 * se) << l.name << " ball " << k;
      std::printf("%s, ball %d: with its neighbour %+.2f %% of its volume alone (+- %.2f %%)\n",
                  l.name, k, 100 * excess / solo.estimate.volume_mm3,
                  100 * se / solo.estimate.volume_mm3);
    }
    // Its box holds the ball (to the half pixel the masks sample at, about
    // 0.4 mm here) and not the neighbour's centre.
    const Aabb bb = shapes[k]->Bounds();
    const cv::Vec3d half_pixel(0.5, 0.5, 0.5);
    EXPECT_TRUE(obj.box.Contains(bb.lo + half_pixel + cv::Vec3d(0, 0, 0)));
    EXPECT_TRUE(obj.box.Contains(bb.hi - half_pixel));
    const Aabb other = shapes[1 - k]->Bounds();
    EXPECT_FALSE(obj.box.Contains(0.5 * (other.lo + other.hi)));
    // The visual hull is larger than the ball.
    EXPECT_GT(together.estimate.volume_mm3 - 3 * together.estimate.stderr_mm3,
              shapes[k]->VolumeMm3());
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, TwoObjects,
                         ::testing::Values(
                             // In line along the belt, 30 mm apart: the east and west cameras see
                             // one behind the other.
                             Layout{"along the belt", {-45, 0, 0}, {45, 0, 0}, 30, 30, true},
                             // Across the belt: the north and south cameras see them overlap.
                             Layout{"across the belt", {0, -42, 0}, {0, 40, 0}, 30, 28, true},
                             // Diagonal, different sizes: apart in every view.
                             Layout{"diagonal", {-40, -35, 0}, {42, 38, 0}, 33, 24, false},
                             Layout{"diagonal close", {-35, -30, 0}, {35, 30, 0}, 30, 30, false}),
                         [](const ::testing::TestParamInfo<Layout>& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (ch == ' ') ch = '_';
                           return n;
                         });

TEST(SeparateObjects, EmptyBeltHasNoObjectsAndNoiseIsNotAnObject) {
  const std::vector<Camera> rig = DefaultRig();
  std::vector<View> views;
  for (const Camera& cam : rig)
    views.push_back({cam, cv::Mat::zeros(cam.height, cam.width, CV_8UC1)});
  const int top = FindTopView(views);
  EXPECT_TRUE(SeparateObjects(views, top).empty());
  // A speck of 5x5 px in the top view is below min_area_px.
  cv::rectangle(views[top].mask, cv::Rect(100, 100, 5, 5), cv::Scalar(255), cv::FILLED);
  EXPECT_TRUE(SeparateObjects(views, top).empty());
}

TEST(SeparateObjects, AnObjectCutByTheBorderIsNotClear) {
  const std::vector<Camera> rig = DefaultRig();
  const cv::Vec3d c = DefaultRigCentre();
  // Far along the belt: inside the top view, partly out of some side views.
  std::shared_ptr<const Shape> ball = MakeSphere(c + cv::Vec3d(190, 0, 30), 30);
  std::shared_ptr<const Shape> centred = MakeSphere(c + cv::Vec3d(0, 0, 30), 30);
  const std::vector<View> views = Views(rig, {ball});
  const std::vector<ObjectViews> objects = SeparateObjects(views, FindTopView(views));
  ASSERT_EQ(objects.size(), 1u);
  bool cut = false;
  for (const View& v : views) cut = cut || TouchesBorder(v.mask);
  ASSERT_TRUE(cut) << "the layout should put the ball over some image border";
  EXPECT_FALSE(objects[0].clear_of_border);
  const std::vector<View> centred_views = Views(rig, {centred});
  const std::vector<ObjectViews> one = SeparateObjects(centred_views, FindTopView(centred_views));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_TRUE(one[0].clear_of_border);
}

}  // namespace
}  // namespace mcv
