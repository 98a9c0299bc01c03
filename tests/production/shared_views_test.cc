// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Two objects whose silhouettes merge in a side view for part of their
// passage. Inside one object's box such a view cannot say which pixels are
// whose (binary silhouettes), so the object's hull takes in part of the
// neighbour's cone: the measured volume is an upper bound there. The
// element therefore names those views (shared-views) and the per-object
// record combines only the sets without one, which agree with the object
// measured alone.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/measure.h"
#include "core/objects.h"
#include "core/tracker.h"
#include "render/renderer.h"
#include "render/shapes.h"
#include "production_params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

namespace mcv {
namespace {

using ShapePtr = std::shared_ptr<const Shape>;

std::vector<cv::Mat> Masks(const std::vector<Camera>& rig, const ShapePtr& shape) {
  Scene scene;
  scene.objects = {shape};
  std::vector<cv::Mat> masks;
  for (const Camera& cam : rig) masks.push_back(RenderMask(cam, scene));
  return masks;
}

std::vector<View> ViewsOf(const std::vector<Camera>& rig, const std::vector<cv::Mat>& masks) {
  std::vector<View> views;
  for (size_t v = 0; v < rig.size(); ++v) views.push_back({rig[v], masks[v]});
  return views;
}

// Two balls of radius 30 mm in line along the belt, 150 mm apart (the belt
// travels +x), moved 20 mm per set from where the leading ball is at -120 mm
// of the rig centre to +240 mm. Ground truth from their masks rendered
// alone (the scene's mask is exactly their union): while the trailing ball
// is still near the west edge, the east camera sees it behind the leading
// one; while the leading ball nears the east edge, the west camera sees the
// leading one behind the trailing one; in between no view sees them touch.
TEST(SharedViews, PerObjectRecordUsesOnlySetsWithoutASharedView) {
  const std::vector<Camera> rig = DefaultRig();
  const cv::Vec3d c = DefaultRigCentre();
  const double radius = 30, spacing = 150, step = 20;
  const int sets = 19;
  TrackerParams tp;
  tp.combine = CombineKind::kMean;  // its standard error is exact: sqrt(sum se^2) / n
  ObjectTracker tracker(tp);
  // Per ball: its measurement alone in each set, and which sets were shared.
  std::map<uint64_t, MeasurementRecord> solo[2];
  std::map<uint64_t, MeasurementRecord> together[2];
  int shared_clear_sets[2] = {0, 0}, unshared_clear_sets[2] = {0, 0};
  size_t named = 0, named_leaking = 0;
  std::vector<MeasurementRecord> records;
  for (int set = 0; set < sets; ++set) {
    const double xa = -120 + step * set;
    const ShapePtr balls[2] = {MakeSphere(c + cv::Vec3d(xa, 0, radius), radius),
                               MakeSphere(c + cv::Vec3d(xa - spacing, 0, radius), radius)};
    const std::vector<cv::Mat> alone[2] = {Masks(rig, balls[0]), Masks(rig, balls[1])};
    std::vector<cv::Mat> both(rig.size());
    for (size_t v = 0; v < rig.size(); ++v) cv::bitwise_or(alone[0][v], alone[1][v], both[v]);

    const std::vector<View> views = ViewsOf(rig, both);
    const std::vector<ObjectViews> objects = SeparateObjects(views, FindTopView(views));
    std::vector<Observation> seen;
    for (const ObjectViews& obj : objects) {
      // Which ball: the nearer footprint.
      const int k = std::abs(obj.footprint_mm.x - (c[0] + xa)) <
                            std::abs(obj.footprint_mm.x - (c[0] + xa - spacing))
                        ? 0
                        : 1;
      // Every view where the neighbour's true silhouette has pixels in this
      // object's mask is named (the detector may name more: it cannot see
      // the true silhouettes).
      std::vector<int> leaking;
      for (size_t v = 0; v < rig.size(); ++v) {
        cv::Mat common;
        cv::bitwise_and(obj.views[v].mask, alone[1 - k][v], common);
        if (cv::countNonZero(common) > 0) {
          leaking.push_back(static_cast<int>(v));
          EXPECT_NE(std::find(obj.shared_views.begin(), obj.shared_views.end(), int(v)),
                    obj.shared_views.end())
              << "set " << set << ", ball " << k << ": view " << v << " holds the neighbour";
        }
      }
      named += obj.shared_views.size();
      named_leaking += leaking.size();
      Observation o;
      o.footprint_mm = obj.footprint_mm;
      o.record = MeasureObject(obj, {}, Params(100 * set + k));
      o.record.set_index = set;
      o.clear = obj.bounded && obj.clear_of_border && o.record.complete;
      EXPECT_EQ(o.record.shared_views.size(), obj.shared_views.size());
      if (o.clear) {
        (obj.shared_views.empty() ? unshared_clear_sets : shared_clear_sets)[k]++;
        MeasurementRecord s = Measure(ViewsOf(rig, alone[k]), {}, Params(100 * set + 50 + k));
        s.set_index = set;
        solo[k][set] = s;
        together[k][set] = o.record;
      }
      seen.push_back(std::move(o));
    }
    for (MeasurementRecord& r : tracker.Update(seen)) records.push_back(std::move(r));
  }
  for (MeasurementRecord& r : tracker.Finish()) records.push_back(std::move(r));

  std::printf("%zu (object, view) pairs named shared, %zu of them holding the neighbour\n", named,
              named_leaking);
  ASSERT_EQ(records.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    // The layout is what the test is about: each ball has both kinds of set.
    ASSERT_GT(shared_clear_sets[k], 0) << "ball " << k;
    ASSERT_GT(unshared_clear_sets[k], 0) << "ball " << k;
    const MeasurementRecord& rec = records[k];
    EXPECT_EQ(rec.object_id, k);  // belt order: the leading ball first
    EXPECT_TRUE(rec.shared_views.empty()) << rec.ToJson();
    EXPECT_TRUE(rec.note.empty()) << rec.ToJson();
    ASSERT_EQ(rec.sets.size(), static_cast<size_t>(unshared_clear_sets[k]));
    std::vector<MeasurementRecord> alone_sets, shared_sets;
    for (uint64_t s : rec.sets) {
      ASSERT_TRUE(solo[k].count(s)) << "set " << s << " was not one with ball " << k << " clear";
      EXPECT_TRUE(together[k][s].shared_views.empty()) << "set " << s;
      alone_sets.push_back(solo[k][s]);
    }
    for (const auto& [s, r] : together[k])
      if (!r.shared_views.empty()) shared_sets.push_back(r);
    const MeasurementRecord alone = CombineRecords(alone_sets, CombineKind::kMean);
    const double se = std::hypot(rec.estimate.stderr_mm3, alone.estimate.stderr_mm3);
    EXPECT_NEAR(rec.estimate.volume_mm3, alone.estimate.volume_mm3, 3 * se)
        << "ball " << k << ": per-object " << rec.ToJson() << "\nalone " << alone.ToJson();
    // What the left-out sets would have given: the same ball, the same
    // positions' alone measurements, plus the neighbour's leak.
    std::vector<MeasurementRecord> solo_of_shared;
    for (const MeasurementRecord& r : shared_sets) solo_of_shared.push_back(solo[k][r.set_index]);
    const MeasurementRecord leak = CombineRecords(shared_sets, CombineKind::kMean);
    const MeasurementRecord leak_alone = CombineRecords(solo_of_shared, CombineKind::kMean);
    std::printf(
        "ball %d: %zu sets combined, %+.2f %% (+- %.2f %%) vs alone; the %zu shared sets "
        "left out measure %+.2f %% (+- %.2f %%) vs alone\n",
        k, rec.sets.size(),
        100 * (rec.estimate.volume_mm3 - alone.estimate.volume_mm3) / alone.estimate.volume_mm3,
        100 * se / alone.estimate.volume_mm3, shared_sets.size(),
        100 * (leak.estimate.volume_mm3 - leak_alone.estimate.volume_mm3) /
            leak_alone.estimate.volume_mm3,
        100 * std::hypot(leak.estimate.stderr_mm3, leak_alone.estimate.stderr_mm3) /
            leak_alone.estimate.volume_mm3);
    // A shared view can only add the neighbour's cone to the hull.
    EXPECT_GT(leak.estimate.volume_mm3 - leak_alone.estimate.volume_mm3,
              -3 * std::hypot(leak.estimate.stderr_mm3, leak_alone.estimate.stderr_mm3));
  }
}

// An object seen fully only while it shares a view: the record is made from
// those sets, names the views and says why.
TEST(SharedViews, OnlySharedSetsAreUsedAndSaidSo) {
  MeasurementRecord a, b;
  a.estimate.volume_mm3 = 1000;
  a.estimate.stderr_mm3 = 10;
  a.complete = true;
  a.shared_views = {"sink_1"};
  b = a;
  b.estimate.volume_mm3 = 1020;
  b.shared_views = {"sink_3"};
  ObjectTracker tracker;
  Observation o;
  o.clear = true;
  o.footprint_mm = {0, 0};
  o.record = a;
  o.record.set_index = 0;
  EXPECT_TRUE(tracker.Update({o}).empty());
  o.footprint_mm = {10, 0};
  o.record = b;
  o.record.set_index = 1;
  EXPECT_TRUE(tracker.Update({o}).empty());
  const std::vector<MeasurementRecord> done = tracker.Finish();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].sets, (std::vector<uint64_t>{0, 1}));
  EXPECT_DOUBLE_EQ(done[0].estimate.volume_mm3, 1010);
  EXPECT_EQ(done[0].shared_views, (std::vector<std::string>{"sink_1", "sink_3"}));
  EXPECT_NE(done[0].note.find("upper bound"), std::string::npos) << done[0].note;
  EXPECT_NE(done[0].ToJson().find("\"shared-views\":[\"sink_1\",\"sink_3\"]"), std::string::npos)
      << done[0].ToJson();

