// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Shapes: exact volumes against closed forms and independent integrals,
// the inside test against the ray intersection, mesh files round trips, and
// shapes moved by MovedTo bit for bit the shapes built at the new place.
#include "render/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

namespace mcv {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/mcv_shapes_test_" + std::to_string(::getpid()) + "_" +
         name;
}

// Fraction of uniform points of the shape's bounding box that are inside,
// times the box volume, with its binomial standard error.
void MonteCarloVolume(const Shape& shape, int n, uint32_t seed, double* volume, double* stderr_) {
  const Aabb b = shape.Bounds();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Vec3d p(b.lo[0] + u(rng) * (b.hi[0] - b.lo[0]),
                      b.lo[1] + u(rng) * (b.hi[1] - b.lo[1]),
                      b.lo[2] + u(rng) * (b.hi[2] - b.lo[2]));
    hits += shape.Inside(p);
  }
  const cv::Vec3d e = b.hi - b.lo;
  const double box = e[0] * e[1] * e[2];
  const double f = static_cast<double>(hits) / n;
  *volume = box * f;
  *stderr_ = box * std::sqrt(f * (1 - f) / n);
}

// Independent quadrature of Barr's superquadric: V = 8 * integral over the
// first quadrant of the height z(x, y) = c (1 - u^(e2/e1))^(e1/2), u =
// (x/a)^(2/e2) + (y/b)^(2/e2), by the midpoint rule.
double SuperquadricQuadrature(const cv::Vec3d& abc, double e1, double e2, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5) / n;
    const double ux = std::pow(x, 2 / e2);
    for (int j = 0; j < n; ++j) {
      const double y = (j + 0.5) / n;
      const double u = ux + std::pow(y, 2 / e2);
      if (u >= 1) continue;
      sum += std::pow(1 - std::pow(u, e2 / e1), e1 / 2);
    }
  }
  return 8 * abc[0] * abc[1] * abc[2] * sum / (static_cast<double>(n) * n);
}

TEST(ShapesTest, SphereAndEllipsoidVolumesAreClosedForms) {
  EXPECT_NEAR(MakeSphere(cv::Vec3d(1, 2, 3), 36.8)->VolumeMm3(), 4.0 / 3 * kPi * std::pow(36.8, 3),
              1e-9);
  // The paper's ball: 208.75 cm^3.
  EXPECT_NEAR(MakeSphere(cv::Vec3d(0, 0, 0), 36.8)->VolumeMm3() / 1000, 208.75, 0.005);
  const Pose pose = Pose::FromYawRollPitch(20, 10, -35, cv::Vec3d(5, 6, 7));
  EXPECT_NEAR(MakeEllipsoid(pose, cv::Vec3d(40, 25, 18))->VolumeMm3(), 4.0 / 3 * kPi * 40 * 25 * 18,
              1e-8);
}

TEST(ShapesTest, PoseIsRzRxRy) {
  // The dev data's egg pose: yaw 20, pitch 6 (R = Rz Rx Ry).
  const Pose pose = Pose::FromYawRollPitch(20, 0, 6, cv::Vec3d(0, 0, 0));
  EXPECT_NEAR(pose.R(0, 0), 0.9345448862875817, 1e-12);
  EXPECT_NEAR(pose.R(0, 1), -0.3420201433256687, 1e-12);
  EXPECT_NEAR(pose.R(2, 0), -0.10452846326765347, 1e-12);
  EXPECT_NEAR(pose.R(2, 2), 0.9945218953682733, 1e-12);
  const Pose roll = Pose::FromYawRollPitch(0, 90, 0, cv::Vec3d(0, 0, 0));
  const cv::Vec3d y = roll.R * cv::Vec3d(0, 1, 0);  // Rx(90): y -> z
  EXPECT_NEAR(y[2], 1, 1e-12);
}

