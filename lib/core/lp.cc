// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/lp.h"

#include <opencv2/core/optim.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace mcv {

// The linear program max c . x over {x : n_i . x <= d_i} (cv::solveLP, on
// z = x + kLpFar >= 0, which the far enclosure makes harmless). False when it
// fails; *infeasible when the planes have no common point.
bool SolveLpOpenCv(const std::vector<HalfSpace>& planes, const cv::Vec3d& c, cv::Vec3d* x_out,
                   bool* infeasible) {
  const int m = static_cast<int>(planes.size());
  cv::Mat constr(m, 4, CV_64F);
  for (int i = 0; i < m; ++i) {
    const cv::Vec3d& n = planes[i].n;
    double* row = constr.ptr<double>(i);
    for (int a = 0; a < 3; ++a) row[a] = n[a];
    row[3] = planes[i].d + kLpFar * (n[0] + n[1] + n[2]);
  }
  cv::Mat func = (cv::Mat_<double>(1, 3) << c[0], c[1], c[2]);
  cv::Mat z;
  int status;
  try {
    status = cv::solveLP(func, constr, z);
  } catch (const cv::Exception&) {
    return false;
  }
  if (status == cv::SOLVELP_UNFEASIBLE) {
    *infeasible = true;
    return false;
  }
  if (status != cv::SOLVELP_SINGLE && status != cv::SOLVELP_MULTI) return false;
  *x_out = cv::Vec3d(z.at<double>(0) - kLpFar, z.at<double>(1) - kLpFar, z.at<double>(2) - kLpFar);
  return true;
}

// The same linear program by the dual simplex method, three planes at a
// time (three unknowns): start at the far box's corner that maximizes c,
// whose three faces carry c with multipliers y >= 0; then, while some plane
// is violated at the basis' vertex, bring the most violated one in and let
// out the basis plane whose multiplier reaches zero first (y stays >= 0).
// No plane violated: the vertex is optimal. A violated plane that no basis
// plane can make room for: the planes have no common point. Each pivot is a
// 3x3 solve and one pass over the planes, with no cv::Mat and no threads.
bool SolveLpDual(const std::vector<HalfSpace>& planes, const cv::Vec3d& c, cv::Vec3d* x_out,
                 bool* infeasible) {
  const int m = static_cast<int>(planes.size());
  // Planes m .. m + 5: the far box, +x, -x, +y, -y, +z, -z.
  auto plane = [&](int i) {
    if (i < m) return planes[i];
    HalfSpace p{{0, 0, 0}, kLpFar};
    p.n[(i - m) / 2] = (i - m) % 2 ? -1.0 : 1.0;
    return p;
  };
  int basis[3];
  for (int a = 0; a < 3; ++a) basis[a] = m + 2 * a + (c[a] < 0 ? 1 : 0);
  constexpr double kTol = 1e-12;
  constexpr int kMaxPivots = 400;
  for (int pivot = 0; pivot < kMaxPivots; ++pivot) {
    cv::Matx33d A;
    cv::Vec3d d;
    for (int r = 0; r < 3; ++r) {
      const HalfSpace p = plane(basis[r]);
      for (int q = 0; q < 3; ++q) A(r, q) = p.n[q];
      d[r] = p.d;
    }
    bool ok = false;
    const cv::Matx33d A_inv = A.inv(cv::DECOMP_LU, &ok);
    if (!ok) return false;
    const cv::Vec3d x = A.solve(d, cv::DECOMP_LU);
    int enter = -1;
    double worst = kTol;
    const double x_norm = cv::norm(x);
    for (int i = 0; i < m + 6; ++i) {
      if (i == basis[0] || i == basis[1] || i == basis[2]) continue;
      const HalfSpace p = plane(i);
      const double v = (p.n.dot(x) - p.d) / (1 + std::abs(p.d) + x_norm);
      if (v > worst) {
        worst = v;
        enter = i;
      }
    }
    if (enter < 0) {
      *x_out = x;
      return true;
    }
    const cv::Matx33d A_inv_t = A_inv.t();
    const cv::Vec3d y = A_inv_t * c;               // c = A^T y
    const cv::Vec3d w = A_inv_t * plane(enter).n;  // n_enter = A^T w
    const double w_max = std::max({std::abs(w[0]), std::abs(w[1]), std::abs(w[2])});
    int leave = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k)
      if (w[k] > 1e-12 * w_max) {
        const double ratio = std::max(y[k], 0.0) / w[k];
        if (ratio < best) {
          best = ratio;
          leave = k;
        }
      }
    if (leave < 0) {
      *infeasible = true;
      return false;
    }
    basis[leave] = enter;
  }
  return false;
}

// An upper bound of c . x over {x : n_i . x <= d_i, |x_j| <= kLpFar} proved by
// a dual certificate: y >= 0 on three planes with sum y_i n_i = c + r gives
// c . x = sum y_i n_i . x - r . x <= sum y_i d_i + |r|_1 kLpFar for every
// feasible x (weak duality), whatever found the three planes: here the
// planes nearest to active at the linear program's optimum x. The bound holds
// for any superset of the planes too (its feasible set is smaller). Returns
// false when no certificate is found (the caller keeps its bound).
bool CertifyLpBound(const std::vector<HalfSpace>& planes, const cv::Vec3d& c, const cv::Vec3d& x,
                    double* bound) {
  const int m = static_cast<int>(planes.size());
  // The planes nearest to active at x, most active first.
  thread_local std::vector<std::pair<double, int>> slack;
  slack.clear();
  slack.reserve(m);
  const double x_norm = cv::norm(x);
  for (int i = 0; i < m; ++i) {
    const double scale = 1 + std::abs(planes[i].d) + x_norm;
    slack.emplace_back(std::abs(planes[i].d - planes[i].n.dot(x)) / scale, i);
  }
  const int keep = std::min(m, 10);
  std::partial_sort(slack.begin(), slack.begin() + keep, slack.end());
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < keep; ++i)
    for (int j = i + 1; j < keep; ++j)
      for (int k = j + 1; k < keep; ++k) {
        const HalfSpace* p[3] = {&planes[slack[i].second], &planes[slack[j].second],
                                 &planes[slack[k].second]};
        cv::Matx33d M;
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < 3; ++q) M(r, q) = p[q]->n[r];  // columns are the normals
        if (std::abs(cv::determinant(M)) < 1e-12) continue;
        const cv::Vec3d y = M.solve(c, cv::DECOMP_LU);
        if (y[0] < 0 || y[1] < 0 || y[2] < 0) continue;
        const cv::Vec3d r = M * y - c;
        const double ub = y[0] * p[0]->d + y[1] * p[1]->d + y[2] * p[2]->d +
                          (std::abs(r[0]) + std::abs(r[1]) + std::abs(r[2])) * kLpFar;
        best = std::min(best, ub);
      }
  if (!std::isfinite(best)) return false;
  // Outward by a hair more than the arithmetic's rounding.
  *bound = best + 1e-9 * (1 + std::abs(best));
  return true;
}

}  // namespace mcv
