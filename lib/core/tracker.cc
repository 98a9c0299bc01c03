// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mcv {

MeasurementRecord CombineRecords(const std::vector<MeasurementRecord>& sets, CombineKind kind) {
  MeasurementRecord out;
  if (sets.empty()) return out;
  const size_t n = sets.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return sets[a].estimate.volume_mm3 < sets[b].estimate.volume_mm3;
  });
  // The representative set: the median's (lower median for even n).
  const MeasurementRecord& rep = sets[order[(n - 1) / 2]];
  out = rep;
  double sum_sq_se = 0, sum_sq_raw_se = 0, mean = 0, raw_mean = 0;
  uint64_t points = 0, hits = 0;
  for (const MeasurementRecord& r : sets) {
    sum_sq_se += r.estimate.stderr_mm3 * r.estimate.stderr_mm3;
    sum_sq_raw_se += r.estimate.raw_stderr_mm3 * r.estimate.raw_stderr_mm3;
    mean += r.estimate.volume_mm3 / n;
    raw_mean += r.estimate.raw_volume_mm3 / n;
    points += r.estimate.points;
    hits += r.estimate.hits;
  }
  const double se_mean = std::sqrt(sum_sq_se) / n, raw_se_mean = std::sqrt(sum_sq_raw_se) / n;
  if (kind == CombineKind::kMean || n < 3) {
    out.estimate.volume_mm3 = mean;
    out.estimate.raw_volume_mm3 = raw_mean;
    out.estimate.stderr_mm3 = se_mean;
    out.estimate.raw_stderr_mm3 = raw_se_mean;
  } else {
    auto median = [&](auto value) {
      std::vector<double> v;
      for (const MeasurementRecord& r : sets) v.push_back(value(r));
      std::sort(v.begin(), v.end());
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    out.estimate.volume_mm3 = median(
        [](const MeasurementRecord& r) { return r.estimate.volume_mm3; });
    out.estimate.raw_volume_mm3 = median(
        [](const MeasurementRecord& r) { return r.estimate.raw_volume_mm3; });
    out.estimate.stderr_mm3 = 1.2533 * se_mean;
    out.estimate.raw_stderr_mm3 = 1.2533 * raw_se_mean;
  }
  out.estimate.points = points;
  out.estimate.hits = hits;
  double var = 0;
  for (const MeasurementRecord& r : sets)
    var += (r.estimate.volume_mm3 - mean) * (r.estimate.volume_mm3 - mean);
  out.spread_mm3 = n > 1 ? std::sqrt(var / (n - 1)) : -1;
  out.sets.clear();
  for (const MeasurementRecord& r : sets) out.sets.push_back(r.set_index);
  out.shared_views.clear();
  for (const MeasurementRecord& r : sets)
    for (const std::string& v : r.shared_views)
      if (std::find(out.shared_views.begin(), out.shared_views.end(), v) == out.shared_views.end())
        out.shared_views.push_back(v);
  std::sort(out.shared_views.begin(), out.shared_views.end());
  out.complete = std::all_of(sets.begin(), sets.end(),
                             [](const MeasurementRecord& r) { return r.complete; });
  return out;
}

ObjectTracker::ObjectTracker(const TrackerParams& params) : params_(params) {}

TrackedObject ObjectTracker::Combine(const Track& track) const {
  TrackedObject out;
  MeasurementRecord& rec = out.record;
  const CombineKind per_set = params_.combine == CombineKind::kMean ? CombineKind::kMean
                                                                    : CombineKind::kMedian;
  if (params_.combine == CombineKind::kPassage && !track.passage.empty()) {
    out.passage_tried = true;
    out.passage = MeasurePassage(track.passage, params_.passage);
    // The sets' median beside the passage: of the sets alone in every view,
    // else of all that were fully in view (an upper bound then).
    const std::vector<MeasurementRecord>& sets = track.clear.empty() ? track.shared : track.clear;
    if (out.passage.ok && !sets.empty()) {
      rec = CombineRecords(sets, per_set);
      out.passage.set_volume_mm3 = rec.estimate.volume_mm3;
      out.passage.set_stderr_mm3 = rec.estimate.stderr_mm3;
      const double adjustment = rec.estimate.adjustment > 0 ? rec.estimate.adjustment : 1.0;
      rec.estimate = out.passage.estimate;
      rec.estimate.adjustment = adjustment;
      rec.estimate.volume_mm3 = out.passage.estimate.raw_volume_mm3 * adjustment;
      rec.estimate.stderr_mm3 = out.passage.estimate.raw_stderr_mm3 * adjustment;
      // `views` stays the sets' (cameras per set); the passage's own count,
      // its sets and its alignment come in their fields.
      rec.views_used = out.passage.views_used;
      rec.alignment_residual_mm = out.passage.alignment_residual_mm;
      rec.set_volume_mm3 = out.passage.set_volume_mm3;
      rec.sets = out.passage.sets;
      rec.shared_views.clear();  // the passage used no shared view
      rec.object_id = track.id;
      return out;
    }
  }
  if (!track.clear.empty()) {
    rec = CombineRecords(track.clear, per_set);
  } else if (!track.shared.empty()) {
    // Fully seen only while a neighbour's silhouette merged with its own in
    // some view: the best there is, an upper bound, and said so.
    rec = CombineRecords(track.shared, per_set);
    std::string list;
    for (const std::string& v : rec.shared_views) list += (list.empty() ? "" : ", ") + v;
    rec.note = "every set with the object fully in view shares a view with a neighbour (" + list +
               "): the volume is an upper bound";
  } else {
    // Never fully inside every view: what its sets allow, flagged.
    rec = CombineRecords(track.partial, per_set);
    rec.complete = false;
    rec.note = "never fully inside every view (" + std::to_string(track.partial.size()) +
               " partial sets)";
  }
  if (out.passage_tried && !out.passage.ok) {
    out.passage.set_volume_mm3 = rec.estimate.volume_mm3;
    out.passage.set_stderr_mm3 = rec.estimate.stderr_mm3;
    rec.note = rec.note.empty() ? out.passage.note : out.passage.note + "; " + rec.note;
  }
  rec.object_id = track.id;
  return out;
}