TEST(ShapesTest, SuperquadricVolumeClosedFormLimits) {
  const cv::Vec3d abc(30, 20, 15);
  // e1 = e2 = 1: the ellipsoid.
  EXPECT_NEAR(SuperquadricVolumeMm3(abc, 1, 1), 4.0 / 3 * kPi * 30 * 20 * 15, 1e-8);
  // e1 = e2 = 2: the octahedron |x/a| + |y/b| + |z/c| <= 1, 4/3 a b c.
  EXPECT_NEAR(SuperquadricVolumeMm3(abc, 2, 2), 4.0 / 3 * 30 * 20 * 15, 1e-8);
  // e1 = 2, e2 = 1: sqrt((x/a)^2 + (y/b)^2) + |z/c| <= 1, the double cone,
  // 2 * (1/3) pi a b c.
  EXPECT_NEAR(SuperquadricVolumeMm3(abc, 2, 1), 2.0 / 3 * kPi * 30 * 20 * 15, 1e-8);
  // e2 -> 0 with e1 = 1: a cylinder-like "pillow"; e1, e2 -> 0: the box.
  const double box = 8 * 30 * 20 * 15;
  double prev = 0;
  for (double e : {1.0, 0.5, 0.2, 0.1, 0.05, 0.02}) {
    const double v = SuperquadricVolumeMm3(abc, e, e);
    EXPECT_GT(v, prev) << "e = " << e;
    EXPECT_LT(v, box) << "e = " << e;
    prev = v;
  }
  EXPECT_NEAR(SuperquadricVolumeMm3(abc, 0.02, 0.02) / box, 1, 0.03);
  // e1 -> 0 with e2 = 1: an elliptic cylinder of height 2c, pi a b 2c.
  EXPECT_NEAR(SuperquadricVolumeMm3(abc, 0.02, 1) / (kPi * 30 * 20 * 30), 1, 0.02);
}

TEST(ShapesTest, SuperquadricVolumeMatchesQuadrature) {
  const cv::Vec3d abc(31, 22, 17);
  for (auto [e1, e2] : {std::pair{0.3, 0.6},
                        {0.7, 1.4},
                        {1.0, 1.0},
                        {1.8, 0.4},
                        {1.3, 1.9},
                        {2.5, 0.8},
                        {0.6, 3.0}}) {
    const double closed = SuperquadricVolumeMm3(abc, e1, e2);
    const double quad = SuperquadricQuadrature(abc, e1, e2, 1500);
    EXPECT_NEAR(quad / closed, 1, 2e-3) << "e1 = " << e1 << " e2 = " << e2;
  }
}

TEST(ShapesTest, SuperquadricInsideMatchesItsVolume) {
  const Pose pose = Pose::FromYawRollPitch(30, -15, 40, cv::Vec3d(80, -50, 30));
  for (auto [e1, e2] : {std::pair{0.4, 0.7}, {1.0, 1.0}, {1.7, 1.2}, {2.6, 2.2}}) {
    const auto sq = MakeSuperquadric(pose, cv::Vec3d(30, 20, 15), e1, e2);
    double v, se;
    MonteCarloVolume(*sq, 200000, 7, &v, &se);
    EXPECT_NEAR(v, sq->VolumeMm3(), 4 * se) << sq->Describe();
  }
}

