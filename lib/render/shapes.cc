#include "render/shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace mcv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

cv::Vec3d Normalized(const cv::Vec3d& v) {
  const double n = cv::norm(v);
  return n > 0 ? v / n : v;
}

std::string Vec3String(const cv::Vec3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v[0], v[1], v[2]);
  return buf;
}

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
    const cv::Vec3d q(r.direction[0] / abc_[0], r.direction[1] / abc_[1],
                      r.direction[2] / abc_[2]);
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

// --------------------------------------------------------------------- mesh

struct BvhNode {
  Aabb box;
  int left = -1, right = -1;  // children (inner node)
  int first = 0, count = 0;   // triangle range (leaf when count > 0)
};

struct TriangleHit {
  double t, u, v;
  bool degenerate;  // near an edge or vertex, or nearly parallel
};

// A closed mesh in its object frame, ready for ray queries: each
// triangle's vertex and edges, the vertex normals, and a bounding volume
// hierarchy over the triangles. Built once per mesh; MeshShape places it by
// a pose, and the shapes moved from it share it.
class MeshBvh {
 public:
  explicit MeshBvh(TriangleMesh mesh) : mesh_(std::move(mesh)) {
    if (mesh_.triangles.empty()) throw std::invalid_argument("mesh has no triangles");
    const int nv = static_cast<int>(mesh_.vertices.size());
    for (const auto& tri : mesh_.triangles)
      for (int k = 0; k < 3; ++k)
        if (tri[k] < 0 || tri[k] >= nv)
          throw std::invalid_argument("mesh triangle index out of range");
    if (!mesh_.IsClosed())
      throw std::invalid_argument("mesh is not closed (an edge is not shared by exactly two "
                                  "consistently oriented triangles)");
    volume_ = mesh_.VolumeMm3();
    if (volume_ < 0) {  // inside out: flip every triangle
      for (auto& tri : mesh_.triangles) std::swap(tri[1], tri[2]);
      volume_ = -volume_;
    }
    PrepareTriangles();
    BuildBvh();
    const cv::Vec3d ext = nodes_[0].box.hi - nodes_[0].box.lo;
    scale_ = std::max({ext[0], ext[1], ext[2], 1e-9});
    sphere_centre_ = 0.5 * (nodes_[0].box.lo + nodes_[0].box.hi);
    sphere_radius_ = 0;
    for (const auto& v : mesh_.vertices)
      sphere_radius_ = std::max(sphere_radius_, cv::norm(v - sphere_centre_));
  }

  const std::vector<cv::Vec3d>& vertices() const { return mesh_.vertices; }
  size_t triangle_count() const { return mesh_.triangles.size(); }
  double volume() const { return volume_; }
  const Aabb& box() const { return nodes_[0].box; }  // object frame
  const cv::Vec3d& sphere_centre() const { return sphere_centre_; }  // object frame
  double sphere_radius() const { return sphere_radius_; }

  // Smooth normal by barycentric interpolation, or the face normal where
  // the surface has a crease (vertex normals far from the face normal).
  cv::Vec3d ShadingNormal(int tri, double u, double v) const {
    const auto& t = mesh_.triangles[tri];
    const cv::Vec3d& fn = tris_[tri].n;
    const cv::Vec3d &n0 = vertex_normals_[t[0]], &n1 = vertex_normals_[t[1]],
                    &n2 = vertex_normals_[t[2]];
    const double crease = 0.7;  // cos 45 degrees
    if (n0.dot(fn) < crease || n1.dot(fn) < crease || n2.dot(fn) < crease) return fn;
    return Normalized((1 - u - v) * n0 + u * n1 + v * n2);
  }