namespace {

std::vector<MeasurementRecord> RecordsOf(std::vector<TrackedObject> objects) {
  std::vector<MeasurementRecord> records;
  for (TrackedObject& o : objects) records.push_back(std::move(o.record));
  return records;
}

}  // namespace

std::vector<MeasurementRecord> ObjectTracker::Update(const std::vector<Observation>& observations) {
  return RecordsOf(UpdateObjects(observations));
}

std::vector<MeasurementRecord> ObjectTracker::Finish() { return RecordsOf(FinishObjects()); }

std::vector<TrackedObject> ObjectTracker::UpdateObjects(
    const std::vector<Observation>& observations) {
  // Where each track's object should be now.
  std::vector<cv::Point2d> predicted(tracks_.size());
  for (size_t t = 0; t < tracks_.size(); ++t)
    predicted[t] = tracks_[t].last + tracks_[t].velocity * (1 + tracks_[t].missed);
  // Greedy nearest matching of predicted footprints to observations.
  struct Pair {
    double dist;
    size_t track, obs;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < tracks_.size(); ++t) {
    for (size_t o = 0; o < observations.size(); ++o) {
      const double d = cv::norm(observations[o].footprint_mm - predicted[t]);
      if (d <= params_.gate_mm) pairs.push_back({d, t, o});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.dist < b.dist; });
  std::vector<int> track_of(observations.size(), -1);
  std::vector<bool> track_used(tracks_.size(), false);
  for (const Pair& p : pairs) {
    if (track_used[p.track] || track_of[p.obs] >= 0) continue;
    track_used[p.track] = true;
    track_of[p.obs] = static_cast<int>(p.track);
  }
  for (size_t o = 0; o < observations.size(); ++o) {
    if (track_of[o] < 0) continue;
    Track& t = tracks_[track_of[o]];
    const Observation& obs = observations[o];
    const cv::Point2d step = (obs.footprint_mm - t.last) * (1.0 / (1 + t.missed));
    t.velocity = t.updates == 1 ? step : 0.5 * (t.velocity + step);
    t.last = obs.footprint_mm;
    t.missed = 0;
    t.updates++;
    t.Add(obs, params_.combine == CombineKind::kPassage, params_.max_passage_views);
  }
  // New objects, numbered in belt order: the one furthest along (+x) first.
  std::vector<size_t> fresh;
  for (size_t o = 0; o < observations.size(); ++o)
    if (track_of[o] < 0) fresh.push_back(o);
  std::sort(fresh.begin(), fresh.end(), [&](size_t a, size_t b) {
    return observations[a].footprint_mm.x > observations[b].footprint_mm.x;
  });
  // A new object just downstream of one that was not found again, beyond
  // the gate but within four: most likely the same object, moved too far.
  for (size_t o : fresh) {
    for (size_t t = 0; t < tracks_.size(); ++t) {
      if (track_used[t]) continue;
      const cv::Point2d off = observations[o].footprint_mm - predicted[t];
      if (off.x > 0 && std::abs(off.y) <= params_.gate_mm && cv::norm(off) <= 4 * params_.gate_mm) {
        jumps_++;
        // Per set: a track missed for a while last stood several sets ago.
        const double per_set = cv::norm(observations[o].footprint_mm - tracks_[t].last) /
                               (1 + tracks_[t].missed);
        largest_jump_mm_ = std::max(largest_jump_mm_, per_set);
        break;
      }
    }
  }
  std::vector<Track> added;
  for (size_t o : fresh) {
    Track t;
    t.id = next_id_++;
    t.last = observations[o].footprint_mm;
    t.updates = 1;
    t.Add(observations[o], params_.combine == CombineKind::kPassage, params_.max_passage_views);
    added.push_back(std::move(t));
  }
  // Objects not seen for more than max_missed sets have left: they wait
  // in leaving_ until their records are made.
  std::vector<Track> kept, left;
  for (size_t t = 0; t < tracks_.size(); ++t) {
    if (!track_used[t] && ++tracks_[t].missed > params_.max_missed)
      left.push_back(std::move(tracks_[t]));
    else kept.push_back(std::move(tracks_[t]));
  }
  for (Track& t : added) kept.push_back(std::move(t));
  tracks_ = std::move(kept);
  Leave(std::move(left));
  return Resolve();
}

std::vector<TrackedObject> ObjectTracker::FinishObjects() {
  std::vector<Track> left = std::move(tracks_);
  tracks_.clear();
  Leave(std::move(left));
  return Resolve();
}

void ObjectTracker::Leave(std::vector<Track> left) {
  std::sort(left.begin(), left.end(), [](const Track& a, const Track& b) { return a.id < b.id; });
  for (Track& t : left) leaving_.push_back(std::move(t));
}

std::vector<TrackedObject> ObjectTracker::Resolve() {
  // One object at a time, each taken off leaving_ only once its record is
  // made: a Cancelled thrown by a passage measurement leaves it, and every
  // object after it, for the next call.
  while (!leaving_.empty()) {
    ready_.push_back(Combine(leaving_.front()));
    leaving_.erase(leaving_.begin());
  }
  std::vector<TrackedObject> done = std::move(ready_);
  ready_.clear();
  return done;
}

}  // namespace mcv
