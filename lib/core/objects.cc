// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/objects.h"

#include "core/mask.h"
#include "core/mask_extent.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace mcv {

namespace {

// In every side view: an object shares the view when its mask (the view's
// mask inside its box image) holds pixels that another object's mask holds
// too, or takes part of a connected component that reaches outside it (the
// silhouette merges with something beyond the object's box: a neighbour,
// also one the top view does not see yet). Both are sound: a neighbour's
// silhouette lies inside its own box image, and the object's inside its own.
void MarkSharedViews(const std::vector<View>& views, int top, std::vector<ObjectViews>* objects) {
  for (size_t v = 0; v < views.size(); ++v) {
    if (static_cast<int>(v) == top) continue;  // its components are the objects
    const cv::Mat& mask = views[v].mask;
    // Every object's mask of this view is a part of it (clipped to the
    // object's box image), so all of them lie in its bounding rectangle:
    // the labels, the overlaps and the counts need only that.
    cv::Rect roi(0, 0, mask.cols, mask.rows);
    if (!mask.empty() && mask.type() == CV_8UC1) roi = ScanMask(mask).rect;
    if (roi.area() == 0) continue;  // no pixels: nothing to share
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask(roi), labels, stats, centroids, 8, CV_32S);
    for (size_t o = 0; o < objects->size(); ++o) {
      const cv::Mat& own_whole = (*objects)[o].views[v].mask;
      if (own_whole.empty() || own_whole.size() != mask.size()) continue;
      const cv::Mat own = own_whole(roi);
      bool shared = false;
      for (size_t other = 0; other < objects->size() && !shared; ++other) {
        if (other == o) continue;
        const cv::Mat& theirs = (*objects)[other].views[v].mask;
        if (theirs.size() != own_whole.size()) continue;
        cv::Mat common;
        cv::bitwise_and(own, theirs(roi), common);
        shared = cv::countNonZero(common) > 0;
      }
      if (!shared) {
        std::vector<int> inside(n, 0);
        for (int y = 0; y < own.rows; ++y) {
          const uint8_t* m = own.ptr<uint8_t>(y);
          const int* l = labels.ptr<int>(y);
          for (int x = 0; x < own.cols; ++x)
            if (m[x] && l[x] > 0) inside[l[x]]++;
        }
        for (int c = 1; c < n && !shared; ++c)
          shared = inside[c] > 0 && inside[c] < stats.at<int>(c, cv::CC_STAT_AREA);
      }
      if (shared) (*objects)[o].shared_views.push_back(static_cast<int>(v));
    }
  }
}

}  // namespace

bool BoxImageHull(const Camera& camera, const Box& box, std::vector<cv::Point>* hull) {
  // Points along the twelve edges, so that a distorted image of an edge is
  // followed, not just its corners.
  constexpr int kSteps = 16;
  std::vector<cv::Point> image;
  const double xs[2] = {box.x_l, box.x_u}, ys[2] = {box.y_l, box.y_u}, zs[2] = {box.z_l, box.z_u};
  for (int axis = 0; axis < 3; ++axis)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int k = 0; k <= kSteps; ++k) {
          const double t = double(k) / kSteps;
          cv::Vec3d p;
          if (axis == 0) p = {xs[0] + t * (xs[1] - xs[0]), ys[a], zs[b]};
          if (axis == 1) p = {xs[a], ys[0] + t * (ys[1] - ys[0]), zs[b]};
          if (axis == 2) p = {xs[a], ys[b], zs[0] + t * (zs[1] - zs[0])};
          cv::Point2d px;
          if (!camera.ImgFromWorld(p, &px)) return false;
          image.emplace_back(cvRound(std::clamp(px.x, -1e6, 1e6)),
                             cvRound(std::clamp(px.y, -1e6, 1e6)));
        }
  cv::convexHull(image, *hull);
  return true;
}

cv::Mat ClipMaskToBox(const cv::Mat& mask, const Camera& camera, const Box& box, int grow_px) {
  if (box.Empty()) return cv::Mat::zeros(mask.size(), CV_8UC1);
  std::vector<cv::Point> hull;
  // A box reaching behind the camera has no bounded image: keep all.
  if (!BoxImageHull(camera, box, &hull)) return mask.clone();
  // The filled hull lies in its points' bounding rectangle and the growth
  // adds grow_px around it: only that rectangle (in the frame) can keep
  // pixels. Drawn there, shifted by whole pixels, the hull covers the same
  // pixels as drawn in the whole frame.
  const int grow = std::max(grow_px, 0);
  cv::Rect work = cv::boundingRect(hull);
  work -= cv::Point(grow, grow);
  work += cv::Size(2 * grow, 2 * grow);
  work &= cv::Rect(0, 0, mask.cols, mask.rows);
  cv::Mat clipped = cv::Mat::zeros(mask.size(), CV_8UC1);
  if (work.area() == 0) return clipped;
  for (cv::Point& p : hull) p -= work.tl();
  cv::Mat region = cv::Mat::zeros(work.size(), CV_8UC1);
  cv::fillConvexPoly(region, hull, cv::Scalar(255));
  if (grow > 0)
    cv::dilate(region, region,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * grow + 1, 2 * grow + 1}));
  cv::Mat inside = clipped(work);
  cv::bitwise_and(mask(work), region, inside);
  return clipped;
}

