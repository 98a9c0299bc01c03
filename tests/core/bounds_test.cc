// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Bounding boxes from exact silhouettes of known shapes: both boxes contain
// the shape, the tight box contains everything inside all silhouettes, is no
// bigger than the paper's and close to the shape's own bounds.
#include "core/bounds.h"
#include "test_rig.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <random>

namespace mcv {
namespace {

using test::Ellipsoid;

// A mask that covers every pixel square the silhouette meets. The exact mask
// samples pixel centres, so a silhouette point may fall in a pixel whose
// centre is just outside it; for a convex silhouette whose boundary's radius
// of curvature is far above a pixel (here over 50 px), such a pixel always
// has an 8-neighbour whose centre is inside: step 0.75 px inwards from the
// point, a disk of radius 0.75 around there is inside and holds the nearest
// pixel centre (at most 0.71 px away), at most 1 pixel from the first one in
// each direction. So one 3x3 dilation gives a covering mask.
std::vector<View> Covering(std::vector<View> views) {
  for (View& v : views) {
    cv::Mat covering;  // not in place: the copied views share their pixels
    cv::dilate(v.mask, covering, cv::Mat::ones(3, 3, CV_8U));
    v.mask = covering;
  }
  return views;
}

// Masks are the slow part (a ray per pixel per view): made once per binary.
struct Scenes {
  std::vector<Camera> rig = test::PaperRig();
  std::vector<Camera> distorted_rig = test::PaperRig(
      {-0.28, 0.07, 0.001, -0.0005, -0.008, 0.0, 0.0, 0.0});
  Ellipsoid ball = test::PaperBall();
  Ellipsoid ellipsoid = test::TiltedEllipsoid();
  std::vector<View> ball_exact = test::ExactViews(rig, ball);
  std::vector<View> ball_cover = Covering(ball_exact);
  std::vector<View> ellipsoid_cover = Covering(test::ExactViews(rig, ellipsoid));
  std::vector<View> distorted_ball_exact = test::ExactViews(distorted_rig, ball);
  std::vector<View> distorted_ball_cover = Covering(distorted_ball_exact);
};

const Scenes& S() {
  static const Scenes scenes;
  return scenes;
}

std::string Describe(const Box& b) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "x [%.3f, %.3f] y [%.3f, %.3f] z [%.3f, %.3f]", b.x_l, b.x_u,
                b.y_l, b.y_u, b.z_l, b.z_u);
  return buf;
}

void ExpectContainsShape(const Box& box, const Ellipsoid& shape) {
  ASSERT_FALSE(box.Empty()) << Describe(box);
  int outside = 0;
  for (const cv::Vec3d& p : shape.SurfacePoints(20000))
    if (!box.Contains(p) && ++outside <= 5)
      ADD_FAILURE() << "surface point " << p << " outside " << Describe(box);
  EXPECT_EQ(outside, 0);
}

// Every point inside all silhouettes, among many random points in a region
// well beyond the shape, lies in the box: the box never cuts the visual hull
// the estimator integrates over.
void ExpectContainsVisualHull(const Box& box, const std::vector<View>& views,
                              const Ellipsoid& shape) {
  const cv::Vec3d h = shape.HalfExtent() * 1.6;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(shape.centre[0] - h[0], shape.centre[0] + h[0]);
  std::uniform_real_distribution<double> uy(shape.centre[1] - h[1], shape.centre[1] + h[1]);
  std::uniform_real_distribution<double> uz(0, shape.centre[2] + h[2]);
  int inside = 0, outside = 0;
  for (int i = 0; i < 400000; ++i) {
    const cv::Vec3d p(ux(rng), uy(rng), uz(rng));
    bool all = true;
    for (const View& v : views) all = all && InsideSilhouette(v, p);
    if (!all) continue;
    ++inside;
    if (!box.Contains(p) && ++outside <= 5)
      ADD_FAILURE() << "hull point " << p << " outside " << Describe(box);
  }
  EXPECT_GT(inside, 10000);  // the test saw the hull
  EXPECT_EQ(outside, 0);
}

