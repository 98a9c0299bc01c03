// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/adaptive.h"

#include <algorithm>
#include <cmath>

namespace mcv {

VolumeEstimate EstimateVolumeAdaptive(const std::vector<View>& views, const Box& box,
                                      const EstimatorParams& params, double target_rel_error,
                                      uint64_t max_points, AdaptiveInfo* info) {
  AdaptiveInfo local;
  if (!info) info = &local;
  *info = AdaptiveInfo();
  VolumeEstimate first = EstimateVolume(views, box, params);
  info->batches = 1;
  auto relative = [](double v, double se) { return v > 0 ? se / v : 0.0; };
  if (target_rel_error <= 0 || first.points == 0 || first.raw_volume_mm3 <= 0) {
    info->reached = target_rel_error <= 0 || first.raw_volume_mm3 <= 0;
    return first;
  }
  const bool qmc = params.sampler != SamplerKind::kRandom;
  const double rate = qmc ? 5.0 / 6.0 : 0.5;  // se ~ N^-rate
  // Weighted sums of the batch estimates (raw, before the adjustment).
  double w_sum = 0, wv_sum = 0, w2se2_sum = 0;
  uint64_t points = 0, hits = 0;
  auto add = [&](const VolumeEstimate& e) {
    const double w = std::pow(double(e.points), 2 * rate);
    w_sum += w;
    wv_sum += w * e.raw_volume_mm3;
    w2se2_sum += w * w * e.raw_stderr_mm3 * e.raw_stderr_mm3;
    points += e.points;
    hits += e.hits;
  };
  add(first);
  double volume = wv_sum / w_sum, se = std::sqrt(w2se2_sum) / w_sum;
  while (relative(volume, se) > target_rel_error && points < max_points) {
    // Points to reach the target at this rate, from the error so far.
    const double wanted = double(points) *
                          std::pow(relative(volume, se) / target_rel_error, 1 / rate);
    const double total = std::min(1.1 * wanted, 1e18);
    uint64_t next = total > double(points) ? static_cast<uint64_t>(total) - points : 0;
    next = std::max(next, points);      // at least double what is there
    next = std::min(next, 8 * points);  // a noisy early error must not overshoot wildly
    next = std::min(next, max_points - points);
    if (next == 0) break;
    EstimatorParams p = params;
    p.points = next;
    p.seed = MixSeed(params.seed ^ MixSeed(0xada9717eull + info->batches));
    const VolumeEstimate e = EstimateVolume(views, box, p);
    ++info->batches;
    if (e.points == 0) break;
    add(e);
    volume = wv_sum / w_sum;
    se = std::sqrt(w2se2_sum) / w_sum;
  }
  info->reached = relative(volume, se) <= target_rel_error;
  VolumeEstimate est = first;
  est.points = points;
  est.hits = hits;
  est.raw_volume_mm3 = volume;
  est.raw_stderr_mm3 = se;
  est.volume_mm3 = volume * params.adjustment;
  est.stderr_mm3 = se * params.adjustment;
  return est;
}

}  // namespace mcv
