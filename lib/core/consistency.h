// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Do the silhouettes agree with the calibration? A view's silhouette must be
// what its camera sees of an object that the other views also see: every
// pixel of it lies on a ray that meets the intersection of the other views'
// silhouette cones (the object is inside that intersection, so its image in
// this camera is inside the intersection's image). Swapped cameras, frames
// from another rig, a camera that was knocked out of place, or a mask of
// another moment break that, and the volume they give is silently wrong; this
// test names the views that disagree.
//
// The test, per view i: pixels of the silhouette at least margin_px inside
// its outline are taken on a regular grid (about `samples` of them); for each,
// the ray through the pixel centre is followed through the box at `steps`
// evenly spaced points, and the pixel agrees when one of them lies inside
// every other view's silhouette grown by margin_px (a point that falls
// outside another camera's image counts as inside it: that camera cannot
// tell). The view disagrees when more than `tolerance` of its pixels find no
// such point. The margins absorb calibration error and segmentation at the
// outline (a fraction of a pixel on a good rig); docs/RELIABILITY.md gives
// the false-alarm rates measured.
#pragma once

#include "core/cancel.h"
#include "core/view.h"

#include <vector>

namespace mcv {

struct ConsistencyParams {
  int samples = 160;        // silhouette pixels tested per view
  int steps = 64;           // points along each pixel's ray through the box
  int margin_px = 2;        // grown other silhouettes, pixels tested this far inside
  double tolerance = 0.05;  // largest share of a view's pixels whose rays may miss
};

struct ViewAgreement {
  int tested = 0;  // pixels tested (0: not tested, e.g. an empty silhouette)
  int missed = 0;  // of them, rays that meet no point inside every other view
  double missed_fraction() const { return tested ? double(missed) / tested : 0.0; }
};

// One entry per view. Views with an empty mask, or masks that are not
// CV_8UC1, are neither tested nor used to test the others; with fewer than
// two usable views nothing is tested. Throws Cancelled when `cancel` is set.
std::vector<ViewAgreement> CheckViewAgreement(const std::vector<View>& views, const Box& box,
                                              const ConsistencyParams& params,
                                              CancelFlag cancel = nullptr);

// True when the view's agreement is worse than params.tolerance allows.
bool Disagrees(const ViewAgreement& agreement, const ConsistencyParams& params);

}  // namespace mcv