TEST(BoundsTest, FindTopViewIsTheCameraLookingDown) {
  EXPECT_EQ(FindTopView(S().ball_exact), 0);
  std::vector<View> shuffled = {S().ball_exact[3], S().ball_exact[1], S().ball_exact[0],
                                S().ball_exact[4]};
  EXPECT_EQ(FindTopView(shuffled), 2);
  EXPECT_EQ(FindTopView({}), -1);
}

TEST(BoundsTest, PaperBoxContainsBall) {
  const Box box = PaperBox(S().ball_cover, FindTopView(S().ball_cover));
  ExpectContainsShape(box, S().ball);
  EXPECT_EQ(box.z_l, 0.0);
}

// The paper's construction, checked piece by piece: x and y are the bounds
// of the top view's bounding rectangle (outer pixel edges) reprojected on
// the belt; z_u is where some side view's "middle top" ray (the top edge of
// its rectangle, at the middle column) meets a vertical face of the box,
// entering it from the camera's side.
TEST(BoundsTest, PaperBoxFollowsThePapersConstruction) {
  const std::vector<View>& views = S().ellipsoid_cover;
  const Box box = PaperBox(views, 0);
  const cv::Rect r = cv::boundingRect(views[0].mask);
  double x_l = 1e9, x_u = -1e9, y_l = 1e9, y_u = -1e9;
  for (double u : {r.x - 0.5, r.x + r.width - 0.5})
    for (double v : {r.y - 0.5, r.y + r.height - 0.5}) {
      const Ray ray = views[0].camera.WorldRayFromImg({u, v});
      const double s = -ray.origin[2] / ray.direction[2];
      const cv::Vec3d hit = ray.At(s);
      x_l = std::min(x_l, hit[0]);
      x_u = std::max(x_u, hit[0]);
      y_l = std::min(y_l, hit[1]);
      y_u = std::max(y_u, hit[1]);
    }
  EXPECT_NEAR(box.x_l, x_l, 1e-9);
  EXPECT_NEAR(box.x_u, x_u, 1e-9);
  EXPECT_NEAR(box.y_l, y_l, 1e-9);
  EXPECT_NEAR(box.y_u, y_u, 1e-9);
  EXPECT_EQ(box.z_l, 0.0);
  // Each side view's ray, where it crosses into the box's footprint.
  double z_u = 0;
  for (int i = 1; i < 5; ++i) {
    const cv::Rect ri = cv::boundingRect(views[i].mask);
    const Ray ray = views[i].camera.WorldRayFromImg({ri.x + 0.5 * (ri.width - 1), ri.y - 0.5});
    // March along the ray: the first point inside the footprint.
    double first = -1;
    for (double s = 0; s < 1000; s += 1e-3) {
      const cv::Vec3d p = ray.At(s);
      if (p[0] >= box.x_l && p[0] <= box.x_u && p[1] >= box.y_l && p[1] <= box.y_u) {
        first = p[2];
        break;
      }
    }
    ASSERT_GE(first, 0) << "view " << i << " misses the box";
    z_u = std::max(z_u, first);
  }
  EXPECT_NEAR(box.z_u, z_u, 1e-2);  // the march's step, 1 um along the ray
}

TEST(BoundsTest, PaperBoxContainsTiltedEllipsoid) {
  const Box box = PaperBox(S().ellipsoid_cover, 0);
  ExpectContainsShape(box, S().ellipsoid);
}

TEST(BoundsTest, TightBoxContainsBall) { ExpectContainsShape(TightBox(S().ball_cover), S().ball); }

TEST(BoundsTest, TightBoxContainsTiltedEllipsoid) {
  ExpectContainsShape(TightBox(S().ellipsoid_cover), S().ellipsoid);
}

TEST(BoundsTest, TightBoxContainsBallSeenThroughDistortion) {
  ExpectContainsShape(TightBox(S().distorted_ball_cover), S().ball);
}

TEST(BoundsTest, TightBoxContainsTheVisualHull) {
  ExpectContainsVisualHull(TightBox(S().ball_exact), S().ball_exact, S().ball);
}

