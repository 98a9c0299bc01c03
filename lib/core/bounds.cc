// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/bounds.h"

#include "core/lp.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace mcv {

namespace {

cv::Rect MaskRect(const View& view, int index) {
  if (view.mask.empty() || view.mask.type() != CV_8UC1)
    throw BoundsError("view " + std::to_string(index) +
                      ": mask missing or not 8-bit single-channel");
  const cv::Rect r = MaskBoundingRect(view.mask);
  if (r.area() == 0) throw BoundsError("view " + std::to_string(index) + ": empty silhouette");
  return r;
}

// Pixels of the silhouette's outer boundary, where the mask region (a union
// of pixel squares centred on integer coordinates) reaches furthest. Under an
// affine map (a pinhole camera) the convex hull's pixels suffice; under
// distortion every outer boundary pixel is kept, since the map bends lines.
// From the mask's extent: the hull of each row's first and last pixel (the
// hull of all pixels; those two are on the outer boundary), or the outer
// contours of the bounding rectangle alone. Leaves `pixels` empty when the
// silhouette is.
void OutlinePixels(const cv::Mat& mask, const MaskExtent& extent, bool hull_only,
                   std::vector<cv::Point>* pixels) {
  pixels->clear();
  if (extent.Empty()) return;
  if (hull_only) {
    thread_local std::vector<cv::Point> ends;
    ends.clear();
    for (int i = 0; i < extent.rect.height; ++i) {
      if (extent.first[i] < 0) continue;
      const int y = extent.rect.y + i;
      ends.emplace_back(extent.first[i], y);
      if (extent.last[i] != extent.first[i]) ends.emplace_back(extent.last[i], y);
    }
    // Sorted by row, then column: Andrew's monotone chain needs no sort.
    // Exact integer turns; collinear points dropped, as cv::convexHull does.
    auto turn = [](const cv::Point& o, const cv::Point& a, const cv::Point& b) {
      return int64_t(a.x - o.x) * (b.y - o.y) - int64_t(a.y - o.y) * (b.x - o.x);
    };
    std::vector<cv::Point>& hull = *pixels;
    if (ends.size() < 3) {
      hull = ends;
      return;
    }
    hull.resize(2 * ends.size());
    size_t k = 0;
    for (size_t i = 0; i < ends.size(); ++i) {
      while (k >= 2 && turn(hull[k - 2], hull[k - 1], ends[i]) <= 0) --k;
      hull[k++] = ends[i];
    }
    for (size_t i = ends.size() - 1, lower = k + 1; i-- > 0;) {
      while (k >= lower && turn(hull[k - 2], hull[k - 1], ends[i]) <= 0) --k;
      hull[k++] = ends[i];
    }
    hull.resize(k - 1);  // the last point is the first
    return;
  }
  thread_local std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask(extent.rect), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE,
                   extent.rect.tl());
  for (const auto& c : contours) pixels->insert(pixels->end(), c.begin(), c.end());
}

// The same traced over the whole frame (cv::findContours of the whole mask,
// then the hull of every contour point): the straightforward construction.
void OutlinePixelsWholeFrame(const cv::Mat& mask, bool hull_only, std::vector<cv::Point>* pixels) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL,
                   hull_only ? cv::CHAIN_APPROX_SIMPLE : cv::CHAIN_APPROX_NONE);
  std::vector<cv::Point> all;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  pixels->clear();
  if (all.empty()) return;
  if (hull_only) cv::convexHull(all, *pixels);
  else *pixels = all;
}

// Pixel -> undistorted normalized image coordinates.
cv::Point2d Normalized(const Camera& cam, const cv::Point2d& px) {
  const cv::Vec3d d = cam.CamFromImg(px);
  return {d[0], d[1]};
}

