// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The automatic threshold and the noise level of the segmenter: histograms
// of grey levels (or of difference levels), the thresholds that split them,
// and robust spreads of quantised samples.
#pragma once

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cstdint>

namespace mcv {

enum class ThresholdMethod { kIterative, kOtsu, kFixed };

// Gonzalez & Woods' iterative (isodata) threshold on a 256-bin histogram:
// start at the mean, repeat T = (mean below T + mean above T) / 2 until it
// moves by less than `epsilon`. Returns the threshold in grey levels; pixels
// with value > T are foreground. An empty histogram gives 0; a histogram with
// all its mass on one side of T keeps that side's mean for the empty one.
double IterativeThreshold(const std::array<double, 256>& histogram, double epsilon = 0.5);
// Otsu's threshold: the level t maximising the between-class variance of
// {<= t} and {> t}. Where several levels tie (an empty gap between two
// modes), returns the middle of the tied range.
double OtsuThreshold(const std::array<double, 256>& histogram);
// The 256-bin histogram of a CV_8UC1 image (any stride). Throws
// std::invalid_argument for another type.
std::array<double, 256> Histogram(const cv::Mat& grey);

// Robust standard deviation from a histogram of integer-valued samples
// (bin i holds value i + offset): interquartile range / 1.349, with the
// quartiles interpolated inside bins so quantised data is handled.
double RobustSigmaFromHistogram(const double* histogram, int bins);

// Quarter-level histogram over [-64, 64] (513 bins) for robust noise
// estimates of float differences; values beyond land in the end bins.
// Integer counts: exact, and cheaper per sample than a double add.
using QuarterCounts = std::array<uint32_t, 513>;

inline void AddQuarter(float value, QuarterCounts* hist) {
  // Nearest bin; the offset keeps the argument positive so the cast rounds.
  const float at = std::clamp(value * 4.0f + 256.5f, 0.0f, 512.0f);
  ++(*hist)[static_cast<int>(at)];
}

// Robust std (in levels) of the samples of a quarter-level histogram.
double QuarterSigma(const QuarterCounts& counts);

}  // namespace mcv
