// One measurement per object on a moving belt: objects are followed from
// frame set to frame set by their footprint on the belt, measured in every
// set where they are fully inside every view, and reported once, when they
// leave, with the volume combined over those sets. Sets where a view's
// silhouette of the object merges with a neighbour's (record.shared_views)
// are combined only when the object had no set without one.
#pragma once

#include "core/record.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace mcv {

enum class CombineKind { kMedian, kMean };

struct TrackerParams {
  double gate_mm = 30;    // largest footprint move between two sets still the same object
  int max_missed = 2;     // sets an object may go unseen before it is taken as gone
  CombineKind combine = CombineKind::kMedian;
};

// An object seen in one set: where it is, whether it was fully in every
// view, and its measurement in that set.
struct Observation {
  cv::Point2d footprint_mm;
  bool clear = false;
  MeasurementRecord record;
};

class ObjectTracker {
 public:
  explicit ObjectTracker(const TrackerParams& params = {});

  // The objects of one frame set (any order). Returns the records of the
  // objects that have left the view, in id order.
  std::vector<MeasurementRecord> Update(const std::vector<Observation>& observations);
  // End of stream: the records of every object still followed, in id order.
  std::vector<MeasurementRecord> Finish();
  size_t tracked() const { return tracks_.size(); }

 private:
  struct Track {
    int64_t id = 0;
    cv::Point2d last;
    cv::Point2d velocity;
    int updates = 0;
    int missed = 0;
    std::vector<MeasurementRecord> clear;    // sets with the object fully in view, alone in every view
    std::vector<MeasurementRecord> shared;   // fully in view, some view shared with a neighbour
    std::vector<MeasurementRecord> partial;  // the others
    void Add(const Observation& obs) {
      if (!obs.clear)
        partial.push_back(obs.record);
      else
        (obs.record.shared_views.empty() ? clear : shared).push_back(obs.record);
    }
  };
  MeasurementRecord Combine(const Track& track) const;

  TrackerParams params_;
  std::vector<Track> tracks_;
  int64_t next_id_ = 0;
};

// Combines one object's per-set measurements: median (or mean) of the
// volumes; the standard error of the mean is sqrt(sum se^2) / n, that of the
// median 1.2533 times it (its asymptotic efficiency for normal errors).
// shared_views is the union of the sets' shared views.
MeasurementRecord CombineRecords(const std::vector<MeasurementRecord>& sets, CombineKind kind);

}  // namespace mcv