TEST(ShapesTest, SuperquadricWithUnitExponentsIsTheEllipsoid) {
  const Pose pose = Pose::FromYawRollPitch(-25, 35, 10, cv::Vec3d(80, -50, 25));
  const cv::Vec3d abc(35, 22, 16);
  const auto sq = MakeSuperquadric(pose, abc, 1, 1);
  const auto el = MakeEllipsoid(pose, abc);
  EXPECT_NEAR(sq->VolumeMm3(), el->VolumeMm3(), 1e-8);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int disagreements = 0, hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const cv::Vec3d p = pose.t + 40 * cv::Vec3d(u(rng), u(rng), u(rng));
    disagreements += sq->Inside(p) != el->Inside(p);
    // A ray from far away through a random point near the object.
    const cv::Vec3d o = pose.t + 300 * cv::normalize(cv::Vec3d(u(rng), u(rng), u(rng)));
    const Ray ray{o, cv::normalize(p - o)};
    // NaN until written: an Intersect that reports a hit must set s.
    double s1 = NAN, s2 = NAN;
    cv::Vec3d n1, n2;
    const bool h1 = sq->Intersect(ray, 0, &s1, &n1);
    const bool h2 = el->Intersect(ray, 0, &s2, &n2);
    // Rays grazing within 1e-6 mm may differ; none of these do in practice.
    ASSERT_EQ(h1, h2) << "ray " << i;
    if (h1) {
      ++hits;
      EXPECT_NEAR(s1, s2, 1e-6);
      EXPECT_NEAR(n1.dot(n2), 1, 1e-9);
      // And from inside: the exit point.
      ASSERT_TRUE(sq->Intersect(ray, s1 + 1e-6, &s1, &n1));
      ASSERT_TRUE(el->Intersect(ray, s2 + 1e-6, &s2, &n2));
      EXPECT_NEAR(s1, s2, 1e-6);
    }
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(hits, 2000);
}

// For every shape: a hit is where Inside changes, a miss never crosses the
// solid, and the normal points back at the ray on entry.
// normal_slack: meshes return interpolated (shading) normals, which may
// face slightly away from a grazing ray.
void CheckInsideIntersectAgreement(const Shape& shape, uint32_t seed, double normal_slack = 0) {
  const Aabb b = shape.Bounds();
  const cv::Vec3d c = 0.5 * (b.lo + b.hi);
  const double size = cv::norm(b.hi - b.lo);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double delta = 1e-4 * size;
  int hits = 0, misses = 0, checked_misses = 0;
  for (int i = 0; i < 3000; ++i) {
    const cv::Vec3d o = c + 2 * size * cv::normalize(cv::Vec3d(u(rng), u(rng), u(rng)));
    const cv::Vec3d target = c + 0.5 * cv::Vec3d(u(rng) * (b.hi[0] - b.lo[0]),
                                                 u(rng) * (b.hi[1] - b.lo[1]),
                                                 u(rng) * (b.hi[2] - b.lo[2]));
    const Ray ray{o, cv::normalize(target - o)};
    double s = NAN;
    cv::Vec3d n;
    if (shape.Intersect(ray, 0, &s, &n)) {
      ASSERT_TRUE(std::isfinite(s)) << shape.Describe();
      ++hits;
      EXPECT_NEAR(cv::norm(n), 1, 1e-9);
      EXPECT_LT(n.dot(ray.direction), normal_slack) << shape.Describe() << " ray " << i;
      EXPECT_FALSE(shape.Inside(ray.At(s - delta))) << shape.Describe() << " ray " << i;
      // Everything before the first hit is outside.
      for (int k = 1; k < 20; ++k)
        EXPECT_FALSE(shape.Inside(ray.At(s * k / 20.0))) << shape.Describe() << " ray " << i;
      // Unless the ray grazes (a chord shorter than delta), it leaves again.
      double s_exit = NAN;
      cv::Vec3d n_exit;
      if (!shape.Inside(ray.At(s + delta))) continue;
      ASSERT_TRUE(shape.Intersect(ray, s + delta, &s_exit, &n_exit)) << shape.Describe();
      if (s_exit - s > 4 * delta) {
        EXPECT_TRUE(shape.Inside(ray.At(0.5 * (s + s_exit)))) << shape.Describe() << " ray " << i;
        EXPECT_GT(n_exit.dot(ray.direction), -normal_slack) << shape.Describe() << " ray " << i;
      }
    } else {
      ++misses;
      double lo = 0, hi = 1e9;
      if (!b.ClipRay(ray, &lo, &hi)) continue;
      ++checked_misses;
      for (int k = 0; k <= 200; ++k)
        EXPECT_FALSE(shape.Inside(ray.At(lo + (hi - lo) * k / 200.0)))
            << shape.Describe() << " ray " << i;
    }
  }
  EXPECT_GT(hits, 300) << shape.Describe();
  EXPECT_GT(checked_misses, 30) << shape.Describe();
}