// Outward normals of the support lines taken for one silhouette: the edge
// normals of the convex hull of its corner points (the exact convex cone)
// when the hull is small, else `fallback` evenly spaced directions; and the
// eight octagon directions always.
// Into *dirs (its buffer, and this thread's scratch, kept between sets).
void SupportDirections(const std::vector<cv::Point2d>& pts, int fallback,
                       std::vector<cv::Point2d>* dirs_out) {
  std::vector<cv::Point2d>& dirs = *dirs_out;
  dirs.clear();
  for (int k = 0; k < 8; ++k) dirs.emplace_back(std::cos(k * CV_PI / 4), std::sin(k * CV_PI / 4));
  thread_local std::vector<cv::Point2f> f;
  thread_local std::vector<int> hull;
  f.assign(pts.begin(), pts.end());
  hull.clear();
  if (f.size() >= 3) cv::convexHull(f, hull, false, false);
  if (hull.size() >= 3 && hull.size() <= 256) {
    cv::Point2d centroid(0, 0);
    for (int i : hull) centroid += pts[i];
    centroid *= 1.0 / hull.size();
    for (size_t i = 0; i < hull.size(); ++i) {
      const cv::Point2d a = pts[hull[i]], b = pts[hull[(i + 1) % hull.size()]];
      cv::Point2d n(b.y - a.y, a.x - b.x);
      const double len = std::hypot(n.x, n.y);
      if (len < 1e-12) continue;
      n *= 1.0 / len;
      if (n.dot(a - centroid) < 0) n = -n;  // outwards
      dirs.push_back(n);
    }
  } else {
    for (int k = 0; k < fallback; ++k)
      dirs.emplace_back(std::cos(2 * k * CV_PI / fallback), std::sin(2 * k * CV_PI / fallback));
  }
}

// max over the n points of a x + b y: the same products, sums and maxima
// as the plain loop (SSE2 without FMA rounds each exactly as it does), two
// points per lane pair.
double Support(const cv::Point2d* pts, size_t n, double a, double b) {
  double h = -std::numeric_limits<double>::infinity();
  size_t i = 0;
#ifdef __SSE2__
  static_assert(sizeof(cv::Point2d) == 2 * sizeof(double), "Point2d is x, y");
  const double* p = &pts[0].x;
  const __m128d va = _mm_set1_pd(a), vb = _mm_set1_pd(b);
  __m128d h01 = _mm_set1_pd(h), h23 = h01;
  for (; i + 4 <= n; i += 4) {
    const __m128d p0 = _mm_loadu_pd(p + 2 * i), p1 = _mm_loadu_pd(p + 2 * i + 2);
    const __m128d p2 = _mm_loadu_pd(p + 2 * i + 4), p3 = _mm_loadu_pd(p + 2 * i + 6);
    const __m128d v01 = _mm_add_pd(_mm_mul_pd(va, _mm_unpacklo_pd(p0, p1)),
                                   _mm_mul_pd(vb, _mm_unpackhi_pd(p0, p1)));
    const __m128d v23 = _mm_add_pd(_mm_mul_pd(va, _mm_unpacklo_pd(p2, p3)),
                                   _mm_mul_pd(vb, _mm_unpackhi_pd(p2, p3)));
    // max(v, h) keeps h where v is NaN, as std::max(h, v) does.
    h01 = _mm_max_pd(v01, h01);
    h23 = _mm_max_pd(v23, h23);
  }
  alignas(16) double lanes[4];
  _mm_store_pd(lanes, h01);
  _mm_store_pd(lanes + 2, h23);
  for (double l : lanes) h = std::max(h, l);
#endif
  for (; i < n; ++i) h = std::max(h, a * pts[i].x + b * pts[i].y);
  return h;
}

// Half-spaces whose intersection is a cone containing the silhouette's
// cone: support lines a x + b y <= h in normalized coordinates (h the exact
// maximum over the silhouette's pixel corners, computed in double whatever
// chose the direction) become a X_c + b Y_c - h Z_c <= 0 in the camera frame,
// plus Z_c >= 0. `octagon_only` keeps the eight octagon directions.
// `extent` is the mask's (ScanMask), or null to trace the whole frame.
void AddSilhouetteCone(const View& view, const MaskExtent* extent, int index,
                       std::vector<HalfSpace>* octagon, std::vector<HalfSpace>* planes) {
  const Camera& cam = view.camera;
  thread_local std::vector<cv::Point> outline;
  if (extent) OutlinePixels(view.mask, *extent, !cam.HasDistortion(), &outline);
  else OutlinePixelsWholeFrame(view.mask, !cam.HasDistortion(), &outline);
  if (outline.empty()) throw BoundsError("view " + std::to_string(index) + ": empty silhouette");
  // The pixels' square corners, in normalized coordinates.
  thread_local std::vector<cv::Point2d> pts;
  pts.clear();
  pts.reserve(outline.size() * 4);
  for (const cv::Point& p : outline)
    for (double dx : {-0.5, 0.5})
      for (double dy : {-0.5, 0.5}) pts.push_back(Normalized(cam, {p.x + dx, p.y + dy}));
  // Slack for the curvature of a pixel edge under distortion: a pixel's
  // corners bound it exactly only for a pinhole camera.
  const double slack = cam.HasDistortion() ? 0.05 / std::min(cam.K(0, 0), cam.K(1, 1)) : 0.0;
  const cv::Matx33d Rt = cam.R.t();
  thread_local std::vector<cv::Point2d> dirs;
  SupportDirections(pts, 128, &dirs);
  for (size_t k = 0; k < dirs.size(); ++k) {
    const double a = dirs[k].x, b = dirs[k].y;
    const double h = Support(pts.data(), pts.size(), a, b) + slack;
    const cv::Vec3d n_cam(a, b, -h);
    const HalfSpace plane{Rt * n_cam, -n_cam.dot(cam.t)};
    planes->push_back(plane);
    if (k < 8) octagon->push_back(plane);  // the first eight: the octagon
  }
  const cv::Vec3d back(0, 0, -1);  // in front of the camera
  planes->push_back({Rt * back, -back.dot(cam.t)});
  octagon->push_back(planes->back());
}