MeasurementRecord MeasureObject(const ObjectViews& object, const std::vector<std::string>& names,
                                const MeasureParams& params) {
  // A shared view's silhouette holds a neighbour's too: the others cannot
  // explain it, and it is flagged as shared instead.
  MeasureParams own = params;
  own.unchecked_views.insert(own.unchecked_views.end(), object.shared_views.begin(),
                             object.shared_views.end());
  MeasurementRecord rec = Measure(object.views, names, own);
  for (int v : object.shared_views)
    rec.shared_views.push_back(v < static_cast<int>(names.size()) ? names[v]
                                                                  : "view " + std::to_string(v));
  if (!object.bounded) {
    rec.complete = false;
    rec.note = object.note;
  }
  return rec;
}

std::vector<ObjectViews> SeparateObjects(const std::vector<View>& views, int top,
                                         const SeparateParams& params) {
  std::vector<ObjectViews> objects;
  if (top < 0 || top >= static_cast<int>(views.size())) return objects;
  const View& top_view = views[top];
  // The top silhouette is labelled on its bounding rectangle (one ScanMask
  // pass finds it), not over the whole frame; stats and centroids are
  // shifted back to frame coordinates below.
  cv::Rect roi(0, 0, top_view.mask.cols, top_view.mask.rows);
  if (!top_view.mask.empty() && top_view.mask.type() == CV_8UC1) {
    roi = ScanMask(top_view.mask).rect;
    if (roi.area() == 0) return objects;  // nothing in view
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(top_view.mask(roi), labels, stats, centroids, 8,
                                                 CV_32S);
  for (int label = 1; label < n; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) < params.min_area_px) continue;
    ObjectViews obj;
    obj.top_rect = cv::Rect(stats.at<int>(label, cv::CC_STAT_LEFT) + roi.x,
                            stats.at<int>(label, cv::CC_STAT_TOP) + roi.y,
                            stats.at<int>(label, cv::CC_STAT_WIDTH),
                            stats.at<int>(label, cv::CC_STAT_HEIGHT));
    cv::Vec3d foot;
    const cv::Point2d c(centroids.at<double>(label, 0) + roi.x,
                        centroids.at<double>(label, 1) + roi.y);
    if (IntersectPlane(top_view.camera.WorldRayFromImg(c), {0, 0, 1}, 0, &foot))
      obj.footprint_mm = {foot[0], foot[1]};
    obj.views = views;
    // A new buffer (writing through the copied header would write into the
    // caller's mask): 255 on this component, 0 elsewhere.
    cv::Mat own(top_view.mask.size(), CV_8UC1, cv::Scalar(0));
    own(roi).setTo(255, labels == label);
    obj.views[top].mask = own;
    try {
      // First box: this object's top silhouette with the whole side masks;
      // then the side masks clipped to its image, and the box again.
      Box box = TightBox(obj.views);
      for (size_t v = 0; v < views.size(); ++v)
        if (static_cast<int>(v) != top)
          obj.views[v].mask = ClipMaskToBox(views[v].mask, views[v].camera, box,
                                            params.clip_grow_px);
      for (size_t v = 0; v < views.size(); ++v)
        if (cv::countNonZero(obj.views[v].mask) == 0) {
          obj.bounded = false;
          obj.note = "object not seen by view " + std::to_string(v);
        }
      if (obj.bounded) obj.box = TightBox(obj.views);
    } catch (const BoundsError& e) {
      obj.bounded = false;
      obj.note = e.what();
    }
    for (const View& v : obj.views)
      obj.clear_of_border = obj.clear_of_border && ClearOfBorder(v.mask, params.margin_px);
    objects.push_back(std::move(obj));
  }
  MarkSharedViews(views, top, &objects);
  std::sort(objects.begin(), objects.end(), [](const ObjectViews& a, const ObjectViews& b) {
    return a.footprint_mm.x > b.footprint_mm.x;
  });
  return objects;
}

}  // namespace mcv