TEST(BoundsTest, TightBoxContainsTheVisualHullSeenThroughDistortion) {
  ExpectContainsVisualHull(TightBox(S().distorted_ball_exact), S().distorted_ball_exact, S().ball);
}

bool InsideAll(const std::vector<View>& views, const cv::Vec3d& p) {
  for (const View& v : views)
    if (!InsideSilhouette(v, p)) return false;
  return true;
}

// How far the visual hull (the points inside every silhouette) reaches
// along +-axis: a random hill climb from the shape's centre, staying inside
// (the hull of convex silhouettes is convex, so it finds the extreme). Every
// point it returns is verified inside, so this is a lower bound.
double HullReach(const std::vector<View>& views, const cv::Vec3d& start, int axis, int sign) {
  std::mt19937_64 rng(3 + axis * 2 + (sign > 0));
  std::normal_distribution<double> g;
  cv::Vec3d best = start;
  double step = 5;
  for (int it = 0; it < 20000; ++it) {
    cv::Vec3d d(g(rng), g(rng), g(rng));
    const cv::Vec3d q = best + step * d / cv::norm(d);
    if (sign * q[axis] > sign * best[axis] && q[2] >= 0 && InsideAll(views, q)) best = q;
    else if (it % 50 == 49) step = std::max(1e-3, step * 0.9);
  }
  return best[axis];
}

// The tight box is no bigger than the paper's, contains the shape's own
// axis-aligned bounds, and hugs the visual hull: no face is more than
// max_gap_mm beyond the hull's reach. The figures are printed for the record.
void CompareBoxes(const std::vector<View>& views, const Ellipsoid& shape, const char* name,
                  double max_gap_mm) {
  const Box paper = PaperBox(views, FindTopView(views));
  const Box tight = TightBox(views);
  const cv::Vec3d c = shape.centre, h = shape.HalfExtent();
  Box truth;
  truth.x_l = c[0] - h[0];
  truth.x_u = c[0] + h[0];
  truth.y_l = c[1] - h[1];
  truth.y_u = c[1] + h[1];
  truth.z_l = c[2] - h[2];
  truth.z_u = c[2] + h[2];
  Box hull;
  hull.x_l = HullReach(views, c, 0, -1);
  hull.x_u = HullReach(views, c, 0, 1);
  hull.y_l = HullReach(views, c, 1, -1);
  hull.y_u = HullReach(views, c, 1, 1);
  hull.z_l = HullReach(views, c, 2, -1);
  hull.z_u = HullReach(views, c, 2, 1);
  std::printf("%s: true AABB %s, %.0f mm^3\n", name, Describe(truth).c_str(), truth.VolumeMm3());
  std::printf("%s: hull reach %s, %.0f mm^3 (%.3f x true)\n", name, Describe(hull).c_str(),
              hull.VolumeMm3(), hull.VolumeMm3() / truth.VolumeMm3());
  std::printf("%s: paper box %s, %.0f mm^3 (%.3f x true)\n", name, Describe(paper).c_str(),
              paper.VolumeMm3(), paper.VolumeMm3() / truth.VolumeMm3());
  std::printf("%s: tight box %s, %.0f mm^3 (%.3f x true, %.3f x hull, %.3f x paper)\n", name,
              Describe(tight).c_str(), tight.VolumeMm3(), tight.VolumeMm3() / truth.VolumeMm3(),
              tight.VolumeMm3() / hull.VolumeMm3(), tight.VolumeMm3() / paper.VolumeMm3());
  EXPECT_LE(tight.VolumeMm3(), paper.VolumeMm3());
  const double lo_t[3] = {tight.x_l, tight.y_l, tight.z_l},
               hi_t[3] = {tight.x_u, tight.y_u, tight.z_u};
  const double lo_s[3] = {truth.x_l, truth.y_l, truth.z_l},
               hi_s[3] = {truth.x_u, truth.y_u, truth.z_u};
  const double lo_h[3] = {hull.x_l, hull.y_l, hull.z_l}, hi_h[3] = {hull.x_u, hull.y_u, hull.z_u};
  for (int a = 0; a < 3; ++a) {
    SCOPED_TRACE("axis " + std::string(1, "xyz"[a]));
    EXPECT_LE(lo_t[a], lo_s[a]);
    EXPECT_GE(hi_t[a], hi_s[a]);
    EXPECT_LE(lo_t[a], lo_h[a]);
    EXPECT_GE(hi_t[a], hi_h[a]);
    EXPECT_LE(lo_h[a] - lo_t[a], max_gap_mm);
    EXPECT_LE(hi_t[a] - hi_h[a], max_gap_mm);
  }
}

