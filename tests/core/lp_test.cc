// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The linear programs of core/lp.h on programs solved by hand: a box, a
// corner cut by a plane, two planes meeting in a line, one with no feasible
// point, and one open in a direction (its optimum on the far box); the
// certified bound on each, and cv::solveLP's optimum where it has one.
#include "core/lp.h"

#include <gtest/gtest.h>

#include <vector>

namespace mcv {
namespace {

// x_j >= 0 for j = 0, 1, 2.
void AddPositiveOctant(std::vector<HalfSpace>* planes) {
  planes->push_back({{-1, 0, 0}, 0});
  planes->push_back({{0, -1, 0}, 0});
  planes->push_back({{0, 0, -1}, 0});
}

// The far box's six faces, for cv::solveLP (it has only x_j >= -kLpFar).
void AddFarBox(std::vector<HalfSpace>* planes) {
  for (int a = 0; a < 3; ++a)
    for (double s : {1.0, -1.0}) {
      cv::Vec3d n(0, 0, 0);
      n[a] = s;
      planes->push_back({n, kLpFar});
    }
}

void ExpectNear(const cv::Vec3d& got, const cv::Vec3d& want, const char* what) {
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(got[a], want[a], 1e-9) << what << " axis " << a;
}

// Solves max c . x both ways and certifies the optimum: all three must give
// the hand-computed vertex and value.
void ExpectOptimum(std::vector<HalfSpace> planes, const cv::Vec3d& c, const cv::Vec3d& want,
                   const char* what) {
  cv::Vec3d x(0, 0, 0);
  bool infeasible = false;
  ASSERT_TRUE(SolveLpDual(planes, c, &x, &infeasible)) << what;
  EXPECT_FALSE(infeasible) << what;
  ExpectNear(x, want, what);
  double bound = 0;
  ASSERT_TRUE(CertifyLpBound(planes, c, x, &bound)) << what;
  EXPECT_GE(bound, c.dot(want)) << what;
  EXPECT_NEAR(bound, c.dot(want), 1e-6) << what;

  AddFarBox(&planes);
  cv::Vec3d y(0, 0, 0);
  ASSERT_TRUE(SolveLpOpenCv(planes, c, &y, &infeasible)) << what;
  EXPECT_FALSE(infeasible) << what;
  ExpectNear(y, want, what);
}

// max x + 2 y + 3 z over [0, 1] x [0, 2] x [0, 3]: the far corner (1, 2, 3),
// value 14.
TEST(LpTest, BoxGivesItsFarCorner) {
  std::vector<HalfSpace> planes = {{{1, 0, 0}, 1}, {{0, 1, 0}, 2}, {{0, 0, 1}, 3}};
  AddPositiveOctant(&planes);
  ExpectOptimum(planes, {1, 2, 3}, {1, 2, 3}, "box");
}

// max 3 x + 2 y + z over the simplex x + y + z <= 1, x, y, z >= 0: the vertex
// (1, 0, 0), value 3.
TEST(LpTest, SimplexGivesTheVertexOfTheLargestCoefficient) {
  std::vector<HalfSpace> planes = {{{1, 1, 1}, 1}};
  AddPositiveOctant(&planes);
  ExpectOptimum(planes, {3, 2, 1}, {1, 0, 0}, "simplex");
}

// max x + y - z over x + 2 y <= 4, 3 x + y <= 6, x, y, z >= 0: where the two
// slanted planes meet on z = 0, x + 2 y = 4 and 3 x + y = 6, so (8/5, 6/5, 0),
// value 14/5.
TEST(LpTest, TwoSlantedPlanesMeetAtTheOptimum) {
  std::vector<HalfSpace> planes = {{{1, 2, 0}, 4}, {{3, 1, 0}, 6}};
  AddPositiveOctant(&planes);
  ExpectOptimum(planes, {1, 1, -1}, {1.6, 1.2, 0}, "slanted");
}

// x <= -1 and x >= 1: no feasible point, said by both solvers.
TEST(LpTest, ContradictoryPlanesAreInfeasible) {
  std::vector<HalfSpace> planes = {{{1, 0, 0}, -1}, {{-1, 0, 0}, -1}};
  cv::Vec3d x;
  bool infeasible = false;
  EXPECT_FALSE(SolveLpDual(planes, {1, 1, 1}, &x, &infeasible));
  EXPECT_TRUE(infeasible);
  AddFarBox(&planes);
  infeasible = false;
  EXPECT_FALSE(SolveLpOpenCv(planes, {1, 1, 1}, &x, &infeasible));
  EXPECT_TRUE(infeasible);
}

// max x + y + z with y <= 1, z <= 2 and nothing above x: open along x, so the
// optimum lies on the far box's face x = kLpFar, (kLpFar, 1, 2). The
// certificate needs three planes: with the far box's, kLpFar + 3.
TEST(LpTest, OpenDirectionEndsOnTheFarBox) {
  std::vector<HalfSpace> planes = {{{0, 1, 0}, 1}, {{0, 0, 1}, 2}};
  cv::Vec3d x(0, 0, 0);
  bool infeasible = false;
  ASSERT_TRUE(SolveLpDual(planes, {1, 1, 1}, &x, &infeasible));
  EXPECT_FALSE(infeasible);
  ExpectNear(x, {kLpFar, 1, 2}, "open");
  double bound = 0;
  EXPECT_FALSE(CertifyLpBound(planes, {1, 1, 1}, x, &bound)) << "two planes: no triple";
  AddFarBox(&planes);
  ASSERT_TRUE(CertifyLpBound(planes, {1, 1, 1}, x, &bound));
  EXPECT_NEAR(bound, kLpFar + 3, 1e-3);
}

// The certificate is a bound whatever point it is asked at: at a point below
// the optimum it still gives at least the true maximum (here 3, the simplex).
TEST(LpTest, CertifiedBoundHoldsAwayFromTheOptimum) {
  std::vector<HalfSpace> planes = {{{1, 1, 1}, 1}};
  AddPositiveOctant(&planes);
  double bound = 0;
  ASSERT_TRUE(CertifyLpBound(planes, {3, 2, 1}, {0.2, 0.3, 0.1}, &bound));
  EXPECT_GE(bound, 3.0);
}

}  // namespace
}  // namespace mcv
