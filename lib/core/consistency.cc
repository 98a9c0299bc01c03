// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers

#include "core/consistency.h"

#include "core/mask_extent.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace mcv {

namespace {

// One other view as the test sees it: its silhouette grown by the margin,
// over the rectangle the grown silhouette covers.
struct Grown {
  const Camera* camera = nullptr;
  bool distorted = false;
  double P[3][4] = {};   // K [R | t], for pinhole views
  cv::Mat mask;          // grown silhouette over rect
  cv::Mat grown_buffer;  // its storage, kept between sets
  cv::Rect rect;         // in image pixels
  cv::Rect silhouette;   // the silhouette's own bounding rectangle
};

// True when X is inside the grown silhouette of g, or outside g's image.
bool InsideGrown(const Grown& g, const cv::Vec3d& X) {
  double u, v;
  if (g.distorted) {
    cv::Point2d px;
    if (!g.camera->ImgFromWorld(X, &px)) return false;
    u = px.x;
    v = px.y;
  } else {
    const double z = g.P[2][0] * X[0] + g.P[2][1] * X[1] + g.P[2][2] * X[2] + g.P[2][3];
    if (!(z > 0)) return false;  // behind the camera: it could not see it
    u = (g.P[0][0] * X[0] + g.P[0][1] * X[1] + g.P[0][2] * X[2] + g.P[0][3]) / z;
    v = (g.P[1][0] * X[0] + g.P[1][1] * X[1] + g.P[1][2] * X[2] + g.P[1][3]) / z;
  }
  const double c = std::floor(u + 0.5), r = std::floor(v + 0.5);
  if (!(c >= 0 && r >= 0 && c < g.camera->width && r < g.camera->height)) return true;
  const int ci = static_cast<int>(c) - g.rect.x, ri = static_cast<int>(r) - g.rect.y;
  if (ci < 0 || ri < 0 || ci >= g.rect.width || ri >= g.rect.height) return false;
  return g.mask.at<uint8_t>(ri, ci) != 0;
}

// The part [s0, s1] of the ray inside the box; false when it misses it.
bool ClipToBox(const Ray& ray, const Box& box, double* s0, double* s1) {
  double lo = 0, hi = 1e300;
  const double l[3] = {box.x_l, box.y_l, box.z_l}, u[3] = {box.x_u, box.y_u, box.z_u};
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    if (std::abs(d) < 1e-15) {
      if (o < l[a] || o > u[a]) return false;
      continue;
    }
    double t0 = (l[a] - o) / d, t1 = (u[a] - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  if (!(hi > lo)) return false;
  *s0 = lo;
  *s1 = hi;
  return true;
}

// The steps 0 .. n-1 of a ray in bit-reversed order (0.5, 0.25, 0.75, ...
// of the segment): the same points, but a ray through the object usually
// meets the others' hull within its first few, since the object fills much
// of the box. Only the order of the tests changes, not their outcome.
const std::vector<int>& StepOrder(int n) {
  thread_local std::vector<int> order;
  thread_local int for_n = -1;
  if (for_n == n) return order;
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  order.clear();
  for (int k = 0; k < (1 << bits); ++k) {
    int r = 0;
    for (int b = 0; b < bits; ++b)
      if (k & (1 << b)) r |= 1 << (bits - 1 - b);
    if (r < n) order.push_back(r);
  }
  for_n = n;
  return order;
}

cv::Mat SquareKernel(int margin) {
  return cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin + 1, 2 * margin + 1));
}

}  // namespace

bool Disagrees(const ViewAgreement& agreement, const ConsistencyParams& params) {
  return agreement.tested > 0 && agreement.missed_fraction() > params.tolerance;
}