// 2 mm is about 6 pixels at these distances (0.33-0.38 mm per pixel): the
// pixel squares' corners and the octagon's corners over a round silhouette
// of ~110 px radius, never the 20-40 mm the paper's box adds on top.
TEST(BoundsTest, TightBoxIsSmallerThanPaperBoxAndCloseToTheBall) {
  CompareBoxes(S().ball_exact, S().ball, "ball (exact masks)", 2.0);
  CompareBoxes(S().ball_cover, S().ball, "ball (covering masks)", 2.0);
}

TEST(BoundsTest, TightBoxIsSmallerThanPaperBoxAndCloseToTheEllipsoid) {
  CompareBoxes(S().ellipsoid_cover, S().ellipsoid, "ellipsoid (covering masks)", 2.0);
}

// Away from the top camera's nadir the paper's construction can cut the
// object: the belt footprint of a ball lit from the side starts r tan(theta/2)
// from its contact point on the camera's side, while the ball reaches out r.
// (Measured: 2.0 mm cut at 67 mm off the nadir, 5.2 mm at 100 mm.) The tight
// box has no such limit.
TEST(BoundsTest, TightBoxContainsABallFarFromTheNadir) {
  const Ellipsoid ball = Ellipsoid::Sphere({80 + 90, -50 + 45, 36.8}, 36.8);
  const std::vector<View> views = Covering(test::ExactViews(S().rig, ball));
  ExpectContainsShape(TightBox(views), ball);
  const Box paper = PaperBox(views, 0);
  double cut = 0;
  for (const cv::Vec3d& p : ball.SurfacePoints(20000))
    cut = std::max({cut, paper.x_l - p[0], p[0] - paper.x_u, paper.y_l - p[1], p[1] - paper.y_u,
                    p[2] - paper.z_u});
  std::printf("ball 100 mm off the nadir: the paper's box cuts it by %.2f mm\n", cut);
}

// Masks that are windows of larger, padded images (a video frame's stride)
// give the same box and the same hits as packed ones.
TEST(BoundsTest, StridedMasksGiveTheSameBox) {
  std::vector<View> strided = S().ball_exact;
  for (View& v : strided) {
    cv::Mat padded(v.mask.rows + 7, v.mask.cols + 45, CV_8UC1, cv::Scalar(255));
    v.mask.copyTo(padded(cv::Rect(13, 3, v.mask.cols, v.mask.rows)));
    v.mask = padded(cv::Rect(13, 3, v.mask.cols, v.mask.rows));
    ASSERT_FALSE(v.mask.isContinuous());
  }
  const Box a = TightBox(S().ball_exact), b = TightBox(strided);
  EXPECT_EQ(Describe(a), Describe(b));
  EXPECT_EQ(a.VolumeMm3(), b.VolumeMm3());
  const Box pa = PaperBox(S().ball_exact, 0), pb = PaperBox(strided, 0);
  EXPECT_EQ(pa.VolumeMm3(), pb.VolumeMm3());
}