TEST(ShapesTest, InsideAndIntersectAgree) {
  const Pose pose = Pose::FromYawRollPitch(15, 25, -40, cv::Vec3d(80, -50, 30));
  CheckInsideIntersectAgreement(*MakeSphere(cv::Vec3d(80, -50, 36.8), 36.8), 1);
  CheckInsideIntersectAgreement(*MakeEllipsoid(pose, cv::Vec3d(40, 25, 15)), 2);
  CheckInsideIntersectAgreement(*MakeSuperquadric(pose, cv::Vec3d(30, 20, 15), 0.3, 0.5), 3);
  CheckInsideIntersectAgreement(*MakeSuperquadric(pose, cv::Vec3d(30, 20, 15), 1.6, 0.8), 4);
  CheckInsideIntersectAgreement(*MakeSuperquadric(pose, cv::Vec3d(30, 20, 15), 2.0, 2.0), 5);
  CheckInsideIntersectAgreement(*MakeMesh(pose, MakeIcosphere(30, 3)), 6, 0.1);
  CheckInsideIntersectAgreement(*MakeMesh(pose, MakeDumbbellMesh(40, 20, 10)), 7, 0.1);
}

TEST(ShapesTest, NonConvexShapesInsideAndIntersect) {
  // Non-convex solids: check that the hit is a boundary, and that the
  // parity inside test matches the volume.
  const Pose pose = Pose::FromYawRollPitch(40, 10, 20, cv::Vec3d(80, -50, 30));
  const auto pinched = MakeSuperquadric(pose, cv::Vec3d(30, 25, 20), 2.8, 2.5);
  const auto dumbbell = MakeMesh(pose, MakeDumbbellMesh(45, 22, 9));
  const auto potato = MakeMesh(pose, MakeBumpyMesh(30, 0.3, 4, 11));
  for (const Shape* shape : {pinched.get(), dumbbell.get(), potato.get()}) {
    const Aabb b = shape->Bounds();
    const cv::Vec3d c = 0.5 * (b.lo + b.hi);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    const double delta = 1e-4 * cv::norm(b.hi - b.lo);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
      const cv::Vec3d o = c + 200 * cv::normalize(cv::Vec3d(u(rng), u(rng), u(rng)));
      const cv::Vec3d target = c + 15 * cv::Vec3d(u(rng), u(rng), u(rng));
      const Ray ray{o, cv::normalize(target - o)};
      double s = NAN;
      cv::Vec3d n;
      if (!shape->Intersect(ray, 0, &s, &n)) continue;
      ASSERT_TRUE(std::isfinite(s)) << shape->Describe();
      ++hits;
      EXPECT_FALSE(shape->Inside(ray.At(s - delta))) << shape->Describe();
      for (int k = 1; k < 20; ++k) EXPECT_FALSE(shape->Inside(ray.At(s * k / 20.0)));
    }
    EXPECT_GT(hits, 500) << shape->Describe();
    double v, se;
    MonteCarloVolume(*shape, 200000, 5, &v, &se);
    EXPECT_NEAR(v, shape->VolumeMm3(), 4 * se) << shape->Describe();
  }
}

