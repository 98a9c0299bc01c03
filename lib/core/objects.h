// Several objects in view at once: one set of views per object, so each is
// measured on its own and never merged with its neighbour.
#pragma once

#include "core/bounds.h"
#include "core/measure.h"
#include "core/view.h"

#include <vector>

namespace mcv {

struct SeparateParams {
  int min_area_px = 200;   // top-view components smaller than this are noise
  int margin_px = 4;       // an object is clear of the border when its mask keeps this margin
  int clip_grow_px = 3;    // the box's projection is grown by this much before clipping
};

// One object's share of a frame set.
struct ObjectViews {
  std::vector<View> views;     // same cameras; masks hold only this object's silhouette
  Box box;                     // its tight box (empty when its views do not meet)
  cv::Point2d footprint_mm;    // centre of its top-view silhouette reprojected on the belt
  cv::Rect top_rect;           // its top-view bounding rectangle, px
  bool clear_of_border = true; // every view's mask keeps margin_px from the image border
  bool bounded = true;         // false when its box could not be built (note says why)
  // Views (indices) where this object's mask may hold a neighbour's pixels:
  // it shares pixels with another object's mask, or it is part of a
  // silhouette component that reaches beyond it (merged with something
  // outside this object's box image). The view cannot say which of those
  // pixels are whose, so the object's volume is then an upper bound (a
  // neighbour's silhouette can only add to its hull).
  std::vector<int> shared_views;
  std::string note;
};

// The top view's connected components are the objects (the top camera looks
// straight down, so objects that do not touch on the belt are apart in it).
// For each object: its top component, and in every other view the part of
// the mask inside the projection of the object's box (built from its top
// component and the other views' masks). Silhouettes of a neighbour that
// project outside that box are cut away, so a point drawn in one object's
// box can only count for that object. Views where an object's mask may
// still hold a neighbour's pixels are named in its shared_views. Returned in decreasing world x (the belt runs along
// +x, so the object furthest along comes first).
std::vector<ObjectViews> SeparateObjects(const std::vector<View>& views, int top,
                                         const SeparateParams& params = {});

// Measures one object's views; an object whose box could not be built is
// flagged incomplete with the reason as its note. The record names the
// object's shared views (names[v], or "view v").
MeasurementRecord MeasureObject(const ObjectViews& object, const std::vector<std::string>& names,
                                const MeasureParams& params);

// The part of `mask` inside the image of `box` under `camera` (the convex
// hull of its projected edges, grown by grow_px).
cv::Mat ClipMaskToBox(const cv::Mat& mask, const Camera& camera, const Box& box, int grow_px);

}  // namespace mcv
