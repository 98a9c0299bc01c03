// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Stopping a measurement that is under way. A caller that may need to stop
// one (the element on a flush or on going to READY) hands the estimators a
// flag; they look at it between chunks of points, voxels or cells (at most
// a few thousand point-view tests apart) and, once it is set, give up by
// throwing Cancelled. No partial result is returned: a stopped measurement
// was not made.
#pragma once

#include <atomic>
#include <stdexcept>

namespace mcv {

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("the measurement was stopped") {}
};

// Null: never stopped.
using CancelFlag = const std::atomic<bool>*;

inline bool IsCancelled(CancelFlag flag) { return flag && flag->load(std::memory_order_relaxed); }

inline void ThrowIfCancelled(CancelFlag flag) {
  if (IsCancelled(flag)) throw Cancelled();
}

}  // namespace mcv