  // Calls fn(triangle, hit) for every hit with s_min < t < *s_max; fn
  // returns false to stop. When s_max_live is given, it is re-read during
  // the traversal so a nearest-hit search prunes as it improves.
  template <typename Fn>
  void ForEachHit(const Ray& r, double s_min, double s_max, const Fn& fn,
                  const double* s_max_live = nullptr) const {
    const cv::Vec3d inv(1.0 / r.direction[0], 1.0 / r.direction[1], 1.0 / r.direction[2]);
    auto overlaps = [&](const Aabb& box, double lo, double hi) {
      for (int k = 0; k < 3; ++k) {
        double t0 = (box.lo[k] - r.origin[k]) * inv[k], t1 = (box.hi[k] - r.origin[k]) * inv[k];
        if (t0 > t1) std::swap(t0, t1);
        // NaN (0 * inf: origin on a slab plane, ray parallel) keeps the
        // node, which is conservative.
        if (t0 > lo) lo = t0;
        if (t1 < hi) hi = t1;
        if (lo > hi) return false;
      }
      return true;
    };
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const BvhNode& node = nodes_[stack[--top]];
      if (!overlaps(node.box, s_min, s_max_live ? *s_max_live : s_max)) continue;
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          TriangleHit h;
          if (!HitTriangle(tris_[i], r, &h)) continue;
          const double limit = s_max_live ? *s_max_live : s_max;
          if (h.t <= s_min || h.t >= limit) continue;
          if (!fn(i, h)) return;
        }
      } else {
        if (top + 2 > 64) continue;  // cannot happen for a median-split tree
        stack[top++] = node.right;
        stack[top++] = node.left;
      }
    }
  }

 private:
  struct Tri {
    cv::Vec3d v0, e1, e2, n;  // n: unit face normal
  };

  void PrepareTriangles() {
    tris_.resize(mesh_.triangles.size());
    vertex_normals_.assign(mesh_.vertices.size(), cv::Vec3d(0, 0, 0));
    for (size_t i = 0; i < mesh_.triangles.size(); ++i) {
      const auto& t = mesh_.triangles[i];
      const cv::Vec3d& a = mesh_.vertices[t[0]];
      Tri& tri = tris_[i];
      tri.v0 = a;
      tri.e1 = mesh_.vertices[t[1]] - a;
      tri.e2 = mesh_.vertices[t[2]] - a;
      const cv::Vec3d area_n = tri.e1.cross(tri.e2);  // |.| = twice the area
      tri.n = Normalized(area_n);
      for (int k = 0; k < 3; ++k) vertex_normals_[t[k]] += area_n;
    }
    for (auto& n : vertex_normals_) n = Normalized(n);
  }

  void BuildBvh() {
    const int n = static_cast<int>(tris_.size());
    order_.resize(n);
    centroids_.resize(n);
    tri_boxes_.resize(n);
    for (int i = 0; i < n; ++i) {
      order_[i] = i;
      const Tri& t = tris_[i];
      const cv::Vec3d b = t.v0 + t.e1, c = t.v0 + t.e2;
      Aabb box{t.v0, t.v0};
      for (const cv::Vec3d& p : {b, c})
        for (int k = 0; k < 3; ++k)
          box.lo[k] = std::min(box.lo[k], p[k]), box.hi[k] = std::max(box.hi[k], p[k]);
      tri_boxes_[i] = box;
      centroids_[i] = (t.v0 + b + c) / 3.0;
    }
    nodes_.reserve(2 * n / kLeafSize + 2);
    nodes_.emplace_back();
    Build(0, 0, n);
    // Reorder triangles to leaf order so leaves index contiguous ranges.
    std::vector<Tri> tris(n);
    std::vector<cv::Vec3i> triangles(n);
    for (int i = 0; i < n; ++i) tris[i] = tris_[order_[i]], triangles[i] = mesh_.triangles[order_[i]];
    tris_.swap(tris);
    mesh_.triangles.swap(triangles);
    order_.clear();
    centroids_.clear();
    tri_boxes_.clear();
  }

  void Build(int node, int first, int count) {
    Aabb box = tri_boxes_[order_[first]];
    Aabb cbox{centroids_[order_[first]], centroids_[order_[first]]};
    for (int i = first; i < first + count; ++i) {
      const Aabb& b = tri_boxes_[order_[i]];
      const cv::Vec3d& c = centroids_[order_[i]];
      for (int k = 0; k < 3; ++k) {
        box.lo[k] = std::min(box.lo[k], b.lo[k]), box.hi[k] = std::max(box.hi[k], b.hi[k]);
        cbox.lo[k] = std::min(cbox.lo[k], c[k]), cbox.hi[k] = std::max(cbox.hi[k], c[k]);
      }
    }
    nodes_[node].box = box;
    const cv::Vec3d ext = cbox.hi - cbox.lo;
    const int axis = ext[0] >= ext[1] && ext[0] >= ext[2] ? 0 : (ext[1] >= ext[2] ? 1 : 2);
    if (count <= kLeafSize || ext[axis] <= 0) {
      nodes_[node].first = first;
      nodes_[node].count = count;
      return;
    }
    const int mid = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                     [&](int a, int b) { return centroids_[a][axis] < centroids_[b][axis]; });
    const int left = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[node].left = left;
    nodes_[node].right = left + 1;
    Build(left, first, mid - first);
    Build(left + 1, mid, first + count - mid);
  }

  // Moller-Trumbore, edges inclusive (no cracks between neighbours).
  bool HitTriangle(const Tri& tri, const Ray& r, TriangleHit* h) const {
    const cv::Vec3d pvec = r.direction.cross(tri.e2);
    const double det = tri.e1.dot(pvec);
    const double scale = cv::norm(tri.e1) * cv::norm(tri.e2) + 1e-300;
    if (det == 0) return false;
    const double inv = 1.0 / det;
    const cv::Vec3d tvec = r.origin - tri.v0;
    const double u = tvec.dot(pvec) * inv;
    if (u < 0 || u > 1) return false;
    const cv::Vec3d qvec = tvec.cross(tri.e1);
    const double v = r.direction.dot(qvec) * inv;
    if (v < 0 || u + v > 1) return false;
    h->t = tri.e2.dot(qvec) * inv;
    h->u = u;
    h->v = v;
    const double eps = 1e-9;
    h->degenerate = std::fabs(det) < 1e-9 * scale || u < eps || v < eps || u + v > 1 - eps ||
                    std::fabs(h->t) < 1e-12 * scale_;
    return true;
  }

  static constexpr int kLeafSize = 4;
  TriangleMesh mesh_;
  std::vector<Tri> tris_;
  std::vector<cv::Vec3d> vertex_normals_;
  std::vector<BvhNode> nodes_;
  std::vector<int> order_;
  std::vector<cv::Vec3d> centroids_;
  std::vector<Aabb> tri_boxes_;
  double volume_ = 0;
  double scale_ = 1;
  cv::Vec3d sphere_centre_;  // object frame
  double sphere_radius_ = 0;
};

