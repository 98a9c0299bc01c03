// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "segment/threshold.h"

#include "segment/grey_fast.h"

#include <cmath>
#include <stdexcept>

namespace mcv {

std::array<double, 256> Histogram(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("Histogram: expected CV_8UC1");
  LevelCounts counts;
  for (int r = 0; r < grey.rows; ++r) counts.Add(grey.ptr<uint8_t>(r), grey.cols);
  return counts.Histogram();
}

double IterativeThreshold(const std::array<double, 256>& histogram, double epsilon) {
  double total = 0, moment = 0;
  for (int i = 0; i < 256; ++i) {
    total += histogram[i];
    moment += i * histogram[i];
  }
  if (total <= 0) return 0;
  double t = moment / total;
  double mean_low = t, mean_high = t;
  for (int iteration = 0; iteration < 1000; ++iteration) {
    double n_low = 0, m_low = 0;
    for (int i = 0; i < 256 && i <= t; ++i) {
      n_low += histogram[i];
      m_low += i * histogram[i];
    }
    const double n_high = total - n_low, m_high = moment - m_low;
    if (n_low > 0) mean_low = m_low / n_low;
    if (n_high > 0) mean_high = m_high / n_high;
    const double next = 0.5 * (mean_low + mean_high);
    const bool converged = std::abs(next - t) < epsilon;
    t = next;
    if (converged) break;
  }
  return t;
}

double OtsuThreshold(const std::array<double, 256>& histogram) {
  double total = 0, moment = 0;
  for (int i = 0; i < 256; ++i) {
    total += histogram[i];
    moment += i * histogram[i];
  }
  if (total <= 0) return 0;
  // Between-class variance (scaled by total^2) for the split {<= t}, {> t}.
  std::array<double, 256> between{};
  double n_low = 0, m_low = 0, best = -1;
  for (int t = 0; t < 256; ++t) {
    n_low += histogram[t];
    m_low += t * histogram[t];
    const double n_high = total - n_low;
    if (n_low <= 0 || n_high <= 0) {
      between[t] = -1;
      continue;
    }
    const double d = m_low * total - moment * n_low;  // = n_low*n_high*(mu_low - mu)*total/...
    between[t] = d * d / (n_low * n_high);
    best = std::max(best, between[t]);
  }
  if (best < 0) {
    // One level only: everything at or below it is background.
    for (int t = 0; t < 256; ++t)
      if (histogram[t] > 0) return t;
    return 0;
  }
  const double tolerance = best * 1e-12;
  int first = -1, last = -1;
  for (int t = 0; t < 256; ++t) {
    if (between[t] >= best - tolerance) {
      if (first < 0) first = t;
      last = t;
    }
  }
  return 0.5 * (first + last);
}

double RobustSigmaFromHistogram(const double* histogram, int bins) {
  double total = 0;
  for (int i = 0; i < bins; ++i) total += histogram[i];
  if (total <= 0) return 0;
  // Value below which a fraction q of the samples lie, bin i spread
  // uniformly over [i - 0.5, i + 0.5].
  auto quantile = [&](double q) {
    const double target = q * total;
    double cumulative = 0;
    for (int i = 0; i < bins; ++i) {
      if (histogram[i] > 0 && cumulative + histogram[i] >= target)
        return i - 0.5 + (target - cumulative) / histogram[i];
      cumulative += histogram[i];
    }
    return bins - 0.5;
  };
  return (quantile(0.75) - quantile(0.25)) / 1.349;
}

double QuarterSigma(const QuarterCounts& counts) {
  std::array<double, 513> hist;
  for (int i = 0; i < 513; ++i) hist[i] = counts[i];
  return RobustSigmaFromHistogram(hist.data(), 513) / 4.0;
}

}  // namespace mcv
