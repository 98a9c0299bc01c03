// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Adaptive N: draw points until the relative standard error falls below a
// target (the element's target-rel-error), capped by max-points.
#pragma once

#include "core/estimator.h"
#include "core/view.h"

#include <cstdint>
#include <vector>

namespace mcv {

struct AdaptiveInfo {
  int batches = 0;       // EstimateVolume calls
  bool reached = false;  // the target was met (else max_points stopped it)
};

// Batch 0 is EstimateVolume(views, box, params) (params.points points, the
// plain seed: when it already meets the target the result is exactly the
// non-adaptive one). While the combined relative standard error exceeds
// target_rel_error and fewer than max_points were drawn, a further batch of
// independent randomizations (seed derived from params.seed and the batch
// number) is drawn, sized from the error so far by the sampler's rate of
// convergence (N^-1/2 random, N^-5/6 scrambled Sobol'), at least as many
// points as drawn so far, at most max_points in all. Batches are combined
// with weights fixed by their sizes alone (w ~ N, or N^(5/3) for Sobol'),
// never by their observed errors, so every batch counts and no draw is
// thrown away; the reported points are all the points drawn (which may pass
// max_points by the estimator's rounding up to whole randomizations, at most
// a fraction 1 / params.replicates of the last batch).
// target_rel_error <= 0 gives the plain estimate.
VolumeEstimate EstimateVolumeAdaptive(const std::vector<View>& views, const Box& box,
                                      const EstimatorParams& params, double target_rel_error,
                                      uint64_t max_points, AdaptiveInfo* info = nullptr);

}  // namespace mcv