// A far enclosure (100 m, the linear programs' far box) turns an unbounded
// intersection into a detectable one: a bound that reaches it means the
// views do not enclose the object.
constexpr double kFar = kLpFar;

// The half-spaces of the octagon cones and of the convex-hull cones, each
// with the belt and the far enclosure.
void ConePlanes(const std::vector<View>& views, const std::vector<MaskExtent>* extents,
                std::vector<HalfSpace>* octagon, std::vector<HalfSpace>* planes) {
  for (std::vector<HalfSpace>* set : {octagon, planes}) set->push_back({{0, 0, -1}, 0});  // z >= 0
  for (size_t i = 0; i < views.size(); ++i) {
    if (views[i].mask.empty() || views[i].mask.type() != CV_8UC1)
      throw BoundsError("view " + std::to_string(i) + ": mask missing or not 8-bit single-channel");
    AddSilhouetteCone(views[i], extents ? &(*extents)[i] : nullptr, static_cast<int>(i), octagon,
                      planes);
  }
  for (std::vector<HalfSpace>* set : {octagon, planes})
    for (int a = 0; a < 3; ++a)
      for (double s : {1.0, -1.0}) {
        cv::Vec3d n(0, 0, 0);
        n[a] = s;
        set->push_back({n, kFar});
      }
}

// Axis-aligned bounds of {x : n_i . x <= d_i} by enumerating its vertices
// (every feasible intersection of three planes): O(n^4), for the octagon
// cones only. Returns false when the polyhedron is empty.
bool VertexBounds(const std::vector<HalfSpace>& planes, cv::Vec3d* lo_out, cv::Vec3d* hi_out) {
  cv::Vec3d lo(kFar, kFar, kFar), hi(-kFar, -kFar, -kFar);
  bool any = false;
  const size_t n = planes.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const cv::Vec3d nij = planes[i].n.cross(planes[j].n);
      if (cv::norm(nij) < 1e-12) continue;
      for (size_t k = j + 1; k < n; ++k) {
        const double det = nij.dot(planes[k].n);
        if (std::abs(det) < 1e-12) continue;
        // Cramer's rule in cross-product form.
        const cv::Vec3d x = (planes[i].d * planes[j].n.cross(planes[k].n) +
                             planes[j].d * planes[k].n.cross(planes[i].n) + planes[k].d * nij) /
                            det;
        bool feasible = true;
        const double x_norm = cv::norm(x);
        for (size_t m = 0; m < n && feasible; ++m) {
          const double scale = 1e-9 * (1 + std::abs(planes[m].d) + x_norm);
          feasible = planes[m].n.dot(x) <= planes[m].d + scale;
        }
        if (!feasible) continue;
        any = true;
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], x[a]);
          hi[a] = std::max(hi[a], x[a]);
        }
      }
    }
  *lo_out = lo;
  *hi_out = hi;
  return any;
}

// How far x lies outside the plane, relative to the plane's scale (> 0:
// outside); x_norm is |x|, taken once per point.
double Violation(const HalfSpace& p, const cv::Vec3d& x, double x_norm) {
  return (p.n.dot(x) - p.d) / (1 + std::abs(p.d) + x_norm);
}

