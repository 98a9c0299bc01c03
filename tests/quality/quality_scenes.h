// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Shared scenes of the quality tests: exact silhouettes of known shapes seen
// by the default rig, rendered once per test binary.
#pragma once

#include "core/view.h"
#include "render/shapes.h"

#include <memory>
#include <vector>

namespace mcv::quality {

// Exact masks (RenderMask) of `shape` from DefaultRig().
std::vector<View> RenderViews(const Shape& shape);
// Masks dilated by one pixel: they cover every pixel square the silhouette
// meets (see tests/core/bounds_test.cc), so a box from them must contain
// the true surface, not only the pixel-centre hull.
std::vector<View> Covering(const std::vector<View>& views);
// The paper's ball and its exact views (made once).
const std::vector<View>& BallViews();
// Its dense visual hull volume (Sobol', 2^22 points, tight box) and SE.
double BallHullMm3(double* stderr_mm3 = nullptr);

}  // namespace mcv::quality