std::vector<ViewAgreement> CheckViewAgreement(const std::vector<View>& views, const Box& box,
                                              const ConsistencyParams& params, CancelFlag cancel) {
  std::vector<ViewAgreement> out(views.size());
  if (box.Empty() || params.samples <= 0 || params.steps <= 0) return out;
  const int margin = std::max(0, params.margin_px);
  // Each usable view's silhouette rectangle, grown silhouette, and pixels
  // well inside.
  // Kept between sets (one per calling thread): no allocation once warm.
  thread_local std::vector<Grown> grown;
  thread_local cv::Mat padded, inner_buffer;
  grown.resize(views.size());
  for (Grown& g : grown) {
    g.camera = nullptr;
    g.rect = g.silhouette = cv::Rect();
  }
  std::vector<bool> usable(views.size(), false);
  int usable_count = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    const View& v = views[i];
    if (v.mask.empty() || v.mask.type() != CV_8UC1 || v.mask.cols != v.camera.width ||
        v.mask.rows != v.camera.height)
      continue;
    const cv::Rect rect = MaskBoundingRect(v.mask);
    if (rect.area() == 0) continue;
    Grown& g = grown[i];
    g.silhouette = rect;
    g.camera = &v.camera;
    g.distorted = v.camera.HasDistortion();
    const cv::Matx33d KR = v.camera.K * v.camera.R;
    const cv::Vec3d Kt = v.camera.K * v.camera.t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) g.P[r][c] = KR(r, c);
      g.P[r][3] = Kt[r];
    }
    g.rect = cv::Rect(rect.x - margin, rect.y - margin, rect.width + 2 * margin,
                      rect.height + 2 * margin) &
             cv::Rect(0, 0, v.mask.cols, v.mask.rows);
    if (margin > 0) cv::dilate(v.mask(g.rect), g.grown_buffer, SquareKernel(margin));
    else v.mask(g.rect).copyTo(g.grown_buffer);
    g.mask = g.grown_buffer;
    usable[i] = true;
    ++usable_count;
  }
  if (usable_count < 2) return out;

  for (size_t i = 0; i < views.size(); ++i) {
    if (!usable[i]) continue;
    ThrowIfCancelled(cancel);
    const View& v = views[i];
    const cv::Rect rect = grown[i].silhouette;
    // Pixels margin_px inside the outline (the silhouette itself when it is
    // too thin to have any), on a grid of about `samples` of them.
    cv::Mat inner;
    if (margin > 0) {
      cv::copyMakeBorder(v.mask(rect), padded, margin, margin, margin, margin, cv::BORDER_CONSTANT,
                         0);
      cv::erode(padded, inner_buffer, SquareKernel(margin));
      inner = inner_buffer(cv::Rect(margin, margin, rect.width, rect.height));
    } else {
      inner = v.mask(rect);
    }
    int count = cv::countNonZero(inner);
    if (count == 0) {
      inner = v.mask(rect);
      count = cv::countNonZero(inner);
    }
    const int stride = std::max(
        1, static_cast<int>(std::floor(std::sqrt(double(count) / params.samples))));
    ViewAgreement& a = out[i];
    for (int r = (stride - 1) / 2; r < inner.rows; r += stride) {
      const uint8_t* row = inner.ptr<uint8_t>(r);
      for (int c = (stride - 1) / 2; c < inner.cols; c += stride) {
        if (!row[c]) continue;
        ++a.tested;
        const Ray ray = v.camera.WorldRayFromImg(cv::Point2d(c + rect.x, r + rect.y));
        double s0, s1;
        bool met = false;
        if (ClipToBox(ray, box, &s0, &s1)) {
          const double ds = (s1 - s0) / params.steps;
          for (int k : StepOrder(params.steps)) {
            if (met) break;
            const cv::Vec3d X = ray.At(s0 + (k + 0.5) * ds);
            bool all = true;
            for (size_t j = 0; j < views.size() && all; ++j)
              if (j != i && usable[j] && !InsideGrown(grown[j], X)) all = false;
            met = all;
          }
        }
        if (!met) ++a.missed;
      }
    }
  }
  return out;
}

}  // namespace mcv