// max c . x over all `planes` by constraint generation: the linear program
// on a working set that starts as the octagon cones' planes and grows by the
// planes most violated at each optimum, until none is (a few rounds; each
// round's program has tens of constraints where the full one has hundreds).
// The bound is certified on the final working set, a subset of the planes,
// so it holds for all of them whether or not every round converged.
enum class MaxResult { kBound, kEmpty, kNone };
// `opencv_lp`: each round by cv::solveLP (the straightforward path) instead
// of SolveLpDual (core/lp.h).
MaxResult GeneratedMax(const std::vector<HalfSpace>& octagon, const std::vector<HalfSpace>& planes,
                       const cv::Vec3d& c, bool opencv_lp, cv::Vec3d* octagon_x, double* bound) {
  thread_local std::vector<HalfSpace> work;
  thread_local std::vector<char> in_work;
  thread_local std::vector<std::pair<double, size_t>> violated;
  work.assign(octagon.begin(), octagon.end());
  in_work.assign(planes.size(), 0);
  cv::Vec3d x;
  constexpr double kTol = 1e-10;
  constexpr int kRounds = 30, kAddPerRound = 24;
  for (int round = 0; round < kRounds; ++round) {
    bool infeasible = false;
    const bool solved = opencv_lp ? SolveLpOpenCv(work, c, &x, &infeasible)
                                  : SolveLpDual(work, c, &x, &infeasible);
    if (!solved) return infeasible ? MaxResult::kEmpty : MaxResult::kNone;
    if (round == 0) *octagon_x = x;
    violated.clear();
    const double x_norm = cv::norm(x);
    for (size_t i = 0; i < planes.size(); ++i) {
      if (in_work[i]) continue;
      const double v = Violation(planes[i], x, x_norm);
      if (v > kTol) violated.emplace_back(-v, i);
    }
    if (violated.empty()) break;
    const size_t add = std::min<size_t>(kAddPerRound, violated.size());
    std::partial_sort(violated.begin(), violated.begin() + add, violated.end());
    for (size_t k = 0; k < add; ++k) {
      in_work[violated[k].second] = 1;
      work.push_back(planes[violated[k].second]);
    }
  }
  return CertifyLpBound(work, c, x, bound) ? MaxResult::kBound : MaxResult::kNone;
}

}  // namespace

int FindTopView(const std::vector<View>& views) {
  int best = -1;
  double best_down = -2;
  for (size_t i = 0; i < views.size(); ++i) {
    const double down = -views[i].camera.ViewingDirection()[2];
    if (down > best_down) {
      best_down = down;
      best = static_cast<int>(i);
    }
  }
  return best;
}

Box PaperBox(const std::vector<View>& views, int top) {
  if (top < 0 || top >= static_cast<int>(views.size())) throw BoundsError("paper box: no top view");
  Box box;
  {
    const View& v = views[top];
    const cv::Rect r = MaskRect(v, top);
    // Outer edges of the rectangle's pixels, reprojected on the belt.
    const double u0 = r.x - 0.5, u1 = r.x + r.width - 0.5;
    const double v0 = r.y - 0.5, v1 = r.y + r.height - 0.5;
    box.x_l = box.y_l = std::numeric_limits<double>::infinity();
    box.x_u = box.y_u = -std::numeric_limits<double>::infinity();
    for (const cv::Point2d& px :
         {cv::Point2d(u0, v0), cv::Point2d(u1, v0), cv::Point2d(u0, v1), cv::Point2d(u1, v1)}) {
      cv::Vec3d hit;
      if (!IntersectPlane(v.camera.WorldRayFromImg(px), {0, 0, 1}, 0, &hit))
        throw BoundsError("paper box: the top view's rectangle does not reach the belt");
      box.x_l = std::min(box.x_l, hit[0]);
      box.x_u = std::max(box.x_u, hit[0]);
      box.y_l = std::min(box.y_l, hit[1]);
      box.y_u = std::max(box.y_u, hit[1]);
    }
  }
  box.z_l = 0;
  box.z_u = 0;
  bool found = false;
  for (int i = 0; i < static_cast<int>(views.size()); ++i) {
    if (i == top) continue;
    const View& v = views[i];
    const cv::Rect r = MaskRect(v, i);
    const cv::Point2d middle_top(r.x + 0.5 * (r.width - 1), r.y - 0.5);
    const Ray ray = v.camera.WorldRayFromImg(middle_top);
    // The face nearest to the camera along the ray: where the ray enters the
    // prism [x_l, x_u] x [y_l, y_u] (slab method on x and y).
    double s_enter = 0, s_exit = std::numeric_limits<double>::infinity();
    const double lo[2] = {box.x_l, box.y_l}, hi[2] = {box.x_u, box.y_u};
    bool hits = true;
    for (int axis = 0; axis < 2 && hits; ++axis) {
      const double o = ray.origin[axis], d = ray.direction[axis];
      if (std::abs(d) < 1e-15) {
        hits = o >= lo[axis] && o <= hi[axis];
        continue;
      }
      double s0 = (lo[axis] - o) / d, s1 = (hi[axis] - o) / d;
      if (s0 > s1) std::swap(s0, s1);
      s_enter = std::max(s_enter, s0);
      s_exit = std::min(s_exit, s1);
      hits = s_enter <= s_exit;
    }
    if (hits && s_enter > 0) {
      box.z_u = std::max(box.z_u, ray.At(s_enter)[2]);
      found = true;
    }
  }
  if (!found) throw BoundsError("paper box: no side view gives the height");
  return box;
}

