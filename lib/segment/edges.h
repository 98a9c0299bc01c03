// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The outline of a background-difference silhouette: which boundary pixels
// stay in the hard mask (the half-coverage rule), and each boundary pixel's
// coverage by the object (soft edges). Both read the evidence images of the
// difference, CV_32F in noise-equivalent luma levels (segmentation.cc).
#pragma once

#include <opencv2/core.hpp>

#include <array>

namespace mcv {

// The odd size of the Gaussian kernel that a blur of `size` px asks for:
// even sizes round up, 0 or 1 is no blur (0).
int OddKernel(int size);

// Working images of the edge rules, kept by the caller between frames so a
// stream does not allocate per frame.
using EdgeWork = std::array<cv::Mat, 4>;

// The half-coverage rule, on `mask` (CV_8UC1, 0 or 255, the evidence's
// size) in place. An anti-aliased boundary pixel mixes object and belt in
// proportion to its coverage, so its evidence is that fraction of the
// object's. A silhouette pixel of the outline is kept when, for the luma or
// the chroma cue, its evidence is at least half the cue's local object
// level (the largest evidence of a mask pixel in the window around it),
// and that level is above `weak` (so noise cannot vote); otherwise it is
// cleared.
//   - The window is as wide as the blur kernel (OddKernel(blur), at least
//     3x3): blurring spreads an edge over that width, so the full object
//     level is found only that far inside. (Subsampled chroma spreads its
//     edges further, but a wider window there loses dark undersides, where
//     the chroma level keeps rising inwards, more than it gains at bright
//     edges: one window for both.)
//   - Pixels a whole window inside the outline are the interior: kept
//     whatever their level (a dark part next to a bright one is not an
//     edge).
// e_chroma is empty without chroma. Only the silhouettes' bounding box,
// grown by a window, is read and written.
void HalfCoverageEdges(const cv::Mat& e_luma, const cv::Mat& e_chroma, double weak, int blur,
                       cv::Mat* mask, EdgeWork* work);

// Soft edges, on the hard `mask` of HalfCoverageEdges in place: along its
// outline, each pixel's coverage by the object, 0..255, read from the
// anti-aliased edge as its evidence over the object's local level (the
// same level and window as the half-coverage rule, the larger fraction of
// the two cues). Mask pixels stay >= 128 and belt pixels <= 127, so
// thresholding at 128 gives the hard mask back. Belt pixels within a
// window of the silhouette get their fraction too; the interior (a window
// inside the outline) stays 255 and the rest 0.
void SoftEdges(const cv::Mat& e_luma, const cv::Mat& e_chroma, double weak, int blur, cv::Mat* mask,
               EdgeWork* work);

}  // namespace mcv