TEST(ShapesTest, GeneratedMeshesAreClosedAndNonConvex) {
  const TriangleMesh dumbbell = MakeDumbbellMesh(45, 22, 9);
  EXPECT_TRUE(dumbbell.IsClosed());
  EXPECT_GT(dumbbell.VolumeMm3(), 0);
  const auto db = MakeMesh(Pose(), dumbbell);
  // Two bulbs near x = +-30, a neck of radius 9 at x = 0: the segment between
  // points inside both bulbs leaves the solid.
  EXPECT_TRUE(db->Inside(cv::Vec3d(-28, 15, 0)));
  EXPECT_TRUE(db->Inside(cv::Vec3d(28, 15, 0)));
  EXPECT_FALSE(db->Inside(cv::Vec3d(0, 15, 0)));
  EXPECT_TRUE(db->Inside(cv::Vec3d(0, 8, 0)));
  // Volume of the surface of revolution it approximates, pi int r(x)^2 dx,
  // within the polygonal approximation error.
  const TriangleMesh fine = MakeDumbbellMesh(45, 22, 9, 400, 400);
  EXPECT_NEAR(dumbbell.VolumeMm3() / fine.VolumeMm3(), 1, 2e-3);

  const TriangleMesh potato = MakeBumpyMesh(30, 0.3, 4, 11);
  EXPECT_TRUE(potato.IsClosed());
  EXPECT_EQ(potato.triangles.size(), 20u * 256u);
  // Non-convex: in a convex solid the midpoint of two surface points is
  // always inside; here some chords leave the solid.
  const auto pt = MakeMesh(Pose(), potato);
  int inside_mid = 0, outside_mid = 0;
  for (size_t i = 0; i < potato.triangles.size(); ++i) {
    const cv::Vec3i t = potato.triangles[i];
    const cv::Vec3d centroid = (potato.vertices[t[0]] + potato.vertices[t[1]] +
                                potato.vertices[t[2]]) /
                               3.0;
    // Chord between two far-apart vertices.
    const cv::Vec3d other = potato.vertices[(t[0] * 7919) % potato.vertices.size()];
    const cv::Vec3d mid = 0.5 * (centroid + other);
    (pt->Inside(mid) ? inside_mid : outside_mid)++;
  }
  EXPECT_GT(outside_mid, 0) << "a chord between two surface points leaves the solid";
  EXPECT_GT(inside_mid, 0);
}

TEST(ShapesTest, IcosphereVolumeConvergesToTheSphere) {
  const double r = 36.8;
  const double exact = 4.0 / 3 * kPi * r * r * r;
  double prev_err = 1;
  for (int level = 2; level <= 6; ++level) {
    const TriangleMesh mesh = MakeIcosphere(r, level);
    ASSERT_TRUE(mesh.IsClosed());
    EXPECT_EQ(mesh.triangles.size(), 20u << (2 * level));
    const double err = (exact - mesh.VolumeMm3()) / exact;
    EXPECT_GT(err, 0) << "inscribed polyhedron is smaller";
    if (level > 2) {
      EXPECT_LT(err, prev_err / 3.5) << "O(h^2) convergence, level " << level;
    }
    prev_err = err;
  }
  EXPECT_LT(prev_err, 2e-4);
  // Divergence theorem is translation and rotation invariant.
  TriangleMesh moved = MakeIcosphere(r, 3);
  const double v0 = moved.VolumeMm3();
  const Pose pose = Pose::FromYawRollPitch(33, 44, 55, cv::Vec3d(1000, -2000, 500));
  for (auto& v : moved.vertices) v = pose.WorldFromObject(v);
  EXPECT_NEAR(moved.VolumeMm3(), v0, 1e-9 * v0);
}