// The fast path (each mask scanned once, outlines from its bounding
// rectangle, the dual simplex) gives the same box, to the last bit, as the
// straightforward one (contours of the whole frame, the hull of every
// contour point, cv::solveLP).
void ExpectSameBoxBothWays(const std::vector<View>& views, const char* what) {
  SCOPED_TRACE(what);
  const Box fast = TightBox(views), whole = TightBoxWholeFrame(views);
  EXPECT_EQ(fast.x_l, whole.x_l);
  EXPECT_EQ(fast.x_u, whole.x_u);
  EXPECT_EQ(fast.y_l, whole.y_l);
  EXPECT_EQ(fast.y_u, whole.y_u);
  EXPECT_EQ(fast.z_l, whole.z_l);
  EXPECT_EQ(fast.z_u, whole.z_u);
  EXPECT_EQ(Describe(fast), Describe(whole));
  std::vector<MaskExtent> extents;
  for (const View& v : views) extents.push_back(ScanMask(v.mask));
  EXPECT_EQ(Describe(TightBox(views, extents)), Describe(fast));
  // Against the linear programs solved by cv::solveLP: both boxes are
  // certified bounds of the same program, so where both sides are
  // certified they agree to the certificate's outward hair (1e-9 relative,
  // far above the rounding of its 3x3 solves), and where cv::solveLP's
  // optimum gave no certificate the old box kept the octagon's looser side:
  // never is the new box looser.
  const Box old = TightBoxWholeFrame(views, true);
  const double lo_new[3] = {fast.x_l, fast.y_l, fast.z_l},
               hi_new[3] = {fast.x_u, fast.y_u, fast.z_u};
  const double lo_old[3] = {old.x_l, old.y_l, old.z_l}, hi_old[3] = {old.x_u, old.y_u, old.z_u};
  if (old.Empty() || fast.Empty()) {
    EXPECT_EQ(old.Empty(), fast.Empty()) << Describe(fast) << " / " << Describe(old);
    return;
  }
  // The constraint generation stops when no plane is violated by more than
  // 1e-10 of (1 + |d| + |x|) (|d|, the planes' offsets, under 1e3 mm for
  // cameras within a metre; |x| under 300 mm): the two solvers' last working
  // sets may differ by planes that close, so the bounds may differ by that
  // much, plus the certificate's outward hair of 1e-9 relative.
  for (int a = 0; a < 3; ++a) {
    const double stop_mm = 1e-10 * (1 + 1e3 + 300);
    const double hair_lo = stop_mm + 1e-9 * (1 + std::abs(lo_old[a])),
                 hair_hi = stop_mm + 1e-9 * (1 + std::abs(hi_old[a]));
    EXPECT_GE(lo_new[a], lo_old[a] - hair_lo) << "axis " << a;
    EXPECT_LE(hi_new[a], hi_old[a] + hair_hi) << "axis " << a;
    if (lo_new[a] - lo_old[a] > 1e-6 || hi_old[a] - hi_new[a] > 1e-6)
      std::printf(
          "%s: along %c, %.3f mm tighter than with cv::solveLP (%.3f mm below, %.3f above)\n", what,
          "xyz"[a], (lo_new[a] - lo_old[a]) + (hi_old[a] - hi_new[a]), lo_new[a] - lo_old[a],
          hi_old[a] - hi_new[a]);
  }
}

