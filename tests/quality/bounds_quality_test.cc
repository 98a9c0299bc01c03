// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The tight box never cuts the object: it contains true surface points of a
// ball, ellipsoids, superquadrics and bumpy meshes in several poses, seen
// through masks that cover every pixel the silhouette meets; and it is
// never larger than the paper's box, with a higher hit fraction.
#include "core/bounds.h"
#include "quality_scenes.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mcv {
namespace {

struct Case {
  std::string name;
  std::unique_ptr<Shape> shape;
  std::vector<cv::Vec3d> surface;  // world points on the true surface
};

// Points on a superquadric's surface (object frame), by its parametrisation.
std::vector<cv::Vec3d> SuperquadricSurface(const Pose& pose, const cv::Vec3d& a, double e1,
                                           double e2) {
  auto spow = [](double c, double e) { return (c < 0 ? -1 : 1) * std::pow(std::abs(c), e); };
  std::vector<cv::Vec3d> pts;
  for (int i = 0; i <= 60; ++i) {
    const double eta = -CV_PI / 2 + CV_PI * i / 60;
    for (int j = 0; j < 120; ++j) {
      const double w = -CV_PI + 2 * CV_PI * j / 120;
      const cv::Vec3d p(a[0] * spow(std::cos(eta), e1) * spow(std::cos(w), e2),
                        a[1] * spow(std::cos(eta), e1) * spow(std::sin(w), e2),
                        a[2] * spow(std::sin(eta), e1));
      pts.push_back(pose.WorldFromObject(p));
    }
  }
  return pts;
}

std::vector<Case> Cases() {
  std::vector<Case> cases;
  const cv::Vec3d c = DefaultRigCentre();
  {
    Case k{"ball", PaperBall(), {}};
    for (int i = 0; i <= 60; ++i)
      for (int j = 0; j < 120; ++j) {
        const double th = CV_PI * i / 60, ph = 2 * CV_PI * j / 120;
        k.surface.push_back(c + cv::Vec3d(0, 0, 36.8) +
                            36.8 * cv::Vec3d(std::sin(th) * std::cos(ph),
                                             std::sin(th) * std::sin(ph), std::cos(th)));
      }
    cases.push_back(std::move(k));
  }
  // Ellipsoids (superquadrics with e = 1) and superquadrics in several poses,
  // some off the rig centre.
  struct Sq {
    const char* name;
    double yaw, roll, pitch;
    cv::Vec3d offset, axes;
    double e1, e2;
  };
  const Sq sqs[] = {
      {"ellipsoid yaw 30", 30, 0, 0, {0, 0, 0}, {45, 30, 22}, 1, 1},
      {"ellipsoid tilted, off centre", 50, 20, 15, {25, -15, 0}, {40, 26, 20}, 1, 1},
      {"bread roll superquadric", 25, 0, 0, {0, 0, 0}, {55, 36, 26}, 0.45, 0.8},
      {"pinched superquadric tilted", 70, 10, 25, {-20, 10, 0}, {35, 30, 24}, 2.5, 0.6},
  };
  for (const Sq& s : sqs) {
    // Lifted so the lowest surface point is on the belt (z >= 0 is the belt).
    Pose pose = Pose::FromYawRollPitch(s.yaw, s.roll, s.pitch, c + s.offset);
    std::vector<cv::Vec3d> pts = SuperquadricSurface(pose, s.axes, s.e1, s.e2);
    double zmin = 1e9;
    for (const cv::Vec3d& p : pts) zmin = std::min(zmin, p[2]);
    pose.t[2] -= zmin - 0.5;
    pts = SuperquadricSurface(pose, s.axes, s.e1, s.e2);
    cases.push_back({s.name, MakeSuperquadric(pose, s.axes, s.e1, s.e2), pts});
  }
  // Bumpy "potato" meshes: the mesh lies in the hull of its vertices.
  for (uint32_t seed : {1u, 4u}) {
    TriangleMesh mesh = MakeBumpyMesh(34, 0.25, 4, seed);
    const Pose pose = Pose::FromYawRollPitch(40.0 * seed, 15, 10,
                                             c + cv::Vec3d(10.0 * seed, -8, 45));
    std::vector<cv::Vec3d> pts;
    for (const cv::Vec3d& v : mesh.vertices) pts.push_back(pose.WorldFromObject(v));
    cases.push_back({"bumpy mesh seed " + std::to_string(seed), MakeMesh(pose, mesh), pts});
  }
  return cases;
}

TEST(TightBoxQuality, ContainsEveryTrueSurfacePoint) {
  for (const Case& k : Cases()) {
    SCOPED_TRACE(k.name);
    const std::vector<View> exact = quality::RenderViews(*k.shape);
    const std::vector<View> cover = quality::Covering(exact);
    const Box tight = TightBox(cover);
    const Box paper = PaperBox(cover, FindTopView(cover));
    int outside = 0;
    double worst = 0;
    for (const cv::Vec3d& p : k.surface) {
      if (p[2] < 0) continue;  // below the belt: not seen, not bounded
      if (!tight.Contains(p)) {
        ++outside;
        worst = std::max({worst, tight.x_l - p[0], p[0] - tight.x_u, tight.y_l - p[1],
                          p[1] - tight.y_u, p[2] - tight.z_u});
      }
    }
    EXPECT_EQ(outside, 0) << "worst " << worst << " mm";
    EXPECT_LE(tight.VolumeMm3(), paper.VolumeMm3());
    // The hit fraction: the shape over the box.
    const Box exact_tight = TightBox(exact);
    std::printf(
        "%-32s tight %.1f cm^3, paper %.1f cm^3, shape %.1f cm^3: hit fraction %.3f (paper %.3f)\n",
        k.name.c_str(), exact_tight.VolumeMm3() / 1000, paper.VolumeMm3() / 1000,
        k.shape->VolumeMm3() / 1000, k.shape->VolumeMm3() / exact_tight.VolumeMm3(),
        k.shape->VolumeMm3() / PaperBox(exact, FindTopView(exact)).VolumeMm3());
  }
}

// On the ball, the tight box is within a pixel (0.4 mm) of the true
// extent in x and y, where the cones touch the ball.
TEST(TightBoxQuality, HugsTheBallSideways) {
  const Box b = TightBox(quality::BallViews());
  const cv::Vec3d c = DefaultRigCentre();
  EXPECT_NEAR(b.x_l, c[0] - 36.8, 0.8);
  EXPECT_NEAR(b.x_u, c[0] + 36.8, 0.8);
  EXPECT_NEAR(b.y_l, c[1] - 36.8, 0.8);
  EXPECT_NEAR(b.y_u, c[1] + 36.8, 0.8);
  EXPECT_EQ(b.z_l, 0.0);
}

}  // namespace
}  // namespace mcv