class MeshShape : public Shape {
 public:
  MeshShape(const Pose& pose, std::shared_ptr<const MeshBvh> bvh)
      : pose_(pose), bvh_(std::move(bvh)) {
    cv::Vec3d lo(kInf, kInf, kInf), hi(-kInf, -kInf, -kInf);
    for (const auto& v : bvh_->vertices()) {
      const cv::Vec3d w = pose_.WorldFromObject(v);
      for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], w[i]), hi[i] = std::max(hi[i], w[i]);
    }
    bounds_ = Aabb{lo, hi};
  }

  bool Inside(const cv::Vec3d& x_world) const override {
    const cv::Vec3d p = pose_.ObjectFromWorld(x_world);
    if (!bvh_->box().Contains(p)) return false;
    // Ray parity along a few fixed, "irrational" directions; a direction
    // whose ray passes near an edge or vertex (where a crossing could be
    // counted twice or missed) is rejected and the next one tried.
    static const cv::Vec3d kDirections[] = {
        Normalized(cv::Vec3d(0.5377, 0.8136, 0.2214)),
        Normalized(cv::Vec3d(-0.3187, 0.1553, 0.9350)),
        Normalized(cv::Vec3d(0.7123, -0.6011, -0.3623)),
        Normalized(cv::Vec3d(-0.8821, -0.2918, 0.3697)),
        Normalized(cv::Vec3d(0.1027, -0.9466, 0.3055)),
        Normalized(cv::Vec3d(-0.4401, 0.6633, -0.6053)),
        Normalized(cv::Vec3d(0.9132, 0.2741, -0.3014)),
    };
    int votes_inside = 0, votes = 0;
    for (const auto& d : kDirections) {
      int crossings = 0;
      bool degenerate = false;
      bvh_->ForEachHit(Ray{p, d}, 0.0, kInf, [&](int, const TriangleHit& h) {
        if (h.degenerate) degenerate = true;
        ++crossings;
        return true;
      });
      const bool inside = crossings % 2 == 1;
      if (!degenerate) return inside;
      votes_inside += inside;
      ++votes;
    }
    return 2 * votes_inside > votes;
  }

  bool Intersect(const Ray& ray, double s_min, double* s, cv::Vec3d* normal) const override {
    const Ray r = pose_.ObjectFromWorld(ray);
    double best = kInf;
    int best_tri = -1;
    double bu = 0, bv = 0;
    bvh_->ForEachHit(r, s_min, kInf,
                     [&](int tri, const TriangleHit& h) {
                       if (h.t < best) best = h.t, best_tri = tri, bu = h.u, bv = h.v;
                       return true;
                     },
                     &best);
    if (best_tri < 0) return false;
    *s = best;
    if (normal) *normal = pose_.R * bvh_->ShadingNormal(best_tri, bu, bv);
    return true;
  }

  bool HitsSegment(const Ray& ray, double s_min, double s_max) const override {
    const Ray r = pose_.ObjectFromWorld(ray);
    bool hit = false;
    bvh_->ForEachHit(r, s_min, s_max, [&](int, const TriangleHit&) {
      hit = true;
      return false;  // any hit will do
    });
    return hit;
  }

  Aabb Bounds() const override { return bounds_; }
  double VolumeMm3() const override { return bvh_->volume(); }
  void BoundingSphere(cv::Vec3d* centre, double* radius) const override {
    *centre = pose_.WorldFromObject(bvh_->sphere_centre());
    *radius = bvh_->sphere_radius();
  }
  std::string Describe() const override {
    return "mesh of " + std::to_string(bvh_->triangle_count()) + " triangles at " +
           Vec3String(pose_.t);
  }
  std::unique_ptr<Shape> MovedTo(const cv::Vec3d& origin) const override {
    Pose pose = pose_;
    pose.t = origin;
    return std::make_unique<MeshShape>(pose, bvh_);
  }

 private:
  Pose pose_;
  std::shared_ptr<const MeshBvh> bvh_;
  Aabb bounds_;
};

