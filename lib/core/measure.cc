// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/measure.h"

#include "core/adaptive.h"
#include "core/carving.h"
#include "core/subpixel.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace mcv {

const char* SamplerName(SamplerKind kind) {
  return kind == SamplerKind::kRandom ? "random" : "sobol";
}

const char* BoundsName(BoundsKind kind) { return kind == BoundsKind::kPaper ? "paper" : "tight"; }

const char* MethodName(MethodKind kind) {
  switch (kind) {
    case MethodKind::kCarving: return "carving";
    case MethodKind::kStratified: return "stratified";
    default: return "monte-carlo";
  }
}

namespace {

std::string ViewName(const std::vector<std::string>& names, size_t i) {
  return i < names.size() ? names[i] : "view " + std::to_string(i);
}

// Names the views whose silhouettes disagree with the others' in the
// record, which is then incomplete. The box the rays are followed through
// must hold the whole object: the tight box does, the paper's may cut it,
// so with bounds=paper the tight box is built for the check.
void CheckConsistency(const std::vector<View>& views, const std::vector<std::string>& names,
                      const MeasureParams& params, const Box& measured_box,
                      MeasurementRecord* rec) {
  Box box = measured_box;
  if (params.bounds == BoundsKind::kPaper) {
    try {
      box = TightBox(views);
    } catch (const BoundsError&) {
      return;  // the measurement's own note says what is wrong
    }
  }
  // A view that is not held to the check still helps to check the others.
  const std::vector<ViewAgreement> agreement = CheckViewAgreement(views, box, params.consistency,
                                                                  params.estimator.cancel);
  std::string which;
  for (size_t i = 0; i < agreement.size(); ++i) {
    if (!Disagrees(agreement[i], params.consistency)) continue;
    if (std::find(params.unchecked_views.begin(), params.unchecked_views.end(),
                  static_cast<int>(i)) != params.unchecked_views.end())
      continue;
    rec->inconsistent_views.push_back(ViewName(names, i));
    char share[32];
    std::snprintf(share, sizeof share, "%.0f %%", 100.0 * agreement[i].missed_fraction());
    which += (which.empty() ? "" : ", ") + ViewName(names, i) + " (" + share + ")";
  }
  if (rec->inconsistent_views.empty()) return;
  rec->complete = false;
  const std::string note = "silhouettes disagree with the calibration and the other views: " +
                           which + " of the tested pixels see nothing the other views allow";
  rec->note = rec->note.empty() ? note : rec->note + "; " + note;
}

// `given`: the masks' extents when the caller has them, else null (each
// mask is scanned here).
MeasurementRecord MeasureHard(const std::vector<View>& views, const std::vector<std::string>& names,
                              const MeasureParams& params, const std::vector<MaskExtent>* given) {
  MeasurementRecord rec;
  rec.views = static_cast<int>(views.size());
  rec.sampler = SamplerName(params.estimator.sampler);
  rec.bounds = BoundsName(params.bounds);
  rec.density_g_cm3 = params.density_g_cm3;
  rec.estimate.adjustment = params.estimator.adjustment;

  // One pass over each mask; the checks and the box look only at what it
  // found (the bounding rectangle and its rows' ends). Kept between sets.
  thread_local std::vector<MaskExtent> scanned;
  std::vector<MaskExtent>& extents = scanned;
  extents.resize(views.size());
  bool any_empty = false, any_bad = false;
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string name = i < names.size() ? names[i] : "view " + std::to_string(i);
    const cv::Mat& mask = views[i].mask;
    if (!mask.empty() && mask.type() != CV_8UC1) {
      // Not a silhouette: checked on the whole mask as it is; TightBox /
      // PaperBox give the note.
      any_bad = true;
      extents[i] = MaskExtent();
      if (cv::countNonZero(mask) == 0) {
        any_empty = true;
        rec.incomplete_views.push_back(name);
      } else if (TouchesBorder(mask)) {
        rec.incomplete_views.push_back(name);
      }
      continue;
    }
    if (given) extents[i] = (*given)[i];  // a copy into kept buffers: no allocation once warm
    else ScanMask(mask, &extents[i]);
    if (extents[i].Empty()) {
      any_empty = true;
      rec.incomplete_views.push_back(name);
    } else if (extents[i].TouchesBorder()) {
      rec.incomplete_views.push_back(name);
    }
  }
  rec.complete = rec.incomplete_views.empty() && views.size() >= 2;
  if (views.size() < 2) {
    rec.note = "fewer than two views";
    return rec;
  }
  if (any_empty) {
    rec.note = "empty silhouette";
    return rec;
  }
  Box box;
  try {
    if (params.bounds == BoundsKind::kPaper) {
      const int top = params.top_view >= 0 ? params.top_view : FindTopView(views);
      box = PaperBox(views, top);
    } else {
      box = any_bad ? TightBox(views) : TightBox(views, extents);
    }
  } catch (const BoundsError& e) {
    rec.complete = false;
    rec.note = e.what();
    return rec;
  }
  if (params.method == MethodKind::kCarving) {
    rec.sampler = "grid";  // voxel centres on a regular grid
    rec.estimate = CarveVolume(views, box, params.voxels, params.estimator.cancel);
    const double adjustment = params.estimator.adjustment;
    rec.estimate.adjustment = adjustment;
    rec.estimate.volume_mm3 = rec.estimate.raw_volume_mm3 * adjustment;
    rec.estimate.stderr_mm3 = rec.estimate.raw_stderr_mm3 * adjustment;
  } else if (params.method == MethodKind::kStratified) {
    rec.sampler += "-stratified";  // points and hits are the boundary cells'
    rec.estimate = EstimateVolumeStratified(views, box, params.estimator, params.cells);
  } else if (params.target_rel_error > 0) {
    rec.estimate = EstimateVolumeAdaptive(views, box, params.estimator, params.target_rel_error,
                                          std::max(params.max_points, params.estimator.points));
  } else {
    rec.estimate = EstimateVolume(views, box, params.estimator);
  }
  if (box.Empty() || rec.estimate.raw_volume_mm3 <= 0) {
    // No volume: nothing of the box lies inside every silhouette.
    rec.complete = false;
    rec.note = "the silhouette cones do not meet";
    return rec;
  }
  // A silhouette cut by its image border is already flagged, and the box
  // then leaves out what that camera could not see: the check would name
  // views for it. It holds complete records to the calibration.
  if (params.check_consistency && rec.incomplete_views.empty())
    CheckConsistency(views, names, params, box, &rec);
  return rec;
}

}  // namespace