TEST(ShapesTest, MeshInsideMatchesTheSphere) {
  const double r = 30;
  const Pose pose = Pose::FromYawRollPitch(10, 20, 30, cv::Vec3d(80, -50, 30));
  const auto mesh = MakeMesh(pose, MakeIcosphere(r, 5));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int i = 0; i < 50000; ++i) {
    const cv::Vec3d d(u(rng), u(rng), u(rng));
    const double rho = cv::norm(d) * r * 1.2;
    // The level-5 icosphere lies between 0.9995 r and r.
    if (std::fabs(rho - r) < 0.002 * r) continue;
    ++checked;
    ASSERT_EQ(mesh->Inside(pose.t + d * 1.2 * r), rho < r) << "point " << i;
  }
  EXPECT_GT(checked, 45000);
  // Points exactly on the ray through vertices and edges (the degenerate
  // cases of ray parity): the centre and points along the axes.
  EXPECT_TRUE(mesh->Inside(pose.t));
  for (int axis = 0; axis < 3; ++axis) {
    cv::Vec3d d(0, 0, 0);
    d[axis] = 0.5 * r;
    EXPECT_TRUE(mesh->Inside(pose.WorldFromObject(d)));
    EXPECT_TRUE(mesh->Inside(pose.WorldFromObject(-d)));
    d[axis] = 1.5 * r;
    EXPECT_FALSE(mesh->Inside(pose.WorldFromObject(d)));
  }
}

TEST(ShapesTest, MeshRejectsOpenSurfaces) {
  TriangleMesh mesh = MakeIcosphere(10, 1);
  mesh.triangles.pop_back();
  EXPECT_FALSE(mesh.IsClosed());
  EXPECT_THROW(MakeMesh(Pose(), mesh), std::invalid_argument);
  TriangleMesh flipped = MakeIcosphere(10, 1);
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_FALSE(flipped.IsClosed()) << "inconsistent orientation";
  // An inside-out closed mesh is accepted and turned outward.
  TriangleMesh inverted = MakeIcosphere(10, 2);
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  EXPECT_LT(inverted.VolumeMm3(), 0);
  EXPECT_NEAR(MakeMesh(Pose(), inverted)->VolumeMm3(), -inverted.VolumeMm3(), 1e-9);
}

void ExpectSameMesh(const TriangleMesh& a, const TriangleMesh& b, double tol) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (size_t i = 0; i < a.triangles.size(); ++i) ASSERT_EQ(a.triangles[i], b.triangles[i]);
  for (size_t i = 0; i < a.vertices.size(); ++i)
    ASSERT_LE(cv::norm(a.vertices[i] - b.vertices[i]), tol) << "vertex " << i;
}

TEST(ShapesTest, ObjAndStlRoundTrip) {
  const TriangleMesh mesh = MakeBumpyMesh(30, 0.2, 3, 5);
  const double v = mesh.VolumeMm3();
  const std::string obj = TempPath("m.obj"), stl_a = TempPath("m_ascii.stl"),
                    stl_b = TempPath("m_binary.STL");
  SaveMeshObj(obj, mesh);
  ExpectSameMesh(LoadMesh(obj), mesh, 0);
  // STL stores triangle soups: vertices are welded again on load, in order
  // of first use, so compare volumes, closedness and counts.
  SaveMeshStl(stl_a, mesh, false);
  const TriangleMesh a = LoadMesh(stl_a);
  EXPECT_TRUE(a.IsClosed());
  EXPECT_EQ(a.vertices.size(), mesh.vertices.size());
  EXPECT_EQ(a.triangles.size(), mesh.triangles.size());
  EXPECT_NEAR(a.VolumeMm3(), v, 1e-9 * v);
  SaveMeshStl(stl_b, mesh, true);
  const TriangleMesh b = LoadMesh(stl_b);
  EXPECT_TRUE(b.IsClosed());
  EXPECT_EQ(b.vertices.size(), mesh.vertices.size());
  EXPECT_NEAR(b.VolumeMm3(), v, 1e-5 * v) << "float32 vertices";
  std::remove(obj.c_str());
  std::remove(stl_a.c_str());
  std::remove(stl_b.c_str());
}