  // With one unshared set besides, only that one is used.
  ObjectTracker mixed;
  o.footprint_mm = {0, 0};
  o.record = a;
  o.record.set_index = 0;
  mixed.Update({o});
  o.footprint_mm = {10, 0};
  o.record = b;
  o.record.shared_views.clear();
  o.record.set_index = 1;
  mixed.Update({o});
  const std::vector<MeasurementRecord> one = mixed.Finish();
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].sets, (std::vector<uint64_t>{1}));
  EXPECT_TRUE(one[0].shared_views.empty());
  EXPECT_TRUE(one[0].note.empty()) << one[0].note;
}

// The spacing from which balls in line along the belt (the mcvscenesrc belt:
// count objects `spacing` apart) never share a view in a set where either of
// them is fully in view (clear of every image border by SeparateParams'
// margin). Masks of one ball alone on a 10 mm grid of belt positions; a pair
// at spacing S is a ball at x and one at x - S. The figure for the paper's
// ball (mcvscenesrc's default, radius 36.8 mm) is printed for
// docs/PIPELINES.md; the test checks that SeparateObjects names east or
// west where they meet below it.
TEST(SharedViews, InLineSpacingWhereEastAndWestStopOverlapping) {
  const std::vector<Camera> rig = DefaultRig();
  const cv::Vec3d c = DefaultRigCentre();
  const double radius = 36.8, grid = 10;
  const int first = -36, last = 36;  // x offsets from the rig centre, in grid steps
  const int margin = SeparateParams().margin_px;
  struct Pose {
    std::vector<cv::Mat> masks;
    std::vector<cv::Rect> rects;
    bool clear = true;
  };
  std::vector<Pose> poses;
  for (int i = first; i <= last; ++i) {
    Pose p;
    p.masks = Masks(rig, MakeSphere(c + cv::Vec3d(i * grid, 0, radius), radius));
    for (const cv::Mat& m : p.masks) {
      const cv::Rect r = cv::boundingRect(m);
      p.rects.push_back(r);
      p.clear = p.clear && r.area() > 0 && r.x >= margin && r.y >= margin &&
                r.x + r.width <= m.cols - margin && r.y + r.height <= m.rows - margin;
    }
    poses.push_back(std::move(p));
  }
  auto overlaps = [&](const Pose& a, const Pose& b, int v) {
    if ((a.rects[v] & b.rects[v]).area() == 0) return false;
    cv::Mat common;
    cv::bitwise_and(a.masks[v], b.masks[v], common);
    return cv::countNonZero(common) > 0;
  };
  // For each spacing (in grid steps), the leading ball's pose index where
  // east or west overlap while either ball is clear; -1 when none.
  const int n = static_cast<int>(poses.size());
  auto in_top = [](const Pose& p) { return p.rects[0].area() > 0 && !TouchesBorder(p.masks[0]); };
  auto worst = [&](int steps, std::vector<int>* other_views, bool both_in_top = false) {
    int at = -1;
    for (int a = steps; a < n; ++a) {
      const Pose& lead = poses[a];
      const Pose& trail = poses[a - steps];
      if (!lead.clear && !trail.clear) continue;
      if (both_in_top && !(in_top(lead) && in_top(trail))) continue;
      for (int v = 1; v < 5; ++v) {
        if (!overlaps(lead, trail, v)) continue;
        if (v == 1 || v == 3) {
          at = a;
        } else if (other_views) {
          other_views->push_back(v);
        }
      }
    }
    return at;
  };
  const int max_steps = n - 1;
  int figure = -1;  // smallest spacing with no overlap there or at any larger spacing
  for (int steps = max_steps; steps >= static_cast<int>(std::ceil(2 * radius / grid)); --steps) {
    if (worst(steps, nullptr) >= 0) break;
    figure = steps;
  }
  ASSERT_GT(figure, 0) << "in-line balls share a view at every spacing up to " << max_steps * grid;
  std::printf(
      "in-line balls of radius %.1f mm: east/west silhouettes of a ball in full view "
      "and its neighbour no longer meet from a spacing of %.0f mm (10 mm grid); at "
      "%.0f mm they still do\n",
      radius, figure * grid, (figure - 1) * grid);
  int figure_top = -1;  // the same while both balls are inside the top view
  for (int steps = max_steps; steps >= static_cast<int>(std::ceil(2 * radius / grid)); --steps) {
    if (worst(steps, nullptr, true) >= 0) break;
    figure_top = steps;
  }
  ASSERT_GT(figure_top, 0);
  std::printf(
      "while both are inside the top view (both found as objects): from %.0f mm; at "
      "%.0f mm they still meet\n",
      figure_top * grid, (figure_top - 1) * grid);
  std::vector<int> others;
  EXPECT_EQ(worst(figure, &others), -1);
  EXPECT_TRUE(others.empty()) << "north/south/top views overlap at the figure";

  // SeparateObjects names east or west wherever they meet below the second
  // figure (three grid steps of spacing checked) while both balls are
  // inside the top view: the top view finds the objects, so a neighbour
  // beyond its field (|x| > ~230 mm from the rig centre) that a side view
  // sees behind the object cannot be told from the object (documented).
  int checked = 0;
  for (int steps = figure_top - 1; steps >= figure_top - 3; --steps)
    for (int a = steps; a < n; ++a) {
      const Pose& lead = poses[a];
      const Pose& trail = poses[a - steps];
      if (!in_top(lead) || !in_top(trail) || (!lead.clear && !trail.clear)) continue;
      if (!overlaps(lead, trail, 1) && !overlaps(lead, trail, 3)) continue;
      std::vector<View> views;
      for (size_t v = 0; v < rig.size(); ++v) {
        cv::Mat both;
        cv::bitwise_or(lead.masks[v], trail.masks[v], both);
        views.push_back({rig[v], both});
      }
      const std::vector<ObjectViews> objects = SeparateObjects(views, FindTopView(views));
      ASSERT_EQ(objects.size(), 2u);
      bool named = false;
      for (const ObjectViews& obj : objects)
        for (int v : obj.shared_views) named = named || v == 1 || v == 3;
      EXPECT_TRUE(named) << "spacing " << steps * grid << " mm, leading ball at "
                         << (first + a) * grid << " mm";
      checked++;
    }
  EXPECT_GT(checked, 0) << "no set below the figure with both balls in the top view";
}

}  // namespace
}  // namespace mcv
