// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Bounding boxes from silhouettes: the paper's construction, and a tighter
// one that provably never cuts the object.
#pragma once

#include "core/mask_extent.h"
#include "core/view.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace mcv {

class BoundsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The paper's box (section 4): the top view's bounding rectangle reprojected
// on the belt (z = 0) gives x_l, x_u, y_l, y_u; z_l = 0; z_u is the highest
// of the side views' "middle top" rectangle points reprojected on the box
// face nearest to that camera. `top` is the index of the top view.
// Throws BoundsError when a silhouette is empty or the geometry gives no box.
Box PaperBox(const std::vector<View>& views, int top);

// The tight box: the axis-aligned bounds of the intersection of the belt's
// upper half-space (z >= 0) with every view's silhouette cone, each cone
// replaced by the cone over an octagon that contains the silhouette's pixel
// squares (support lines in eight directions, in undistorted normalized image
// coordinates). Every object point projects into its silhouette in every
// view, so it lies in every cone: the box never cuts the object.
// Returns an empty box when the cones do not meet; throws BoundsError when a
// silhouette is empty or the cones leave the box unbounded.
// Each mask is scanned once (ScanMask, core/mask_extent.h) and only its
// bounding rectangle is looked at after that.
Box TightBox(const std::vector<View>& views);
// The same box from the masks' extents (extents[i] = ScanMask(views[i].mask)),
// for a caller that has them already. Throws BoundsError when they do not
// match the views.
Box TightBox(const std::vector<View>& views, const std::vector<MaskExtent>& extents);
// The same box with every silhouette's outline traced over the whole frame
// (cv::findContours of each mask, the hull of all its contour points): the
// straightforward construction the fast path is tested against. Each linear
// program is solved by the dual simplex (core/lp.h), or with opencv_lp by
// cv::solveLP. Every side's bound is certified either way (a dual
// certificate, whatever solved the program); a side whose optimum leads to
// no certificate, which happens with cv::solveLP's, keeps the octagon
// cones' looser bound.
Box TightBoxWholeFrame(const std::vector<View>& views, bool opencv_lp = false);

// Index of the view looking most nearly straight down (the top camera).
int FindTopView(const std::vector<View>& views);

}  // namespace mcv