TEST(ShapesTest, ObjQuadsNegativeIndicesAndSlashes) {
  const std::string path = TempPath("cube.obj");
  {
    std::ofstream f(path);
    f << "# unit cube of side 10, quads\nmtllib x.mtl\no cube\n"
         "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\n"
         "v 0 0 10\nv 10 0 10\nv 10 10 10\nv 0 10 10\nvn 0 0 1\nvt 0 0\n"
         "f 1 4 3 2\nf 5/1 6/1 7/1 8/1\nf 1//1 2//1 6//1 5//1\n"
         "f -6/1/1 -5 -1 -2\nf 2 3 7 6\nf 4 1 5 8\n";
  }
  const TriangleMesh cube = LoadMesh(path);
  EXPECT_EQ(cube.triangles.size(), 12u);
  EXPECT_TRUE(cube.IsClosed());
  EXPECT_NEAR(cube.VolumeMm3(), 1000, 1e-9);
  const auto shape = MakeMesh(Pose::FromYawRollPitch(0, 0, 0, cv::Vec3d(-5, -5, 0)), cube);
  EXPECT_TRUE(shape->Inside(cv::Vec3d(0, 0, 5)));
  EXPECT_TRUE(shape->Inside(cv::Vec3d(4.9, -4.9, 0.1)));
  EXPECT_FALSE(shape->Inside(cv::Vec3d(0, 0, 10.1)));
  // The cube's faces hit straight through edges and vertices.
  double s;
  cv::Vec3d n;
  ASSERT_TRUE(shape->Intersect(Ray{cv::Vec3d(0, 0, 100), cv::Vec3d(0, 0, -1)}, 0, &s, &n));
  EXPECT_NEAR(s, 90, 1e-12);
  EXPECT_NEAR(n[2], 1, 1e-12);
  ASSERT_TRUE(shape->Intersect(Ray{cv::Vec3d(5, 5, 100), cv::Vec3d(0, 0, -1)}, 0, &s, &n));
  EXPECT_NEAR(s, 90, 1e-12);
  std::remove(path.c_str());
}

// LoadMesh of a file of these bytes (written to path) must throw
// std::runtime_error, and its message hold `where` (the file and the line).
void ExpectMeshError(const std::string& path, const std::string& bytes, const std::string& where) {
  {
    std::ofstream f(path);
    f << bytes;
  }
  try {
    LoadMesh(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(where), std::string::npos) << what;
  }
}

TEST(ShapesTest, MalformedMeshFilesNameFileAndLine) {
  const std::string path = TempPath("bad.obj");
  ASSERT_NO_FATAL_FAILURE(ExpectMeshError(path, "v 0 0 0\nv 1 0 0\nf 1 2 3\n", path + ":3"));
  ASSERT_NO_FATAL_FAILURE(ExpectMeshError(path, "v 0 0 zero\n", path + ":1"));
  std::remove(path.c_str());
  const std::string stl = TempPath("bad.stl");
  {
    std::ofstream f(stl, std::ios::binary);
    f << "this is neither binary nor ascii stl";
  }
  EXPECT_THROW(LoadMesh(stl), std::runtime_error);
  std::remove(stl.c_str());
  EXPECT_THROW(LoadMesh("/nonexistent/dir/x.obj"), std::runtime_error);
  EXPECT_THROW(LoadMesh(TempPath("x.ply")), std::runtime_error);
}

// Bit for bit, -0.0 and NaN payloads included.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(const cv::Vec3d& a, const cv::Vec3d& b) {
  return SameBits(a[0], b[0]) && SameBits(a[1], b[1]) && SameBits(a[2], b[2]);
}

