// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Sensor perturbations of a frame (tools and tests only): Gaussian noise,
// exposure gain, offset, JPEG compression; and the measurement of what they
// do to a scene's silhouettes and volume through the real segmentation
// (lib/segment) and the estimator. Deterministic: a fixed seed gives the
// same noise.
#pragma once

#include "core/estimator.h"
#include "core/view.h"
#include "segment/segmentation.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mcv::devdata {

struct Perturbation {
  double noise_sigma = 0;  // grey levels, independent per channel and pixel
  double gain = 1;         // multiplies every channel
  double offset = 0;       // added to every channel
  int jpeg_quality = 0;    // 1..100: encode and decode with cv::imencode; 0 = none
  uint64_t seed = 1;       // of the noise
  // "clean", "noise 4", "gain 0.92", "offset -8", "jpeg 75", or a
  // combination ("gain 1.05 + noise 4").
  std::string Name() const;
  bool Clean() const { return noise_sigma == 0 && gain == 1 && offset == 0 && jpeg_quality == 0; }
};

// The frame (8-bit, 1 to 4 channels) with gain and offset, then the noise,
// rounded and saturated to 8 bits, then JPEG.
cv::Mat Perturb(const cv::Mat& frame, const Perturbation& p);

// The signed shift of a silhouette's outline against the exact mask, in px:
// (segmented area - exact area) / the exact outline's length; positive =
// outwards.
double BoundaryShiftPx(const cv::Mat& mask, const cv::Mat& exact);

// A scene of the dev data as the perturbation study uses it.
struct SceneViews {
  std::string id;
  std::vector<Camera> cameras;
  std::vector<cv::Mat> frames, backgrounds, exact;  // BGR, BGR, 0/255
};
SceneViews LoadSceneViews(const std::string& dir, const std::string& scene_id);

// One scene's frames segmented (a fresh Segmenter per view, the
// background from the scene, `params`) after perturbation, and the volume.
struct PerturbedResult {
  std::vector<cv::Mat> frames, masks;  // the perturbed frames, their masks
  std::vector<double> shift_px;        // per view, against the exact masks
  std::vector<SegmentResult> segment;  // per view (masks as above)
  double volume_mm3 = 0, stderr_mm3 = 0;
};
// The box and points are fixed by the caller (the same for every
// perturbation, so that comparisons are paired).
PerturbedResult SegmentAndMeasure(const SceneViews& scene, const Perturbation& p,
                                  const SegmentParams& params, const Box& box,
                                  const EstimatorParams& estimator);
// The box used for a scene: the exact masks' tight box grown by `margin_mm`
// on every side (z from 0).
Box StudyBox(const SceneViews& scene, double margin_mm = 3.0);

// The volume between two sets of views on the same points: V(a not b) -
// V(b not a), each counted as an indicator (core/estimator.h), and the
// standard error of that difference.
struct PairedDifference {
  double diff_mm3 = 0, stderr_mm3 = 0;
};
PairedDifference PairedVolumeDifference(const std::vector<View>& a, const std::vector<View>& b,
                                        const Box& box, const EstimatorParams& estimator);

}  // namespace mcv::devdata
