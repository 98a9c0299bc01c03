// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Small helpers shared by shapes.cc and mesh.cc (not part of the API; no
// other file includes this header).
#pragma once

#include <opencv2/core.hpp>

#include <cstdio>
#include <limits>
#include <string>

namespace mcv {
namespace render_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

inline cv::Vec3d Normalized(const cv::Vec3d& v) {
  const double n = cv::norm(v);
  return n > 0 ? v / n : v;
}

inline std::string Vec3String(const cv::Vec3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v[0], v[1], v[2]);
  return buf;
}

}  // namespace render_detail

// The two files that include this header name the helpers unqualified.
using render_detail::kInf;
using render_detail::kPi;
using render_detail::Normalized;
using render_detail::Vec3String;

}  // namespace mcv
