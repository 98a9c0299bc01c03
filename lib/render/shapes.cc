// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The analytic solids (sphere, ellipsoid, superquadric), poses and boxes;
// meshes are in mesh.cc.
#include "render/shapes.h"

#include "render/shape_util.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mcv {
namespace {

// Smallest root of A s^2 + B s + C = 0 above s_min (A > 0); false if none.
bool NearestQuadraticRoot(double A, double B, double C, double s_min, double* s) {
  const double disc = B * B - 4 * A * C;
  if (disc < 0 || A <= 0) return false;
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  double s1 = q / A;
  double s2 = q != 0 ? C / q : s1;
  if (s1 > s2) std::swap(s1, s2);
  if (s1 > s_min) {
    *s = s1;
    return true;
  }
  if (s2 > s_min) {
    *s = s2;
    return true;
  }
  return false;
}

// Bracketed root of f on [a, b], f(a) and f(b) of opposite signs: the
// Illinois variant of regula falsi (superlinear, never leaves the bracket),
// with a bisection step whenever the bracket fails to halve.
template <typename F>
double BracketedRoot(const F& f, double a, double fa, double b, double fb, double tol) {
  int side = 0;
  double c = a;
  for (int it = 0; it < 200; ++it) {
    const double width = std::fabs(b - a);
    if (width <= tol) break;
    c = (a * fb - b * fa) / (fb - fa);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    const double fc = f(c);
    if (fc == 0) return c;
    if ((fc > 0) == (fb > 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
    if (it % 4 == 3 && std::fabs(b - a) > 0.5 * width) {  // slow progress: bisect
      const double m = 0.5 * (a + b);
      const double fm = f(m);
      if (fm == 0) return m;
      if ((fm > 0) == (fb > 0)) {
        b = m;
        fb = fm;
      } else {
        a = m;
        fa = fm;
      }
      side = 0;
    }
  }
  return 0.5 * (a + b);
}

// ---------------------------------------------------------------- ellipsoid

class EllipsoidShape : public Shape {
 public:
  EllipsoidShape(const Pose& pose, const cv::Vec3d& semi_axes, bool is_sphere)
      : pose_(pose), abc_(semi_axes), is_sphere_(is_sphere) {
    if (!(semi_axes[0] > 0 && semi_axes[1] > 0 && semi_axes[2] > 0))
      throw std::invalid_argument("ellipsoid semi-axes must be positive, got " +
                                  Vec3String(semi_axes));
    // Exact bounds of a posed ellipsoid: half-extent along world axis i is
    // sqrt(sum_j (R_ij a_j)^2).
    cv::Vec3d half;
    for (int i = 0; i < 3; ++i) {
      double s = 0;
      for (int j = 0; j < 3; ++j) s += std::pow(pose_.R(i, j) * abc_[j], 2);
      half[i] = std::sqrt(s);
    }
    bounds_ = Aabb{pose_.t - half, pose_.t + half};
  }

  bool Inside(const cv::Vec3d& x_world) const override {
    const cv::Vec3d p = pose_.ObjectFromWorld(x_world);
    const cv::Vec3d q(p[0] / abc_[0], p[1] / abc_[1], p[2] / abc_[2]);
    return q.dot(q) <= 1.0;
  }

  bool Intersect(const Ray& ray, double s_min, double* s, cv::Vec3d* normal) const override {
    const Ray r = pose_.ObjectFromWorld(ray);
    const cv::Vec3d p(r.origin[0] / abc_[0], r.origin[1] / abc_[1], r.origin[2] / abc_[2]);
    const cv::Vec3d q(r.direction[0] / abc_[0], r.direction[1] / abc_[1], r.direction[2] / abc_[2]);
    double hit;
    if (!NearestQuadraticRoot(q.dot(q), 2 * p.dot(q), p.dot(p) - 1, s_min, &hit)) return false;
    *s = hit;
    if (normal) {
      const cv::Vec3d x = r.At(hit);
      const cv::Vec3d n_obj(x[0] / (abc_[0] * abc_[0]), x[1] / (abc_[1] * abc_[1]),
                            x[2] / (abc_[2] * abc_[2]));
      *normal = Normalized(pose_.R * n_obj);
    }
    return true;
  }

  Aabb Bounds() const override { return bounds_; }
  double VolumeMm3() const override { return 4.0 / 3.0 * kPi * abc_[0] * abc_[1] * abc_[2]; }
  void BoundingSphere(cv::Vec3d* centre, double* radius) const override {
    *centre = pose_.t;
    *radius = std::max({abc_[0], abc_[1], abc_[2]});
  }
  std::string Describe() const override {
    if (is_sphere_)
      return "sphere centre " + Vec3String(pose_.t) + " radius " + std::to_string(abc_[0]);
    return "ellipsoid centre " + Vec3String(pose_.t) + " semi-axes " + Vec3String(abc_);
  }
  std::unique_ptr<Shape> MovedTo(const cv::Vec3d& origin) const override {
    Pose pose = pose_;
    pose.t = origin;
    return std::make_unique<EllipsoidShape>(pose, abc_, is_sphere_);
  }

 private:
  Pose pose_;
  cv::Vec3d abc_;
  bool is_sphere_;
  Aabb bounds_;
};

// ------------------------------------------------------------- superquadric

class SuperquadricShape : public Shape {
 public:
  SuperquadricShape(const Pose& pose, const cv::Vec3d& semi_axes, double e1, double e2)
      : pose_(pose), abc_(semi_axes), e1_(e1), e2_(e2) {
    if (!(semi_axes[0] > 0 && semi_axes[1] > 0 && semi_axes[2] > 0))
      throw std::invalid_argument("superquadric semi-axes must be positive, got " +
                                  Vec3String(semi_axes));
    if (!(e1 >= 0.02 && e1 <= 4 && e2 >= 0.02 && e2 <= 4))
      throw std::invalid_argument("superquadric exponents must be in [0.02, 4], got " +
                                  std::to_string(e1) + ", " + std::to_string(e2));
    convex_ = e1 <= 2 && e2 <= 2;
    // Bounds: the posed object box (conservative; exact for the box limit).
    cv::Vec3d half;
    for (int i = 0; i < 3; ++i) {
      half[i] = 0;
      for (int j = 0; j < 3; ++j) half[i] += std::fabs(pose_.R(i, j)) * abc_[j];
    }
    bounds_ = Aabb{pose_.t - half, pose_.t + half};
    object_box_ = Aabb{-abc_ * (1 + 1e-12), abc_ * (1 + 1e-12)};
  }

  // The implicit function made homogeneous of degree 1, so that G <= 1 is
  // the solid and G is a (nested) norm, hence convex, for e1, e2 <= 2.
  double G(const cv::Vec3d& p, double e1, double e2) const {
    const double x = std::fabs(p[0] / abc_[0]);
    const double y = std::fabs(p[1] / abc_[1]);
    const double z = std::fabs(p[2] / abc_[2]);
    const double u = std::pow(x, 2 / e2) + std::pow(y, 2 / e2);
    const double w = std::pow(u, e2 / e1) + std::pow(z, 2 / e1);
    return std::pow(w, e1 / 2);
  }
  double G(const cv::Vec3d& p) const { return G(p, e1_, e2_); }

  bool Inside(const cv::Vec3d& x_world) const override {
    const cv::Vec3d p = pose_.ObjectFromWorld(x_world);
    if (!object_box_.Contains(p)) return false;
    return G(p) <= 1.0;
  }

  // Brackets the first crossing of a convex g (g < 0 inside) on [s0, s1],
  // where g(s1) >= 0 (the box face). Returns 0 when the ray misses, 1 for
  // an entry bracket (glo >= 0 > ghi), 2 when s0 is already inside (an exit
  // bracket, glo < 0 <= ghi). Golden-section search for an inside point,
  // stopped early once convexity proves g > 0 on the whole interval.
  template <typename F>
  static int ConvexBracket(const F& g, double s0, double s1, double tol, double* lo, double* glo,
                           double* hi, double* ghi) {
    const double g0 = g(s0);
    double g1 = g(s1);
    if (g1 < 0) g1 = 0;  // rounding at the box face
    if (g0 < 0) {
      *lo = s0, *glo = g0, *hi = s1, *ghi = g1;
      return 2;
    }
    auto line = [](double x0, double y0, double x1, double y1, double x) {
      return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    };
    const double phi = 0.5 * (std::sqrt(5.0) - 1);
    double a = s0, b = s1, ga = g0, gb = g1;
    double c = b - phi * (b - a), d = a + phi * (b - a);
    double gc = g(c), gd = g(d);
    for (int it = 0; it < 200; ++it) {
      if (gc < 0 || gd < 0) {
        // a is outside and before the inside point: the entry is between.
        *lo = a, *glo = ga;
        if (gc < 0) *hi = c, *ghi = gc;
        else *hi = d, *ghi = gd;
        return 1;
      }
      if (b - a <= tol || !(a < c && c < d && d < b)) return 0;
      // Lower bounds of a convex function from its chords: on [a, c] and
      // [d, b] the extension of chord (c, d); on [c, d] the larger of the
      // extensions of chords (a, c) and (d, b).
      double lb = std::min({gc, gd, line(c, gc, d, gd, a), line(c, gc, d, gd, b)});
      {
        auto upper = [&](double x) {
          return std::max(line(a, ga, c, gc, x), line(d, gd, b, gb, x));
        };
        double m = std::min(upper(c), upper(d));
        const double k1 = (gc - ga) / (c - a), k2 = (gb - gd) / (b - d);
        if (k1 != k2) {
          const double x = (gd - k2 * d - gc + k1 * c) / (k1 - k2);
          if (x > c && x < d) m = std::min(m, upper(x));
        }
        lb = std::min(lb, m);
      }
      if (lb > 0) return 0;  // proven miss
      if (gc < gd) {
        b = d, gb = gd, d = c, gd = gc;
        c = b - phi * (b - a);
        gc = g(c);
      } else {
        a = c, ga = gc, c = d, gc = gd;
        d = a + phi * (b - a);
        gd = g(d);
      }
    }
    return 0;
  }

  bool Intersect(const Ray& ray, double s_min, double* s, cv::Vec3d* normal) const override {
    const Ray r = pose_.ObjectFromWorld(ray);
    double s0 = s_min, s1 = kInf;
    if (!object_box_.ClipRay(r, &s0, &s1)) return false;
    // Nudge the lower end past s_min (the hit must be strictly beyond it).
    const double tol = 1e-10 * (abc_[0] + abc_[1] + abc_[2]) + 1e-12;
    if (s0 <= s_min) s0 = s_min + tol;
    if (s1 <= s0) return false;
    // The convex superquadric with exponents clamped to 2 contains this one
    // (G grows with the exponents), and is the solid itself when convex.
    const double ce1 = std::min(e1_, 2.0), ce2 = std::min(e2_, 2.0);
    auto g_hull = [&](double sp) { return G(r.At(sp), ce1, ce2) - 1.0; };
    double lo, glo, hi, ghi;
    const int kind = ConvexBracket(g_hull, s0, s1, tol, &lo, &glo, &hi, &ghi);
    if (kind == 0) return false;
    double root;
    auto g = [&](double sp) { return G(r.At(sp)) - 1.0; };
    if (convex_) {
      root = BracketedRoot(g, lo, glo, hi, ghi, tol);
    } else {
      // Non-convex (an exponent > 2): march over the hull's chord for the
      // first sign change of the true function, then refine.
      double enter = s0, exit = s1;
      if (kind == 1) {
        enter = BracketedRoot(g_hull, lo, glo, hi, ghi, tol);
        double g1 = g_hull(s1);
        exit = g1 >= 0 ? BracketedRoot(g_hull, hi, ghi, s1, g1, tol) : s1;
      } else {
        exit = BracketedRoot(g_hull, lo, glo, hi, ghi, tol);
      }
      enter = std::max(s0, enter - 4 * tol);
      exit = std::min(s1, exit + 4 * tol);
      // Steps of at most 1/64 of the smallest semi-axis (and at most 256).
      const double step = std::min({abc_[0], abc_[1], abc_[2]}) / 64;
      const int steps = std::clamp(static_cast<int>(std::ceil((exit - enter) / step)), 8, 256);
      double prev_s = enter, prev_g = g(enter);
      bool found = false;
      for (int i = 1; i <= steps && !found; ++i) {
        const double sp = enter + (exit - enter) * i / steps;
        const double gp = g(sp);
        if ((gp < 0) != (prev_g < 0)) {
          lo = prev_s, glo = prev_g, hi = sp, ghi = gp, found = true;
        }
        prev_s = sp, prev_g = gp;
      }
      if (!found) return false;
      root = BracketedRoot(g, lo, glo, hi, ghi, tol);
    }
    *s = root;
    if (normal) *normal = Normal(r.At(root));
    return true;
  }

  Aabb Bounds() const override { return bounds_; }
  double VolumeMm3() const override { return SuperquadricVolumeMm3(abc_, e1_, e2_); }
  void BoundingSphere(cv::Vec3d* centre, double* radius) const override {
    *centre = pose_.t;
    *radius = cv::norm(abc_);  // the object box's corner
  }
  std::string Describe() const override {
    return "superquadric centre " + Vec3String(pose_.t) + " semi-axes " + Vec3String(abc_) +
           " exponents (" + std::to_string(e1_) + ", " + std::to_string(e2_) + ")";
  }
  std::unique_ptr<Shape> MovedTo(const cv::Vec3d& origin) const override {
    Pose pose = pose_;
    pose.t = origin;
    return std::make_unique<SuperquadricShape>(pose, abc_, e1_, e2_);
  }

 private:
  // World-frame outward normal at an object-frame surface point: the
  // gradient of the implicit function (up to a positive factor 2/e1).
  cv::Vec3d Normal(const cv::Vec3d& p) const {
    const double tiny = 1e-12;
    const double x = std::max(std::fabs(p[0] / abc_[0]), tiny);
    const double y = std::max(std::fabs(p[1] / abc_[1]), tiny);
    const double z = std::max(std::fabs(p[2] / abc_[2]), tiny);
    const double u = std::max(std::pow(x, 2 / e2_) + std::pow(y, 2 / e2_), tiny);
    const double uf = std::pow(u, e2_ / e1_ - 1);
    cv::Vec3d n(std::copysign(uf * std::pow(x, 2 / e2_ - 1) / abc_[0], p[0]),
                std::copysign(uf * std::pow(y, 2 / e2_ - 1) / abc_[1], p[1]),
                std::copysign(std::pow(z, 2 / e1_ - 1) / abc_[2], p[2]));
    return Normalized(pose_.R * Normalized(n));
  }

  Pose pose_;
  cv::Vec3d abc_;
  double e1_, e2_;
  bool convex_;
  Aabb bounds_;
  Aabb object_box_;
};

}  // namespace

// ------------------------------------------------------------------ public

bool Shape::HitsSegment(const Ray& ray, double s_min, double s_max) const {
  double s;
  cv::Vec3d n;
  return Intersect(ray, s_min, &s, &n) && s < s_max;
}

void Shape::BoundingSphere(cv::Vec3d* centre, double* radius) const {
  const Aabb b = Bounds();
  *centre = 0.5 * (b.lo + b.hi);
  *radius = 0.5 * cv::norm(b.hi - b.lo);
}

bool Aabb::ClipRay(const Ray& ray, double* s_enter, double* s_exit) const {
  double a = *s_enter, b = *s_exit;
  for (int i = 0; i < 3; ++i) {
    const double d = ray.direction[i];
    const double o = ray.origin[i];
    if (d == 0) {
      if (o < lo[i] || o > hi[i]) return false;
      continue;
    }
    const double inv = 1.0 / d;
    double t0 = (lo[i] - o) * inv, t1 = (hi[i] - o) * inv;
    if (t0 > t1) std::swap(t0, t1);
    a = std::max(a, t0);
    b = std::min(b, t1);
    if (a > b) return false;
  }
  *s_enter = a;
  *s_exit = b;
  return true;
}

Pose Pose::FromYawRollPitch(double yaw_deg, double roll_deg, double pitch_deg, const cv::Vec3d& t) {
  const double y = yaw_deg * kPi / 180, r = roll_deg * kPi / 180, p = pitch_deg * kPi / 180;
  const cv::Matx33d Rz(std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1);
  const cv::Matx33d Rx(1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r));
  const cv::Matx33d Ry(std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p));
  Pose pose;
  pose.R = Rz * Rx * Ry;
  pose.t = t;
  return pose;
}

std::unique_ptr<Shape> MakeSphere(const cv::Vec3d& centre, double radius) {
  Pose pose;
  pose.t = centre;
  return std::make_unique<EllipsoidShape>(pose, cv::Vec3d(radius, radius, radius), true);
}

std::unique_ptr<Shape> MakeEllipsoid(const Pose& pose, const cv::Vec3d& semi_axes) {
  return std::make_unique<EllipsoidShape>(pose, semi_axes, false);
}

std::unique_ptr<Shape> MakeSuperquadric(const Pose& pose, const cv::Vec3d& semi_axes, double e1,
                                        double e2) {
  return std::make_unique<SuperquadricShape>(pose, semi_axes, e1, e2);
}

double SuperquadricVolumeMm3(const cv::Vec3d& semi_axes, double e1, double e2) {
  auto beta = [](double x, double y) {
    return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
  };
  return 2 * semi_axes[0] * semi_axes[1] * semi_axes[2] * e1 * e2 * beta(e1 / 2 + 1, e1) *
         beta(e2 / 2, e2 / 2);
}

}  // namespace mcv
