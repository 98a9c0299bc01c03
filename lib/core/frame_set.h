// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// One set of views, from the cameras' newest frames to the records: which
// frames form the set (MatchFrames), and the set measured for the trigger in
// force, with the object tracker (FrameSetMeasurer). This is mcvolume's
// per-set policy; the element only collects frames, maps them and emits
// what comes back. Times are nanoseconds of running time.
#pragma once

#include "core/mask_extent.h"
#include "core/measure.h"
#include "core/objects.h"
#include "core/record.h"
#include "core/tracker.h"
#include "core/view.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mcv {

// No time (GStreamer's GST_CLOCK_TIME_NONE).
constexpr uint64_t kNoTimeNs = UINT64_MAX;

// Where one camera's newest frame stands against the set being formed.
enum class FrameFate {
  kInSet,  // takes part in the set
  kStale,  // older than the set: to be dropped
  kAhead,  // newer than the set: kept for a later one
};

// The set is the largest group of frames within a window of twice
// `tolerance_ns` (ties: the newest group, so that a camera that lags keeps
// being caught up with, as a set anchored at the newest frame would); frames
// older than it are stale, frames newer wait for their own set. With a
// tolerance of half a frame, free-running cameras of any phase always fall
// into one set; a camera whose clock is out of step with the others is left
// out of their sets instead of stopping them. Frames without a time
// (kNoTimeNs) are in the set. `*set_time_ns` gets the newest time of the
// set, or kNoTimeNs when no frame has a time. Any tolerance is valid (the
// window saturates).
std::vector<FrameFate> MatchFrames(const std::vector<uint64_t>& running_times_ns,
                                   uint64_t tolerance_ns, uint64_t* set_time_ns);

// When measurements are made and reported (mcvolume's `trigger`).
enum class TriggerKind {
  kEverySet = 0,   // a record per set (one per object when several are in view)
  kPerObject = 1,  // objects followed across sets, one record each as it leaves
};

struct FrameSetParams {
  TriggerKind trigger = TriggerKind::kEverySet;
  // How each set is measured. Its estimator seed is replaced, set by set,
  // by MixSeed(seed + index of the set), and top_view by the set's top view.
  MeasureParams measure;
  uint64_t seed = 0;
  SeparateParams separate;
  size_t min_views = 2;     // fewer views in a set: not measured
  RecordIdentity identity;  // lane, software and calibration of every record
};

// What the record of a set carries about the set itself.
struct SetStamp {
  std::vector<std::string> missing;  // cameras without a frame in the set
  int64_t pts_ns = -1;               // of the set's first frame; -1: none
  int64_t running_time_ns = -1;      // of the set; -1: none
  std::string utc;                   // capture time (FormatUtc); empty: none
};

// Why a set was not measured.
enum class SetSkip {
  kNone,
  kTooFewViews,  // fewer than min_views
  kNoTopView,    // per-object: objects are told apart in the top view
};

struct FrameSetResult {
  SetSkip skipped = SetSkip::kNone;
  std::vector<MeasurementRecord> records;  // to emit, in order
  std::vector<MeasurementRecord> shown;    // what the operator's picture shows
  // Per-object: > 0 when in this set an object seems to have moved further
  // than the tracker's gate since the last (ObjectTracker::jumps): the
  // largest such move so far, mm. Such objects are reported more than once.
  double track_jump_mm = 0;
  // Per-object, combine=passage: an object's passage measurement was
  // stopped by the cancel flag after the set was taken (its frames are
  // used); the records of the objects that left come, in order, with the
  // next set or Finish.
  bool deferred = false;
};

// Measures sets one after another, keeping what spans sets: the count of
// sets measured (the records' `set`), the objects followed and the masks'
// extent buffers.
class FrameSetMeasurer {
 public:
  explicit FrameSetMeasurer(const TrackerParams& tracker = {});

  // Measures one set. `views` and `names` are in pad order; `top` is the
  // index in `views` of the top camera, or -1 when it has no frame in the
  // set. Throws Cancelled (core/cancel.h) when the estimator's cancel flag
  // goes up, std::bad_alloc, or another std::exception; the set is then not
  // counted.
  FrameSetResult Measure(std::vector<View>& views, const std::vector<std::string>& names, int top,
                         const SetStamp& stamp, const FrameSetParams& params);

  // End of stream: the records of the objects still followed. Throws
  // Cancelled when a passage measurement is stopped; the objects then wait
  // for the next Measure or Finish.
  std::vector<MeasurementRecord> Finish();

  // Objects followed now (trigger=per-object).
  size_t tracked() const { return tracker_.tracked(); }

  // Sets measured so far (the next record's `set`).
  uint64_t sets() const { return sets_; }

 private:
  ObjectTracker tracker_;
  std::vector<MaskExtent> extents_;
  uint64_t sets_ = 0;
  bool passage_ = false;  // combine=passage: every object's share of each set is kept
};

}  // namespace mcv
