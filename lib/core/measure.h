// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// One measurement from one matched set of silhouettes: checks the views,
// builds the box, runs the estimator, fills the record.
#pragma once

#include "core/bounds.h"
#include "core/consistency.h"
#include "core/estimator.h"
#include "core/mask.h"
#include "core/record.h"

#include <string>
#include <vector>

namespace mcv {

enum class BoundsKind { kPaper, kTight };
// kMonteCarlo: the estimator (EstimateVolume, or EstimateVolumeAdaptive when
// target_rel_error > 0); kCarving: voxel counting (CarveVolume), the paper's
// comparison; kStratified: the points only in the box's cells that the masks
// cannot decide (EstimateVolumeStratified), an opt-in variance reduction
// whose volume is not box volume x hits / points.
enum class MethodKind { kMonteCarlo, kCarving, kStratified };

struct MeasureParams {
  EstimatorParams estimator;
  BoundsKind bounds = BoundsKind::kTight;
  MethodKind method = MethodKind::kMonteCarlo;
  uint64_t voxels = 100000;  // kCarving: voxels in the box
  uint64_t cells = 32768;    // kStratified: cells the box is divided into
  // kMonteCarlo: > 0 draws more points, from estimator.points on, until the
  // relative standard error is below it or max_points are drawn.
  double target_rel_error = 0;
  uint64_t max_points = 10000000;
  int top_view = -1;         // index of the top view for the paper's box; -1 = find it
  double density_g_cm3 = 0;  // 0 = no mass
  // Soft masks (per-pixel object coverage 0..255, silhouettesegment
  // soft-edges=true): inside where the coverage is at least 128, located to
  // 1/subpixel px by SubpixelView (core/subpixel.h). Off: inside where
  // non-zero, and subpixel is not used.
  bool soft_masks = false;
  int subpixel = 1;  // 1..16
  // The check that every view's silhouette agrees with the others' and the
  // calibration (core/consistency.h); views that disagree are named in the
  // record's inconsistent_views and make it incomplete.
  bool check_consistency = true;
  ConsistencyParams consistency;
  // Views not held to the check (indices): those whose silhouette is known
  // to hold more than this object, e.g. a neighbour's (shared views).
  std::vector<int> unchecked_views;
};

// Measures the views (names label them in the record). A view whose
// silhouette is empty gives volume 0 and complete = false; one cut by the
// border is measured but flagged complete = false; fewer than two views, or
// silhouettes that do not bound the object, give volume 0 with a note; so
// does a box in which no point lies inside every silhouette (the cones do
// not meet), which is never complete. Views whose silhouettes disagree
// with the others' are measured, named in inconsistent_views, and make the
// record incomplete with a note (checked when no silhouette is empty or
// cut by the border: those records are incomplete already). Throws Cancelled (core/cancel.h) when
// params.estimator.cancel is set while it runs.
MeasurementRecord Measure(const std::vector<View>& views, const std::vector<std::string>& names,
                          const MeasureParams& params);
// The same from the masks' extents (extents[i] = ScanMask(views[i].mask),
// core/mask_extent.h), for a caller that scanned them already, e.g. to
// count the top view's objects with CountObjects(mask, extent, min_area):
// each mask is then read once per set. Throws std::invalid_argument when an
// extent was not taken of its view's mask (another size, or not a ScanMask).
MeasurementRecord Measure(const std::vector<View>& views, const std::vector<std::string>& names,
                          const MeasureParams& params, const std::vector<MaskExtent>& extents);

const char* SamplerName(SamplerKind kind);
const char* BoundsName(BoundsKind kind);
const char* MethodName(MethodKind kind);  // "monte-carlo" / "carving" / "stratified"

}  // namespace mcv