// ------------------------------------------------------------- mesh files

std::string Lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  if (line > 0) throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
  throw std::runtime_error(path + ": " + what);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open mesh file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool ParseDouble(const std::string& tok, double* out) {
  if (tok.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size() && std::isfinite(*out);
}

TriangleMesh LoadObj(const std::string& path, const std::string& text) {
  TriangleMesh mesh;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      cv::Vec3d v;
      std::string tok;
      for (int k = 0; k < 3; ++k)
        if (!(ls >> tok) || !ParseDouble(tok, &v[k]))
          Fail(path, line_no, "malformed vertex (expected \"v x y z\")");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        const std::string first = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        const long i = std::strtol(first.c_str(), &end, 10);
        if (first.empty() || *end != '\0' || i == 0)
          Fail(path, line_no, "malformed face index \"" + tok + "\"");
        const long n = static_cast<long>(mesh.vertices.size());
        const long zero_based = i > 0 ? i - 1 : n + i;
        if (zero_based < 0 || zero_based >= n)
          Fail(path, line_no, "face index " + std::to_string(i) + " out of range (" +
                                  std::to_string(n) + " vertices so far)");
        idx.push_back(static_cast<int>(zero_based));
      }
      if (idx.size() < 3) Fail(path, line_no, "face with fewer than 3 vertices");
      for (size_t k = 1; k + 1 < idx.size(); ++k)  // fan triangulation
        mesh.triangles.emplace_back(idx[0], idx[k], idx[k + 1]);
    }
    // vt, vn, o, g, s, usemtl, mtllib, l, ...: not needed for a solid.
  }
  if (mesh.triangles.empty()) Fail(path, 0, "no faces in OBJ file");
  return mesh;
}

