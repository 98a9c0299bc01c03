// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "quality_scenes.h"

#include "core/bounds.h"
#include "core/estimator.h"
#include "render/renderer.h"

#include <opencv2/imgproc.hpp>

namespace mcv::quality {

std::vector<View> RenderViews(const Shape& shape) {
  Scene scene;
  scene.Add(std::shared_ptr<const Shape>(&shape, [](const Shape*) {}));
  std::vector<View> views;
  for (const Camera& c : DefaultRig()) views.push_back({c, RenderMask(c, scene)});
  return views;
}

std::vector<View> Covering(const std::vector<View>& views) {
  std::vector<View> out = views;
  for (View& v : out) {
    cv::Mat covering;
    cv::dilate(v.mask, covering, cv::Mat::ones(3, 3, CV_8U));
    v.mask = covering;
  }
  return out;
}

const std::vector<View>& BallViews() {
  static const std::vector<View> views = RenderViews(*PaperBall());
  return views;
}

double BallHullMm3(double* stderr_mm3) {
  static const VolumeEstimate e = [] {
    EstimatorParams p;
    p.points = 1u << 22;
    p.replicates = 16;
    p.seed = 99;
    return EstimateVolume(BallViews(), TightBox(BallViews()), p);
  }();
  if (stderr_mm3) *stderr_mm3 = e.stderr_mm3;
  return e.volume_mm3;
}

}  // namespace mcv::quality