namespace {

Box TightBoxOf(const std::vector<View>& views, const std::vector<MaskExtent>* extents,
               bool opencv_lp) {
  // Per axis and side: the octagon cones' extreme (the first round of the
  // constraint generation), which detects an unbounded or empty
  // intersection; then the convex-hull cones' certified bound. Where a bound
  // cannot be certified, the octagon cones' box by vertex enumeration (a
  // certain, slightly loose bound) is kept.
  thread_local std::vector<HalfSpace> octagon, planes;  // kept between sets
  octagon.clear();
  planes.clear();
  ConePlanes(views, extents, &octagon, &planes);
  cv::Vec3d lo, hi;
  bool have_vertex_box = false;
  auto vertex_box = [&]() {
    if (!have_vertex_box) {
      cv::Vec3d vlo, vhi;
      if (!VertexBounds(octagon, &vlo, &vhi)) return false;
      lo = vlo;
      hi = vhi;
      have_vertex_box = true;
    }
    return true;
  };
  double side[3][2];
  bool certified[3][2];
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? 1.0 : -1.0;
      cv::Vec3d c(0, 0, 0);
      c[a] = sign;
      cv::Vec3d octagon_x(0, 0, 0);
      double bound = 0;
      const MaxResult r = GeneratedMax(octagon, planes, c, opencv_lp, &octagon_x, &bound);
      if (r == MaxResult::kEmpty) return Box();  // the cones do not meet
      certified[a][s] = r == MaxResult::kBound;
      side[a][s] = sign * bound;
      if (std::abs(octagon_x[a]) > 0.999 * kFar)
        throw BoundsError("tight box: the views do not enclose the object (unbounded along axis " +
                          std::string(1, "xyz"[a]) + ")");
    }
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s)
      if (!certified[a][s]) {
        if (!vertex_box()) return Box();
        for (int b = 0; b < 3; ++b)
          if (hi[b] > 0.999 * kFar || lo[b] < -0.999 * kFar)
            throw BoundsError(
                "tight box: the views do not enclose the object (unbounded along "
                "axis " +
                std::string(1, "xyz"[b]) + ")");
      }
  if (!have_vertex_box) {
    lo = cv::Vec3d(-kFar, -kFar, -kFar);
    hi = cv::Vec3d(kFar, kFar, kFar);
  }
  for (int a = 0; a < 3; ++a) {
    if (certified[a][0]) hi[a] = std::min(hi[a], side[a][0]);
    if (certified[a][1]) lo[a] = std::max(lo[a], side[a][1]);
  }
  Box box;
  box.x_l = lo[0];
  box.x_u = hi[0];
  box.y_l = lo[1];
  box.y_u = hi[1];
  box.z_l = std::max(0.0, lo[2]);
  box.z_u = hi[2];
  return box;
}

}  // namespace

Box TightBox(const std::vector<View>& views, const std::vector<MaskExtent>& extents) {
  if (extents.size() != views.size())
    throw BoundsError("tight box: " + std::to_string(extents.size()) + " mask extents for " +
                      std::to_string(views.size()) + " views");
  for (size_t i = 0; i < views.size(); ++i)
    if (extents[i].size != views[i].mask.size())
      throw BoundsError("view " + std::to_string(i) + ": mask extent not taken of its mask");
  return TightBoxOf(views, &extents, false);
}

Box TightBox(const std::vector<View>& views) {
  thread_local std::vector<MaskExtent> extents;
  extents.resize(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    if (views[i].mask.empty() || views[i].mask.type() != CV_8UC1)
      throw BoundsError("view " + std::to_string(i) + ": mask missing or not 8-bit single-channel");
    ScanMask(views[i].mask, &extents[i]);
  }
  return TightBoxOf(views, &extents, false);
}

Box TightBoxWholeFrame(const std::vector<View>& views, bool opencv_lp) {
  return TightBoxOf(views, nullptr, opencv_lp);
}

}  // namespace mcv