struct VertexWelder {
  std::map<std::array<double, 3>, int> index;
  TriangleMesh* mesh;
  int Add(const cv::Vec3d& v) {
    const std::array<double, 3> key{v[0], v[1], v[2]};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const int i = static_cast<int>(mesh->vertices.size());
    mesh->vertices.push_back(v);
    index.emplace(key, i);
    return i;
  }
};

TriangleMesh LoadStl(const std::string& path, const std::string& data) {
  TriangleMesh mesh;
  VertexWelder weld{{}, &mesh};
  uint32_t n = 0;
  if (data.size() >= 84) std::memcpy(&n, data.data() + 80, 4);
  if (data.size() >= 84 && data.size() == 84 + 50ull * n) {
    for (uint32_t f = 0; f < n; ++f) {
      const char* rec = data.data() + 84 + 50ull * f;
      int ids[3];
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 + 12 * k, 12);
        for (float c : xyz)
          if (!std::isfinite(c)) Fail(path, 0, "non-finite vertex in facet " + std::to_string(f));
        ids[k] = weld.Add(cv::Vec3d(xyz[0], xyz[1], xyz[2]));
      }
      if (ids[0] != ids[1] && ids[1] != ids[2] && ids[0] != ids[2])
        mesh.triangles.emplace_back(ids[0], ids[1], ids[2]);
    }
    if (mesh.triangles.empty()) Fail(path, 0, "binary STL without facets");
    return mesh;
  }
  std::istringstream in(data);
  std::string line;
  int line_no = 0;
  bool seen_solid = false;
  std::vector<int> facet;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    tag = Lower(tag);
    if (!seen_solid) {
      if (tag != "solid")
        Fail(path, line_no, "neither a binary STL (size does not match the facet count) nor an "
                            "ASCII STL (no \"solid\")");
      seen_solid = true;
    } else if (tag == "vertex") {
      cv::Vec3d v;
      std::string tok;
      for (int k = 0; k < 3; ++k)
        if (!(ls >> tok) || !ParseDouble(tok, &v[k]))
          Fail(path, line_no, "malformed vertex (expected \"vertex x y z\")");
      facet.push_back(weld.Add(v));
    } else if (tag == "endfacet") {
      if (facet.size() != 3) Fail(path, line_no, "facet without exactly 3 vertices");
      if (facet[0] != facet[1] && facet[1] != facet[2] && facet[0] != facet[2])
        mesh.triangles.emplace_back(facet[0], facet[1], facet[2]);
      facet.clear();
    } else if (tag == "facet") {
      if (!facet.empty()) Fail(path, line_no, "facet inside a facet");
    }
  }
  if (!facet.empty()) Fail(path, line_no, "truncated facet at end of file");
  if (mesh.triangles.empty()) Fail(path, 0, "no facets in STL file");
  return mesh;
}

// Orients a closed mesh outward (positive divergence-theorem volume).
void OrientOutward(TriangleMesh* mesh) {
  if (mesh->VolumeMm3() < 0)
    for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
}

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

Pose Pose::FromYawRollPitch(double yaw_deg, double roll_deg, double pitch_deg,
                            const cv::Vec3d& t) {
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

double TriangleMesh::VolumeMm3() const {
  if (vertices.empty()) return 0;
  // Signed tetrahedra against a reference point near the mesh keep the sum
  // well conditioned for meshes far from the origin.
  const cv::Vec3d ref = vertices[0];
  double six_v = 0;
  for (const auto& t : triangles) {
    const cv::Vec3d a = vertices[t[0]] - ref, b = vertices[t[1]] - ref, c = vertices[t[2]] - ref;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

bool TriangleMesh::IsClosed() const {
  if (triangles.empty()) return false;
  // Every directed edge exactly once, and its reverse exactly once: each
  // edge is shared by two triangles of consistent orientation.
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(triangles.size() * 3);
  auto key = [](int a, int b) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
  };
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) return false;
      if (++directed[key(a, b)] > 1) return false;
    }
  for (const auto& [k, count] : directed) {
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
    if (directed.find(key(b, a)) == directed.end()) return false;
  }
  return true;
}

