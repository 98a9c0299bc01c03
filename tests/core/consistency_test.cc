// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The view-agreement check (core/consistency.h) against exact silhouettes:
// never a disagreement on a correct rig, whatever the shape, its place on
// the belt, the image size or the lens; always one when cameras are
// swapped or moved.
#include "core/bounds.h"
#include "core/consistency.h"
#include "core/measure.h"
#include "test_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace mcv {
namespace {

std::vector<Camera> HalfSize(std::vector<Camera> rig) {
  for (Camera& c : rig) {
    // 640x480: a quarter of the pixels, a 4:3 crop of the centre.
    c.K(0, 0) *= 0.5;
    c.K(1, 1) *= 0.5;
    c.width = 640;
    c.height = 480;
    c.K(0, 2) = 319.5;
    c.K(1, 2) = 239.5;
  }
  return rig;
}

// Shapes across the belt: balls of several sizes and places, ellipsoids
// lying every way.
std::vector<test::Ellipsoid> Shapes() {
  std::vector<test::Ellipsoid> shapes;
  for (double r : {12.0, 25.0, 36.8})
    for (const cv::Vec2d& xy : {cv::Vec2d(80, -50), cv::Vec2d(60, -30), cv::Vec2d(100, -70)})
      shapes.push_back(test::Ellipsoid::Sphere({xy[0], xy[1], r}, r));
  shapes.push_back(test::TiltedEllipsoid());
  for (double yaw : {0.0, 0.7, 1.6}) {
    test::Ellipsoid e;
    e.semi_axes = {50, 18, 15};  // a long, thin object (a carrot)
    e.Q = cv::Matx33d(std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1);
    e.centre = {80, -50, 15};
    shapes.push_back(e);
  }
  return shapes;
}

int DisagreeingViews(const std::vector<View>& views, const std::vector<ViewAgreement>& a,
                     const ConsistencyParams& p, double* worst = nullptr) {
  int n = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    n += Disagrees(a[i], p);
    if (worst) *worst = std::max(*worst, a[i].missed_fraction());
  }
  return n;
}

TEST(ViewAgreement, CorrectRigsNeverDisagree) {
  const ConsistencyParams p;
  int tested = 0;
  double worst = 0;
  for (const std::vector<Camera>& rig : {test::PaperRig(), HalfSize(test::PaperRig()),
                                         test::PaperRig({-0.2, 0.05, 0.001, -0.002, 0.003})}) {
    for (const test::Ellipsoid& shape : Shapes()) {
      const std::vector<View> views = test::ExactViews(rig, shape);
      const Box box = TightBox(views);
      const std::vector<ViewAgreement> a = CheckViewAgreement(views, box, p);
      for (const ViewAgreement& v : a) EXPECT_GT(v.tested, 0);
      EXPECT_EQ(DisagreeingViews(views, a, p, &worst), 0);
      ++tested;
    }
  }
  // On exact silhouettes every tested ray meets the others' hull.
  EXPECT_EQ(worst, 0.0) << "over " << tested << " scenes";
}

TEST(ViewAgreement, SwappedCamerasDisagree) {
  const std::vector<Camera> rig = test::PaperRig();
  const ConsistencyParams p;
  const test::Ellipsoid shape = test::TiltedEllipsoid();
  std::vector<View> views = test::ExactViews(rig, shape);
  // The top camera's silhouette on an east camera's pad, and back.
  std::swap(views[0].mask, views[1].mask);
  const Box box = TightBox(views);
  const std::vector<ViewAgreement> a = CheckViewAgreement(views, box, p);
  EXPECT_TRUE(Disagrees(a[0], p));
  EXPECT_TRUE(Disagrees(a[1], p));
  // Two side views of a lying ellipsoid: north and east look different.
  std::vector<View> sides = test::ExactViews(rig, shape);
  std::swap(sides[1].mask, sides[2].mask);
  const std::vector<ViewAgreement> b = CheckViewAgreement(sides, TightBox(sides), p);
  EXPECT_GE(DisagreeingViews(sides, b, p), 2);
}

// Frames of another rig measured with this one's calibration: one camera
// knocked 20 mm and 3 degrees out of place.
TEST(ViewAgreement, MovedCameraDisagrees) {
  const std::vector<Camera> rig = test::PaperRig();
  const ConsistencyParams p;
  const test::Ellipsoid shape = test::PaperBall();
  for (int moved = 1; moved < 5; ++moved) {
    std::vector<Camera> other = rig;
    const double a = 3.0 * CV_PI / 180;
    const cv::Matx33d turn(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
    other[moved].R = turn * other[moved].R;
    other[moved].t = turn * other[moved].t + cv::Vec3d(20, 0, 0);
    std::vector<View> views = test::ExactViews(other, shape);
    for (size_t i = 0; i < views.size(); ++i) views[i].camera = rig[i];
    Box box;
    try {
      box = TightBox(views);
    } catch (const BoundsError&) {
      continue;  // no box at all: Measure says so in its note
    }
    const std::vector<ViewAgreement> agreement = CheckViewAgreement(views, box, p);
    EXPECT_GE(DisagreeingViews(views, agreement, p), 1) << "camera " << moved;
  }
}

// Measure names them, makes the record incomplete and says why; the
// volume of a correct set is untouched by the check.
TEST(ViewAgreement, MeasureFlagsTheViews) {
  const std::vector<Camera> rig = test::PaperRig();
  const std::vector<std::string> names = {"top", "east", "north", "west", "south"};
  MeasureParams params;
  params.estimator.points = 20000;
  std::vector<View> views = test::ExactViews(rig, test::TiltedEllipsoid());
  const MeasurementRecord good = Measure(views, names, params);
  EXPECT_TRUE(good.complete);
  EXPECT_TRUE(good.inconsistent_views.empty());
  params.check_consistency = false;
  const MeasurementRecord unchecked = Measure(views, names, params);
  EXPECT_EQ(unchecked.estimate.hits, good.estimate.hits);
  params.check_consistency = true;
  std::swap(views[0].mask, views[1].mask);
  const MeasurementRecord bad = Measure(views, names, params);
  EXPECT_FALSE(bad.complete);
  ASSERT_FALSE(bad.inconsistent_views.empty());
  EXPECT_NE(bad.note.find("disagree"), std::string::npos) << bad.note;
  EXPECT_NE(bad.ToJson().find("\"inconsistent-views\":[\""), std::string::npos);
  // A view known to hold more than this object is not held to the check.
  params.unchecked_views = {0, 1, 2, 3, 4};
  EXPECT_TRUE(Measure(views, names, params).inconsistent_views.empty());
}

}  // namespace
}  // namespace mcv
