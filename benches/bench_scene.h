// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// What the benchmarks measure on: the default five-camera rig looking at the
// paper's ball, its exact silhouettes, and rendered frames, made once per
// program (and per image size).
#pragma once

#include "core/camera.h"
#include "core/view.h"

#include <opencv2/core.hpp>

#include <vector>

namespace mcv::bench {

// The default rig with every camera's image scaled by `scale` (1 = 1280x720):
// focal lengths and principal point scaled with it, so each camera sees the
// same scene at another resolution.
std::vector<Camera> ScaledRig(double scale);
// The exact masks of the paper's ball from the scaled rig (cached).
const std::vector<View>& BallViews(double scale = 1.0);
// A rendered BGR frame of the ball from camera `cam` of the default rig, and
// the empty belt under it (cached; realistic style, light noise).
const cv::Mat& BallFrameBGR(int cam = 0);
const cv::Mat& BeltFrameBGR(int cam = 0);

}  // namespace mcv::bench