TriangleMesh LoadMesh(const std::string& path) {
  const std::string lower = Lower(path);
  if (EndsWith(lower, ".obj")) return LoadObj(path, ReadFile(path));
  if (EndsWith(lower, ".stl")) return LoadStl(path, ReadFile(path));
  Fail(path, 0, "unknown mesh format (expected a .obj or .stl file)");
}

void SaveMeshObj(const std::string& path, const TriangleMesh& mesh) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) Fail(path, 0, "cannot write mesh file");
  std::fprintf(f, "# gst-mcvolume mesh: %zu vertices, %zu triangles, mm\n", mesh.vertices.size(),
               mesh.triangles.size());
  for (const auto& v : mesh.vertices) std::fprintf(f, "v %.17g %.17g %.17g\n", v[0], v[1], v[2]);
  for (const auto& t : mesh.triangles) std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
  if (std::fclose(f) != 0) Fail(path, 0, "error writing mesh file");
}

void SaveMeshStl(const std::string& path, const TriangleMesh& mesh, bool binary) {
  FILE* f = std::fopen(path.c_str(), binary ? "wb" : "w");
  if (!f) Fail(path, 0, "cannot write mesh file");
  auto normal = [&](const cv::Vec3i& t) {
    return Normalized((mesh.vertices[t[1]] - mesh.vertices[t[0]])
                          .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]));
  };
  if (binary) {
    char header[80] = {0};
    std::snprintf(header, sizeof header, "gst-mcvolume binary STL, mm");
    std::fwrite(header, 1, 80, f);
    const uint32_t n = static_cast<uint32_t>(mesh.triangles.size());
    std::fwrite(&n, 4, 1, f);
    for (const auto& t : mesh.triangles) {
      float rec[12];
      const cv::Vec3d nn = normal(t);
      for (int k = 0; k < 3; ++k) rec[k] = static_cast<float>(nn[k]);
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) rec[3 + 3 * j + k] = static_cast<float>(mesh.vertices[t[j]][k]);
      const uint16_t attr = 0;
      std::fwrite(rec, 4, 12, f);
      std::fwrite(&attr, 2, 1, f);
    }
  } else {
    std::fprintf(f, "solid mcv\n");
    for (const auto& t : mesh.triangles) {
      const cv::Vec3d nn = normal(t);
      std::fprintf(f, "  facet normal %.9g %.9g %.9g\n    outer loop\n", nn[0], nn[1], nn[2]);
      for (int j = 0; j < 3; ++j) {
        const cv::Vec3d& v = mesh.vertices[t[j]];
        std::fprintf(f, "      vertex %.17g %.17g %.17g\n", v[0], v[1], v[2]);
      }
      std::fprintf(f, "    endloop\n  endfacet\n");
    }
    std::fprintf(f, "endsolid mcv\n");
  }
  if (std::fclose(f) != 0) Fail(path, 0, "error writing mesh file");
}

std::unique_ptr<Shape> MakeMesh(const Pose& pose, TriangleMesh mesh) {
  return std::make_unique<MeshShape>(pose, std::make_shared<const MeshBvh>(std::move(mesh)));
}