MeasurementRecord Measure(const std::vector<View>& views, const std::vector<std::string>& names,
                          const MeasureParams& params) {
  if (!params.soft_masks) return MeasureHard(views, names, params, nullptr);
  // Soft masks become hard ones first (on a finer grid when subpixel > 1),
  // so the checks, the box and the count all see the same silhouettes.
  std::vector<View> hard;
  hard.reserve(views.size());
  for (const View& v : views) hard.push_back(v.mask.empty() ? v : SubpixelView(v, params.subpixel));
  // The check's margins are in the cameras' own pixels.
  MeasureParams fine = params;
  fine.consistency.margin_px *= std::max(1, params.subpixel);
  return MeasureHard(hard, names, fine, nullptr);
}

MeasurementRecord Measure(const std::vector<View>& views, const std::vector<std::string>& names,
                          const MeasureParams& params, const std::vector<MaskExtent>& extents) {
  if (extents.size() != views.size())
    throw std::invalid_argument("Measure: " + std::to_string(extents.size()) +
                                " mask extents for " + std::to_string(views.size()) + " views");
  for (size_t i = 0; i < views.size(); ++i)
    if (extents[i].size != views[i].mask.size() ||
        extents[i].first.size() != static_cast<size_t>(extents[i].rect.height))
      throw std::invalid_argument("Measure: the mask extent of view " + std::to_string(i) +
                                  " was not taken of its mask");
  // Soft masks are remade into hard ones, which are scanned anew.
  if (params.soft_masks) return Measure(views, names, params);
  return MeasureHard(views, names, params, &extents);
}

}  // namespace mcv