// `moved` answers every query with exactly the bits of `built`: bounds,
// bounding sphere, volume, description, and rays (hit, distance, normal,
// shadow segments) and inside tests around the object.
void ExpectSameShape(const Shape& moved, const Shape& built, uint32_t seed) {
  const std::string what = built.Describe();
  EXPECT_EQ(moved.Describe(), what);
  EXPECT_TRUE(SameBits(moved.Bounds().lo, built.Bounds().lo)) << what;
  EXPECT_TRUE(SameBits(moved.Bounds().hi, built.Bounds().hi)) << what;
  EXPECT_TRUE(SameBits(moved.VolumeMm3(), built.VolumeMm3())) << what;
  cv::Vec3d c1, c2;
  double r1 = 0, r2 = 0;
  moved.BoundingSphere(&c1, &r1);
  built.BoundingSphere(&c2, &r2);
  EXPECT_TRUE(SameBits(c1, c2) && SameBits(r1, r2)) << what;
  const Aabb b = built.Bounds();
  const cv::Vec3d centre = 0.5 * (b.lo + b.hi), half = 0.5 * (b.hi - b.lo);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0, inside = 0, differ = 0;
  for (int i = 0; i < 3000; ++i) {
    const cv::Vec3d o = centre + 250 * cv::normalize(cv::Vec3d(u(rng), u(rng), u(rng)));
    const cv::Vec3d target = centre +
                             1.2 * cv::Vec3d(half[0] * u(rng), half[1] * u(rng), half[2] * u(rng));
    const Ray ray{o, cv::normalize(target - o)};
    double s1 = NAN, s2 = NAN;
    cv::Vec3d n1(NAN, NAN, NAN), n2(NAN, NAN, NAN);
    const bool h1 = moved.Intersect(ray, 0, &s1, &n1), h2 = built.Intersect(ray, 0, &s2, &n2);
    if (h1 != h2 || (h2 && !(SameBits(s1, s2) && SameBits(n1, n2)))) ++differ;
    if (moved.HitsSegment(ray, 1, 250) != built.HitsSegment(ray, 1, 250)) ++differ;
    if (moved.Inside(target) != built.Inside(target)) ++differ;
    hits += h2;
    inside += built.Inside(target);
  }
  EXPECT_EQ(differ, 0) << what;
  EXPECT_GT(hits, 300) << what << ": the rays should hit the object";
  EXPECT_GT(inside, 30) << what << ": some points should be inside";
}

TEST(ShapesTest, MovedShapesAreTheShapesBuiltThere) {
  const cv::Vec3d from(80, -50, 30), to(80 + 0.1 + 1.0 / 3.0, -50.25, 31.5);
  const Pose turn = Pose::FromYawRollPitch(25, 10, -15, cv::Vec3d(0, 0, 0));
  Pose at_from = turn, at_to = turn;
  at_from.t = from;
  at_to.t = to;
  const cv::Vec3d axes(35, 25, 18);
  ExpectSameShape(*MakeSphere(from, 30)->MovedTo(to), *MakeSphere(to, 30), 1);
  ExpectSameShape(*MakeEllipsoid(at_from, axes)->MovedTo(to), *MakeEllipsoid(at_to, axes), 2);
  ExpectSameShape(*MakeSuperquadric(at_from, axes, 0.4, 0.7)->MovedTo(to),
                  *MakeSuperquadric(at_to, axes, 0.4, 0.7), 3);
  ExpectSameShape(*MakeSuperquadric(at_from, axes, 2.8, 2.5)->MovedTo(to),
                  *MakeSuperquadric(at_to, axes, 2.8, 2.5), 4);
  const TriangleMesh potato = MakeBumpyMesh(30, 0.3, 4, 11);
  const std::shared_ptr<const Shape> mesh = MakeMesh(at_from, potato);
  ExpectSameShape(*mesh->MovedTo(to), *MakeMesh(at_to, potato), 5);
  // Moved twice, and back: still the shape built there.
  ExpectSameShape(*mesh->MovedTo(to)->MovedTo(from), *MakeMesh(at_from, potato), 6);
  // From a mesh file, as mcvscenesrc reads it.
  const std::string path = TempPath("moved.obj");
  SaveMeshObj(path, MakeDumbbellMesh(40, 20, 10, 48, 48));
  ExpectSameShape(*MakeMesh(at_from, LoadMesh(path))->MovedTo(to), *MakeMesh(at_to, LoadMesh(path)),
                  7);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mcv
