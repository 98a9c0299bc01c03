// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The passage hull: one measurement of an object from every frame set of
// its passage along the belt. The object translates rigidly past fixed
// cameras, so each camera sees it from a changing direction; placing every
// set's cameras by the object's displacement d_k relative to a reference
// set (x_cam = R (X + d_k) + t, i.e. t' = t + R d_k) turns 5 views into
// 5 x (number of sets) views of one object, and their hull is much closer
// to the object than any one set's.
//
// Three things make it work rather than carve:
//   - alignment: d_k starts as a uniform translation fitted to the sets'
//     tight-box centres and is refined per set by silhouette consistency
//     (the displacement that best fits the set's soft silhouettes to the
//     hull of all the other sets); what no uniform rigid translation
//     explains is reported as the alignment residual, and sets whose
//     silhouettes the passage hull does not fill (the object rolls or
//     slides) make the passage fall back to the median of the sets;
//   - sub-pixel silhouettes: every mask (hard 0/255, or the soft coverage
//     of silhouettesegment soft-edges=true) is read as a coverage map,
//     smoothed by a small Gaussian and interpolated bilinearly, inside
//     where it is at least one half, so a pixel-centre silhouette's half
//     pixel staircase no longer decides the hull's surface;
//   - a robust fusion: a point is kept unless more than `max_outside`
//     views see it outside (a k-of-n rule), so one bad silhouette cannot
//     carve the object.
#pragma once

#include "core/estimator.h"
#include "core/objects.h"
#include "core/view.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mcv {

// One usable view of one set: the object's silhouette cropped to its
// region, with the camera of the crop (principal point moved by -offset,
// image size the crop's), so the crop is an ordinary View.
struct PassageView {
  View view;         // camera of the crop, mask = the crop (owned, CV_8UC1, 0..255)
  cv::Point offset;  // the crop's top-left pixel in the full image
  int index = -1;    // the view's index in its set (the element's pad order)
};

// What one frame set contributes to an object's passage.
struct PassageSet {
  std::vector<PassageView> views;  // the views where the object is inside, clear and alone
  // The object was inside every view, clear of the border, so its box
  // bounds it: such sets place the passage (uniform fit, fused box, the
  // reference) and give the median; the others add their usable views.
  bool full = false;
  Box box;  // the set's tight box of the object (world, at that set)
  uint64_t set_index = 0;
  int64_t time_ns = -1;   // running time of the set; < 0: set_index is the clock
  double volume_mm3 = 0;  // the set's own measurement (the median's input)
  double stderr_mm3 = 0;
};

struct PassageCropParams {
  int margin_px = 4;  // a view is used when the object's mask keeps this margin from the border
  int pad_px = 6;     // the crop extends this far beyond the mask's bounding rectangle
};

// The object's share of a set for the passage: every view of `object` whose
// mask is non-empty, keeps margin_px from the image border and is not one
// of its shared views (objects.h), cropped and copied (the frames may be
// released afterwards); also for a set where the object is not inside every
// view (full is then false). The set's volume and standard error are taken
// from `set_record`.
PassageSet MakePassageSet(const ObjectViews& object, uint64_t set_index, int64_t time_ns,
                          const MeasurementRecord& set_record,
                          const PassageCropParams& params = {});
// The same from plain views of one object (no separation), with their box
// (full when every view is usable and the box is not empty).
PassageSet MakePassageSet(const std::vector<View>& views, const Box& box, uint64_t set_index,
                          int64_t time_ns, double volume_mm3, double stderr_mm3,
                          const PassageCropParams& params = {});

struct PassageParams {
  EstimatorParams estimator;   // points, sampler seed, replicates (the sampler is Sobol')
  int max_views = 240;         // the views fused at most (sets evenly thinned beyond it)
  int min_sets = 3;            // fewer full sets: the median
  double blur_sigma_px = 1.0;  // Gaussian smoothing of every coverage map (0 = none)
  // A point survives when at most max(max_outside, outside_share x views)
  // views see it outside: the views that graze a surface point, and so
  // carve it by their silhouettes' errors, grow with the views fused.
  int max_outside = 2;
  double outside_share = 0.02;
  int refine_rounds = 3;               // alignment refinement rounds (0 = the uniform fit only)
  uint32_t refine_points = 1u << 14;   // points of the consistency measure
  double refine_tolerance_mm = 0.008;  // the refinement's final step
  // A set whose silhouettes (three pixels in from their outline) the
  // passage hull leaves uncovered by more than this share does not fit a
  // rigid translation.
  double max_set_misfit = 0.05;
  // More than this share of the sets misfitting: the object rolled or slid.
  double max_misfit_share = 0.25;
  double box_margin_mm = 1.5;  // the fused box: the sets' boxes intersected, grown by this
  // A known belt motion (an encoder, or a test's truth): when set, the
  // displacements are belt_velocity x clock (mm per second of running time,
  // or per set when the sets carry no time) and are not estimated.
  bool known_motion = false;
  cv::Vec3d belt_velocity = {0, 0, 0};
};

struct PassageResult {
  bool ok = false;          // false: not measured as a passage (note says why)
  VolumeEstimate estimate;  // the passage volume (adjustment 1)
  int views_used = 0;
  int sets_used = 0;
  // RMS (mm) of the refined displacements about the best uniform rigid
  // translation (a constant velocity in time): small when the silhouettes
  // agree with a steady belt.
  double alignment_residual_mm = -1;
  double set_volume_mm3 = 0;                // median of the full sets' own volumes
  double set_stderr_mm3 = 0;                // its standard error (1.2533 sqrt(sum se^2) / n)
  uint64_t reference_set = 0;               // d = 0 at this set
  std::vector<uint64_t> sets;               // set indices fused, in time order
  std::vector<cv::Vec3d> displacement_mm;   // d_k of each fused set
  std::vector<std::vector<int>> set_views;  // the views fused of each set (PassageView::index)
  std::vector<double> set_misfit;       // share of each set's silhouettes the passage hull misses
  cv::Vec3d velocity_mm_s = {0, 0, 0};  // of the uniform fit (per set when no times)
  std::string note;
};

// The passage measurement of one object from its sets (any order; sets
// without views are skipped). Sets that are not full are placed by the
// uniform fit of the full ones and then refined like them. Throws
// Cancelled (core/cancel.h) once params.estimator.cancel goes up (looked at
// between sets, search steps and chunks of a few thousand points).
PassageResult MeasurePassage(const std::vector<PassageSet>& sets, const PassageParams& params);

// Evenly thins the sets until they hold at most max_views views (the first
// and the last kept): what a passage-view limit keeps.
void ThinPassage(std::vector<PassageSet>* sets, int max_views);

}  // namespace mcv
