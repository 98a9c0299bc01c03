// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The plain all-views test the core tests hold the fast paths against: a
// world point (mm) is inside the visual hull when every view's silhouette
// holds it (InsideSilhouette, view by view, stopping at the first miss).
#pragma once

#include "core/view.h"

#include <opencv2/core.hpp>

#include <vector>

namespace mcv::test {

inline bool InsideAll(const std::vector<View>& views, const cv::Vec3d& x) {
  for (const View& v : views)
    if (!InsideSilhouette(v, x)) return false;
  return true;
}

}  // namespace mcv::test
