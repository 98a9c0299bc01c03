// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Several objects in view at once: one set of views per object, so each is
// measured on its own and never merged with its neighbour. World
// coordinates in millimetres, image coordinates in pixels.
#pragma once

#include "core/bounds.h"
#include "core/measure.h"
#include "core/view.h"

#include <vector>

namespace mcv {

struct SeparateParams {
  int min_area_px = 200;  // top-view components smaller than this are noise
  int margin_px = 4;      // an object is clear of the border when its mask keeps this margin
  int clip_grow_px = 3;   // the box's projection is grown by this much before clipping
};

// One object's share of a frame set.
struct ObjectViews {
  std::vector<View> views;      // same cameras; masks hold only this object's silhouette
  Box box;                      // its tight box (empty when its views do not meet)
  cv::Point2d footprint_mm;     // centre of its top-view silhouette reprojected on the belt
  cv::Rect top_rect;            // its top-view bounding rectangle, px
  bool clear_of_border = true;  // every view's mask keeps margin_px from the image border
  bool bounded = true;          // false when its box could not be built (note says why)
  // Views (indices) where this object's mask may hold a neighbour's
  // pixels, because either
  //   - it shares pixels with another object's mask, or
  //   - it is part of a silhouette component that reaches beyond it
  //     (merged with something outside this object's box image).
  // The view cannot say which of those pixels are whose, so the object's
  // volume is then an upper bound (a neighbour's silhouette can only add to
  // its hull).
  std::vector<int> shared_views;
  std::string note;  // why the object is not bounded; empty otherwise
};

// Splits one set of views (`top` the index of the top view) into one set
// per object. The top view's connected components of at least
// params.min_area_px pixels are the objects: the top camera looks straight
// down, so objects that do not touch on the belt are apart in it. Each
// object's views are
//   - in the top view: its component alone;
//   - in every other view: the part of that view's mask inside the image of
//     the object's box (ClipMaskToBox, grown by params.clip_grow_px), the
//     box built from its top component and the other views' masks.
// Silhouettes of a neighbour that project outside that box are cut away, so
// a point drawn in one object's box can only count for that object. Views
// where an object's mask may still hold a neighbour's pixels are named in
// its shared_views. Returned in decreasing world x (the belt runs along +x,
// so the object furthest along comes first); empty when `top` is not a
// view or the top view shows nothing.
std::vector<ObjectViews> SeparateObjects(const std::vector<View>& views, int top,
                                         const SeparateParams& params = {});

// Measures one object's views; an object whose box could not be built is
// flagged incomplete with the reason as its note. The record names the
// object's shared views (names[v], or "view v").
MeasurementRecord MeasureObject(const ObjectViews& object, const std::vector<std::string>& names,
                                const MeasureParams& params);

// The image of `box` under `camera` as a polygon: the convex hull of the
// pixels (rounded) of points along its twelve edges, so that a distorted
// image of an edge is followed, not just its corners. Returns false, with
// *hull unchanged, when a point of the box is not in front of the camera
// (its image is then unbounded).
bool BoxImageHull(const Camera& camera, const Box& box, std::vector<cv::Point>* hull);

// The part of `mask` (CV_8UC1) inside the image of `box` under `camera`:
// BoxImageHull filled and grown by grow_px (0: not grown), and'ed with the
// mask; a new mask of its size. An empty box keeps nothing; a box whose
// image is unbounded keeps all (a copy of the mask).
cv::Mat ClipMaskToBox(const cv::Mat& mask, const Camera& camera, const Box& box, int grow_px);

}  // namespace mcv