TEST(BoundsTest, FastTightBoxIsTheWholeFrameOne) {
  ExpectSameBoxBothWays(S().ball_exact, "ball, exact masks");
  ExpectSameBoxBothWays(S().ball_cover, "ball, covering masks");
  ExpectSameBoxBothWays(S().ellipsoid_cover, "tilted ellipsoid, covering masks");
  ExpectSameBoxBothWays(S().distorted_ball_exact, "ball through distortion, exact masks");
  ExpectSameBoxBothWays(S().distorted_ball_cover, "ball through distortion, covering masks");
  // Two objects in view: every mask holds both silhouettes (apart or merged).
  {
    const Ellipsoid other = Ellipsoid::Sphere({80 - 95, -50 + 40, 25}, 25);
    std::vector<View> both = test::ExactViews(S().rig, other);
    for (size_t i = 0; i < both.size(); ++i)
      cv::bitwise_or(both[i].mask, S().ball_exact[i].mask, both[i].mask);
    ExpectSameBoxBothWays(both, "two objects");
    std::vector<View> distorted = test::ExactViews(S().distorted_rig, other);
    for (size_t i = 0; i < distorted.size(); ++i)
      cv::bitwise_or(distorted[i].mask, S().distorted_ball_exact[i].mask, distorted[i].mask);
    ExpectSameBoxBothWays(distorted, "two objects through distortion");
  }
  // Silhouettes that touch the border: each view in turn cut by a frame
  // that ends inside it (right, bottom), or with a line of pixels running
  // from it to the left or top edge (a streak of the belt).
  for (int i = 0; i < 5; ++i) {
    const cv::Mat& whole = S().ball_cover[i].mask;
    const cv::Rect r = cv::boundingRect(whole);
    const cv::Point centre = (r.tl() + r.br()) / 2;
    for (int k = 0; k < 4; ++k) {
      std::vector<View> cut = S().ball_cover;
      if (k == 0) cut[i].mask = whole(cv::Rect(0, 0, centre.x, whole.rows));
      if (k == 1) cut[i].mask = whole(cv::Rect(0, 0, whole.cols, centre.y));
      if (k >= 2) {
        cut[i].mask = whole.clone();
        cv::line(cut[i].mask, centre, k == 2 ? cv::Point(0, centre.y) : cv::Point(centre.x, 0),
                 cv::Scalar(255), 1, cv::LINE_8);
      }
      ASSERT_TRUE(ScanMask(cut[i].mask).TouchesBorder());
      const std::string what = "view " + std::to_string(i) + " touching the border (" +
                               std::string(k == 0   ? "right"
                                           : k == 1 ? "bottom"
                                           : k == 2 ? "left"
                                                    : "top") +
                               ")";
      ExpectSameBoxBothWays(cut, what.c_str());
    }
  }
  // Specks of noise around the silhouettes and holes in them (the outline
  // takes the outer boundary only).
  std::mt19937 rng(17);
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<View> noisy = trial % 2 ? S().distorted_ball_cover : S().ball_cover;
    for (View& v : noisy) {
      cv::Mat m = v.mask.clone();
      const cv::Rect r = cv::boundingRect(m);
      std::uniform_int_distribution<int> ux(r.x - 80, r.x + r.width + 80),
          uy(r.y - 80, r.y + r.height + 80);
      for (int k = 0; k < 40; ++k) {
        const cv::Point p(ux(rng), uy(rng));
        if (p.inside(cv::Rect(0, 0, m.cols, m.rows))) m.at<uint8_t>(p) = k % 2 ? 255 : 0;
      }
      cv::circle(m, (r.tl() + r.br()) / 2, 9, cv::Scalar(0), cv::FILLED);
      v.mask = m;
    }
    ExpectSameBoxBothWays(noisy, trial % 2 ? "noisy masks through distortion" : "noisy masks");
  }
}

// Outlines with few or collinear hull points: the top view's silhouette
// replaced by a pixel, lines one pixel wide (vertical, horizontal,
// diagonal), two pixels, an L, around the ball's centre.
TEST(BoundsTest, FastTightBoxIsTheWholeFrameOneForThinSilhouettes) {
  const cv::Mat& whole = S().ball_cover[0].mask;
  const cv::Rect r = cv::boundingRect(whole);
  const cv::Point c = (r.tl() + r.br()) / 2;
  for (int shape = 0; shape < 6; ++shape) {
    std::vector<View> views = S().ball_cover;
    cv::Mat m(whole.size(), CV_8UC1, cv::Scalar(0));
    if (shape == 0) m.at<uint8_t>(c) = 1;
    if (shape == 1) cv::line(m, c - cv::Point(0, 30), c + cv::Point(0, 30), cv::Scalar(1));
    if (shape == 2) cv::line(m, c - cv::Point(30, 0), c + cv::Point(30, 0), cv::Scalar(1));
    if (shape == 3) cv::line(m, c - cv::Point(30, 30), c + cv::Point(30, 30), cv::Scalar(1));
    if (shape == 4) m.at<uint8_t>(c) = m.at<uint8_t>(c + cv::Point(5, 9)) = 1;
    if (shape == 5) {
      cv::line(m, c, c + cv::Point(0, 40), cv::Scalar(1));
      cv::line(m, c + cv::Point(0, 40), c + cv::Point(25, 40), cv::Scalar(1));
    }
    views[0].mask = m;
    EXPECT_FALSE(TightBox(views).Empty()) << shape;  // its cone runs through the ball
    ExpectSameBoxBothWays(views, ("thin top silhouette " + std::to_string(shape)).c_str());
  }
}

