// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The measurement settings the production tests share: the default method
// and bounds, 200,000 points, and the seed the test names (one per
// measurement, so the errors of two measurements compared are independent).
#pragma once

#include "core/measure.h"

#include <cstdint>

namespace mcv {

inline MeasureParams Params(uint64_t seed) {
  MeasureParams p;
  p.estimator.points = 200000;
  p.estimator.seed = seed;
  return p;
}

}  // namespace mcv
