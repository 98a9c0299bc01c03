// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/frame_set.h"

#include "core/sampler.h"

#include <opencv2/imgproc.hpp>

#include <memory>

#include <utility>

namespace mcv {

std::vector<FrameFate> MatchFrames(const std::vector<uint64_t>& running_times_ns,
                                   uint64_t tolerance_ns, uint64_t* set_time_ns) {
  const std::vector<uint64_t>& rt = running_times_ns;
  std::vector<FrameFate> fate(rt.size(), FrameFate::kInSet);
  const uint64_t window = tolerance_ns > kNoTimeNs / 2 ? kNoTimeNs : 2 * tolerance_ns;
  size_t best_count = 0;
  uint64_t best_end = kNoTimeNs;
  for (uint64_t end : rt) {
    if (end == kNoTimeNs) continue;
    size_t count = 0;
    for (uint64_t t : rt)
      if (t != kNoTimeNs && t <= end && end - t < window) count++;
    if (count > best_count || (count == best_count && end > best_end)) {
      best_count = count;
      best_end = end;
    }
  }
  *set_time_ns = best_end;
  if (best_end == kNoTimeNs) return fate;
  for (size_t i = 0; i < rt.size(); ++i) {
    if (rt[i] == kNoTimeNs) continue;
    if (rt[i] <= best_end && best_end - rt[i] >= window) fate[i] = FrameFate::kStale;
    else if (rt[i] > best_end) fate[i] = FrameFate::kAhead;
  }
  return fate;
}

FrameSetMeasurer::FrameSetMeasurer(const TrackerParams& tracker)
    : tracker_(tracker), passage_(tracker.combine == CombineKind::kPassage) {}

namespace {

// The object's share of the set for its passage. Soft masks: the object's
// pixels of the full soft mask near its own region (two pixels around it),
// so that the passage reads the coverage of its outline, as separated on
// the hard masks.
std::shared_ptr<const PassageSet> PassageShare(const ObjectViews& obj,
                                               const std::vector<View>& views, bool soft,
                                               uint64_t set_index, int64_t time_ns,
                                               const MeasurementRecord& record) {
  if (!soft) return std::make_shared<PassageSet>(MakePassageSet(obj, set_index, time_ns, record));
  ObjectViews with_soft = obj;
  for (size_t v = 0; v < with_soft.views.size() && v < views.size(); ++v) {
    cv::Mat keep;
    cv::dilate(obj.views[v].mask, keep, cv::Mat(), cv::Point(-1, -1), 2);
    with_soft.views[v].mask = cv::Mat::zeros(views[v].mask.size(), CV_8UC1);
    views[v].mask.copyTo(with_soft.views[v].mask, keep);
  }
  return std::make_shared<PassageSet>(MakePassageSet(with_soft, set_index, time_ns, record));
}

}  // namespace

FrameSetResult FrameSetMeasurer::Measure(std::vector<View>& views,
                                         const std::vector<std::string>& names, int top,
                                         const SetStamp& stamp, const FrameSetParams& params) {
  FrameSetResult out;
  if (views.size() < params.min_views) {
    out.skipped = SetSkip::kTooFewViews;
    return out;
  }
  const bool per_object = params.trigger == TriggerKind::kPerObject;
  if (per_object && top < 0) {
    out.skipped = SetSkip::kNoTopView;
    return out;
  }

  const uint64_t set_index = sets_;
  auto stamp_record = [&](MeasurementRecord& r) {
    r.missing = stamp.missing;
    if (!r.missing.empty()) r.complete = false;
    r.views = static_cast<int>(views.size());
    r.set_index = set_index;
    r.pts_ns = stamp.pts_ns;
    r.running_time_ns = stamp.running_time_ns;
    r.utc = stamp.utc;
    r.lane = params.identity.lane;
    r.software = params.identity.software;
    r.calibration = params.identity.calibration;
    r.seed = params.seed;
  };
  MeasureParams mp = params.measure;
  mp.estimator.seed = MixSeed(params.seed + set_index);
  mp.top_view = top;
  const SeparateParams& sp = params.separate;

  // Each mask is read once, and only where its extent is used: the top
  // view's decides whether several objects are in view, and with one object
  // all of them serve Measure's checks and box. Without the top view,
  // objects cannot be told apart: one measurement of the set.
  extents_.resize(views.size());
  std::vector<ObjectViews> objects;
  if (top >= 0) {
    if (!per_object) ScanMask(views[top].mask, &extents_[top]);
    if (per_object || CountObjects(views[top].mask, extents_[top], sp.min_area_px) > 1)
      objects = SeparateObjects(views, top, sp);
  }

  if (per_object) {
    std::vector<Observation> seen;
    for (ObjectViews& obj : objects) {
      // SeparateObjects gives the top view's object as its component, 255
      // on every pixel of any coverage: soft masks get their coverage back
      // there, so that the top view's outline is the soft mask's (inside
      // from one half) as in the other views, not the component's.
      if (mp.soft_masks && !views[top].mask.empty()) {
        cv::Mat soft = cv::Mat::zeros(views[top].mask.size(), CV_8UC1);
        views[top].mask.copyTo(soft, obj.views[top].mask);
        obj.views[top].mask = soft;
      }
      Observation o;
      o.footprint_mm = obj.footprint_mm;
      o.record = MeasureObject(obj, names, mp);
      stamp_record(o.record);
      o.clear = obj.bounded && obj.clear_of_border && o.record.complete;
      if (passage_)
        o.passage = PassageShare(obj, views, mp.soft_masks, set_index, stamp.running_time_ns,
                                 o.record);
      out.shown.push_back(o.record);
      seen.push_back(std::move(o));
    }
    const uint64_t jumps = tracker_.jumps();
    // The set is taken from here on: a passage measurement stopped by the
    // cancel flag leaves its object's record for the next set or Finish.
    try {
      out.records = tracker_.Update(seen);
    } catch (const Cancelled&) {
      out.deferred = true;
    }
    if (tracker_.jumps() > jumps) out.track_jump_mm = tracker_.largest_jump_mm();
    for (const MeasurementRecord& r : out.records) out.shown.push_back(r);
  } else if (objects.size() > 1) {
    // Several objects in one set: each measured on its own.
    for (ObjectViews& obj : objects) {
      MeasurementRecord r = MeasureObject(obj, names, mp);
      stamp_record(r);
      out.records.push_back(std::move(r));
    }
  } else {
    // Soft masks are made hard inside Measure, which then scans those.
    if (!mp.soft_masks)
      for (size_t i = 0; i < views.size(); ++i)
        if (static_cast<int>(i) != top) ScanMask(views[i].mask, &extents_[i]);
    MeasurementRecord r = mp.soft_masks || top < 0 ? mcv::Measure(views, names, mp)
                                                   : mcv::Measure(views, names, mp, extents_);
    stamp_record(r);
    out.records.push_back(std::move(r));
  }
  sets_++;
  AssignRecordIds(&out.records);
  if (!per_object) out.shown = out.records;
  return out;
}

std::vector<MeasurementRecord> FrameSetMeasurer::Finish() {
  std::vector<MeasurementRecord> out = tracker_.Finish();
  AssignRecordIds(&out);
  return out;
}

}  // namespace mcv