TEST(BoundsTest, MaskExtentsThatAreNotTheViewsAreRefused) {
  std::vector<MaskExtent> extents;
  for (const View& v : S().ball_exact) extents.push_back(ScanMask(v.mask));
  extents.pop_back();
  EXPECT_THROW(TightBox(S().ball_exact, extents), BoundsError);
  extents.push_back(ScanMask(cv::Mat(10, 10, CV_8UC1, cv::Scalar(1))));
  EXPECT_THROW(TightBox(S().ball_exact, extents), BoundsError);
}

TEST(BoundsTest, InconsistentSilhouettesGiveAnEmptyBox) {
  // The top camera sees the ball; the side cameras see it 150 mm further
  // along y: no point of space is inside all five silhouettes.
  Ellipsoid moved = S().ball;
  moved.centre[1] += 150;
  std::vector<View> views = test::ExactViews(S().rig, moved);
  views[0] = S().ball_exact[0];
  const Box box = TightBox(views);
  EXPECT_TRUE(box.Empty()) << Describe(box);
  EXPECT_EQ(box.VolumeMm3(), 0.0);
}

TEST(BoundsTest, EmptyMaskThrows) {
  for (int i = 0; i < 5; ++i) {
    std::vector<View> views = S().ball_exact;
    // A new matrix: assigning cv::Mat::zeros() would write into the shared one.
    views[i].mask = cv::Mat(views[i].mask.size(), CV_8UC1, cv::Scalar(0));
    EXPECT_THROW(TightBox(views), BoundsError) << "view " << i;
    EXPECT_THROW(PaperBox(views, 0), BoundsError) << "view " << i;
  }
  std::vector<View> views = S().ball_exact;
  views[2].mask = cv::Mat();
  EXPECT_THROW(TightBox(views), BoundsError);
  views[2].mask = cv::Mat(720, 1280, CV_32FC1, cv::Scalar(1));
  EXPECT_THROW(TightBox(views), BoundsError);
  EXPECT_THROW(PaperBox(views, 0), BoundsError);
}

TEST(BoundsTest, PaperBoxNeedsATopAndASideView) {
  EXPECT_THROW(PaperBox(S().ball_exact, -1), BoundsError);
  EXPECT_THROW(PaperBox(S().ball_exact, 5), BoundsError);
  EXPECT_THROW(PaperBox({S().ball_exact[0]}, 0), BoundsError);  // no side view
}

TEST(BoundsTest, UnboundedViewsThrow) {
  // One camera looking horizontally at the ball: its cone runs off to
  // infinity above the horizon.
  const Camera level = test::LookAt({80 + 350, -50, 36.8}, {80, -50, 36.8});
  EXPECT_THROW(TightBox({{level, test::ExactMask(level, S().ball)}}), BoundsError);
  // Two level cameras on one line of sight: both cones run off along -x.
  // (Cameras facing each other, or at an angle, would close the hull.)
  const Camera behind = test::LookAt({80 + 700, -50, 36.8}, {80, -50, 36.8});
  EXPECT_THROW(TightBox({{level, test::ExactMask(level, S().ball)},
                         {behind, test::ExactMask(behind, S().ball)}}),
               BoundsError);
}

TEST(BoundsTest, TopViewAloneGivesTheBoundedPyramid) {
  // The top camera's cone meets the belt: bounded, and it holds the ball.
  const std::vector<View> top_only(1, S().ball_cover[0]);
  const Box box = TightBox(top_only);
  ExpectContainsShape(box, S().ball);
  EXPECT_NEAR(box.z_u, 365.0, 1e-6);  // the apex is the camera centre
}

}  // namespace
}  // namespace mcv