TriangleMesh MakeIcosphere(double radius, int subdivisions) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh mesh;
  mesh.vertices = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                   {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : mesh.vertices) v = Normalized(v);
  for (int level = 0; level < subdivisions; ++level) {
    std::unordered_map<uint64_t, int> midpoint;
    auto mid = [&](int a, int b) {
      const uint64_t k = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      auto it = midpoint.find(k);
      if (it != midpoint.end()) return it->second;
      const int i = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(Normalized(mesh.vertices[a] + mesh.vertices[b]));
      midpoint.emplace(k, i);
      return i;
    };
    std::vector<cv::Vec3i> next;
    next.reserve(mesh.triangles.size() * 4);
    for (const auto& t : mesh.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.emplace_back(t[0], ab, ca);
      next.emplace_back(t[1], bc, ab);
      next.emplace_back(t[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    mesh.triangles.swap(next);
  }
  for (auto& v : mesh.vertices) v *= radius;
  OrientOutward(&mesh);
  return mesh;
}

TriangleMesh MakeBumpyMesh(double radius, double amplitude, int subdivisions, uint32_t seed) {
  if (!(amplitude >= 0 && amplitude < 1))
    throw std::invalid_argument("bumpy mesh amplitude must be in [0, 1)");
  TriangleMesh mesh = MakeIcosphere(1.0, subdivisions);
  // f(u) = sum_k w_k cos(freq_k c_k . u + phase_k) / sum_k w_k, |f| <= 1.
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> uniform(0, 1);
  struct Lobe {
    cv::Vec3d c;
    double freq, phase, w;
  };
  std::vector<Lobe> lobes(6);
  double wsum = 0;
  for (auto& l : lobes) {
    l.c = Normalized(cv::Vec3d(normal(rng), normal(rng), normal(rng)));
    l.freq = 1.5 + 2.0 * uniform(rng);
    l.phase = 2 * kPi * uniform(rng);
    l.w = 0.5 + uniform(rng);
    wsum += l.w;
  }
  for (auto& v : mesh.vertices) {
    double f = 0;
    for (const auto& l : lobes) f += l.w * std::cos(l.freq * l.c.dot(v) + l.phase);
    v *= radius * (1 + amplitude * f / wsum);
  }
  OrientOutward(&mesh);
  return mesh;
}

TriangleMesh MakeDumbbellMesh(double half_length, double end_radius, double neck_radius,
                              int rings, int segments) {
  if (!(half_length > 0 && end_radius > 0 && neck_radius > 0 && rings >= 4 && segments >= 3))
    throw std::invalid_argument("bad dumbbell parameters");
  // Profile r(t) = sqrt(1 - t^2) (neck + k t^2), t = x / half_length in
  // [-1, 1]: neck_radius at the middle; k is found so that the largest
  // radius (near the ends) is end_radius.
  auto max_radius = [&](double k) {
    double m = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double t = i / 2000.0;
      m = std::max(m, std::sqrt(1 - t * t) * (neck_radius + k * t * t));
    }
    return m;
  };
  double k = 0;
  if (end_radius > neck_radius) {
    double lo = 0, hi = 1;
    while (max_radius(hi) < end_radius) hi *= 2;
    for (int it = 0; it < 100; ++it) {
      const double m = 0.5 * (lo + hi);
      (max_radius(m) < end_radius ? lo : hi) = m;
    }
    k = 0.5 * (lo + hi);
  }
  TriangleMesh mesh;
  mesh.vertices.emplace_back(-half_length, 0, 0);
  for (int i = 1; i < rings; ++i) {
    const double t = -std::cos(kPi * i / rings);  // denser near the poles
    const double r = std::sqrt(1 - t * t) * (neck_radius + k * t * t);
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      mesh.vertices.emplace_back(half_length * t, r * std::cos(phi), r * std::sin(phi));
    }
  }
  mesh.vertices.emplace_back(half_length, 0, 0);
  const int last = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring_vertex = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) mesh.triangles.emplace_back(0, ring_vertex(1, j + 1), ring_vertex(1, j));
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = ring_vertex(i, j), b = ring_vertex(i, j + 1), c = ring_vertex(i + 1, j),
                d = ring_vertex(i + 1, j + 1);
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  for (int j = 0; j < segments; ++j)
    mesh.triangles.emplace_back(last, ring_vertex(rings - 1, j), ring_vertex(rings - 1, j + 1));
  OrientOutward(&mesh);
  return mesh;
}

}  // namespace mcv
