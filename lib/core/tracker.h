// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// One measurement per object on a moving belt: objects are followed from
// frame set to frame set by their footprint on the belt, measured in every
// set where they are fully inside every view, and reported once, when they
// leave, with the volume combined over those sets. Sets where a view's
// silhouette of the object merges with a neighbour's (record.shared_views)
// are combined only when the object had no set without one. With
// CombineKind::kPassage every view in which the object was inside, clear of
// the border and alone, over all the sets where it was fully in view, is
// fused into one passage measurement (core/passage.h) instead.
#pragma once

#include "core/passage.h"
#include "core/record.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace mcv {

// kPassage: one measurement over every usable view of the sets where the
// object was clear and alone (MeasurePassage); the median when that is not
// possible (too few sets, no rigid translation), with the reason as note.
enum class CombineKind { kMedian, kMean, kPassage };

struct TrackerParams {
  double gate_mm = 30;  // largest footprint move between two sets still the same object
  int max_missed = 2;   // sets an object may go unseen before it is taken as gone
  CombineKind combine = CombineKind::kMedian;
  // kPassage: the views kept per object at most (sets evenly thinned beyond
  // it, ThinPassage), and the passage measurement's parameters.
  int max_passage_views = 240;
  PassageParams passage;
};

// An object seen in one set: where it is, whether it was fully in every
// view, and its measurement in that set.
struct Observation {
  cv::Point2d footprint_mm;
  bool clear = false;
  MeasurementRecord record;
  // kPassage: the object's share of the set (MakePassageSet: its views that
  // are inside, clear of the border and alone), for every set where the
  // object was seen, whether clear or not. Null: the set adds no views.
  std::shared_ptr<const PassageSet> passage;
};

// An object's record as it leaves, with its passage measurement when the
// tracker fuses passages (passage.ok false otherwise, or with the reason
// it fell back to the median in passage.note, which the record's note
// repeats).
struct TrackedObject {
  MeasurementRecord record;
  PassageResult passage;
  bool passage_tried = false;  // combine was kPassage and the object had clear sets
};

class ObjectTracker {
 public:
  explicit ObjectTracker(const TrackerParams& params = {});

  // The objects of one frame set (any order). Returns the records of the
  // objects that have left the view, in id order.
  //
  // A passage measurement honours params.passage.estimator.cancel: once
  // the flag is up it throws Cancelled (core/cancel.h). The set's
  // observations are then taken already, and the objects that left keep
  // waiting, in order: the next Update or Finish makes their records
  // first, ahead of its own.
  std::vector<MeasurementRecord> Update(const std::vector<Observation>& observations);
  // End of stream: the records of every object still followed, in id order.
  std::vector<MeasurementRecord> Finish();
  // The same with each object's passage measurement beside its record.
  std::vector<TrackedObject> UpdateObjects(const std::vector<Observation>& observations);
  std::vector<TrackedObject> FinishObjects();
  size_t tracked() const { return tracks_.size(); }
  // Objects that have left but whose records are not yet made.
  size_t waiting() const { return leaving_.size() + ready_.size(); }
  // Objects that seem to have moved further than gate_mm between two sets:
  // a new object found downstream (+x, the belt's direction) of an object
  // that was not found again, within four gates of where it was expected.
  // Each such object is then reported more than once; the fix is a larger
  // gate. The count so far, and the largest such move in mm per set.
  uint64_t jumps() const { return jumps_; }
  double largest_jump_mm() const { return largest_jump_mm_; }

 private:
  struct Track {
    int64_t id = 0;
    cv::Point2d last;
    cv::Point2d velocity;
    int updates = 0;
    int missed = 0;
    // Sets with the object fully in view, alone in every view.
    std::vector<MeasurementRecord> clear;
    std::vector<MeasurementRecord> shared;   // fully in view, some view shared with a neighbour
    std::vector<MeasurementRecord> partial;  // the others
    std::vector<PassageSet> passage;         // kPassage: the clear sets' views
    void Add(const Observation& obs, bool keep_passage, int max_passage_views) {
      if (!obs.clear) partial.push_back(obs.record);
      else (obs.record.shared_views.empty() ? clear : shared).push_back(obs.record);
      // Every set gives the views where the object is inside, clear and
      // alone (MakePassageSet leaves the others out), also one with shared
      // views or where the object is not yet inside every view.
      if (keep_passage && obs.passage && !obs.passage->views.empty()) {
        passage.push_back(*obs.passage);
        ThinPassage(&passage, max_passage_views);
      }
    }
  };
  TrackedObject Combine(const Track& track) const;
  void Leave(std::vector<Track> left);   // into leaving_, in id order
  std::vector<TrackedObject> Resolve();  // leaving_'s records, oldest first

  TrackerParams params_;
  std::vector<Track> tracks_;
  std::vector<Track> leaving_;        // left, record not yet made (a stopped measurement)
  std::vector<TrackedObject> ready_;  // made before a measurement was stopped
  int64_t next_id_ = 0;
  uint64_t jumps_ = 0;
  double largest_jump_mm_ = 0;
};

// Combines one object's per-set measurements: median (or mean) of the
// volumes; the standard error of the mean is sqrt(sum se^2) / n, that of the
// median 1.2533 times it (its asymptotic efficiency for normal errors).
// shared_views is the union of the sets' shared views.
MeasurementRecord CombineRecords(const std::vector<MeasurementRecord>& sets, CombineKind kind);

}  // namespace mcv
