// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The passage hull (core/passage.h) on passages rendered with exact masks
// past the default rig: the crops are ordinary views, the views of a
// passage are bounded, the displacements are found to well under a
// quarter millimetre, the fused volume of a ball and of an ellipsoid is
// within 0.5 % of the exact visual hull of the views fused (plus three
// standard errors) at 640x480 and 1280x720, an object that rolls falls back
// to the median, and the tracker gives one passage record per object.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/measure.h"
#include "core/objects.h"
#include "core/passage.h"
#include "core/tracker.h"
#include "scaled_rig.h"
#include "render/renderer.h"
#include "render/shapes.h"

#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace mcv {
namespace {

using devdata::DefaultRigAt;

using ShapeAt = std::function<std::shared_ptr<const Shape>(const cv::Vec3d& position, double x)>;

struct Passage {
  std::vector<PassageSet> sets;
  int views() const {
    int n = 0;
    for (const PassageSet& s : sets) n += static_cast<int>(s.views.size());
    return n;
  }
  int full() const {
    int n = 0;
    for (const PassageSet& s : sets) n += s.full;
    return n;
  }
  std::vector<cv::Vec3d> position;  // per set index: the object's true position
  std::vector<Observation> observations;
  double exact_mm3 = 0;
};

// The object moved along the belt from -span to +span (mm, about the rig
// centre) in steps; every set where the top view sees it gives a passage
// set of its usable views (exact masks, SeparateObjects, Measure for the
// set's own volume).
Passage RenderPassage(int width, const ShapeAt& shape_at, double step_mm, double y_mm,
                      double span_mm = 200) {
  const std::vector<Camera> rig = DefaultRigAt(width);
  Passage p;
  MeasureParams mp;
  mp.estimator.points = 20000;
  uint64_t set = 0;
  for (double x = -span_mm; x <= span_mm + 1e-9; x += step_mm, ++set) {
    const cv::Vec3d pos = DefaultRigCentre() + cv::Vec3d(x, y_mm, 0);
    Scene scene;
    std::shared_ptr<const Shape> shape = shape_at(pos, x);
    p.exact_mm3 = shape->VolumeMm3();
    scene.Add(shape);
    std::vector<View> views(rig.size());
    for (size_t i = 0; i < rig.size(); ++i) {
      views[i].camera = rig[i];
      views[i].mask = RenderMask(rig[i], scene);
    }
    p.position.push_back(pos);
    const std::vector<ObjectViews> objects = SeparateObjects(views, 0);
    if (objects.size() != 1) continue;
    const ObjectViews& obj = objects[0];
    Observation o;
    o.footprint_mm = obj.footprint_mm;
    o.record = MeasureObject(obj, {"top", "east", "north", "west", "south"}, mp);
    o.record.set_index = set;
    o.clear = obj.bounded && obj.clear_of_border && o.record.complete;
    o.passage = std::make_shared<PassageSet>(MakePassageSet(obj, set, -1, o.record));
    if (!o.passage->views.empty()) p.sets.push_back(*o.passage);
    p.observations.push_back(o);
  }
  return p;
}

// The exact visual hull of an ellipsoid {c + A y : |y| <= 1} above the belt
// seen by every camera of the rig at each of the sets' positions, in the
// reference set's frame: the least any silhouette fusion can measure.
VolumeEstimate ExactPassageHull(const std::vector<Camera>& rig, const Passage& p,
                                const PassageResult& r, const cv::Matx33d& A,
                                const cv::Vec3d& centre_offset) {
  const cv::Matx33d Ainv = A.inv();
  const cv::Vec3d centre = p.position[r.reference_set] + centre_offset;
  std::vector<cv::Vec3d> eyes;  // camera centres in the unit-sphere frame
  for (size_t k = 0; k < r.sets.size(); ++k)
    for (int v : r.set_views[k])
      eyes.push_back(Ainv * (rig[v].Centre() -
                             (p.position[r.sets[k]] - p.position[r.reference_set]) - centre));
  EstimatorParams ep;
  ep.points = 400000;
  return EstimateVolume(
      [&](const cv::Vec3d& x) {
        if (x[2] < 0) return false;
        const cv::Vec3d y = Ainv * (x - centre);
        for (const cv::Vec3d& c : eyes) {
          const cv::Vec3d dir = y - c;
          const double s = std::max(0.0, -c.dot(dir) / dir.dot(dir));
          const cv::Vec3d q = c + s * dir;
          if (q.dot(q) > 1) return false;
        }
        return true;
      },
      r.estimate.box, ep);
}

ShapeAt Ball(double r) {
  return [r](const cv::Vec3d& p, double) { return MakeSphere(p + cv::Vec3d(0, 0, r), r); };
}

ShapeAt Ellipsoid(const cv::Vec3d& axes, double yaw_deg, double roll_deg_per_mm = 0) {
  return [=](const cv::Vec3d& p, double x) {
    return MakeEllipsoid(
        Pose::FromYawRollPitch(yaw_deg, 0, roll_deg_per_mm * x, p + cv::Vec3d(0, 0, axes[2])),
        axes);
  };
}

TEST(PassageSet, CropsAreViewsOfTheSamePixels) {
  const std::vector<Camera> rig = DefaultRigAt(640);
  Scene scene;
  scene.Add(MakeSphere(DefaultRigCentre() + cv::Vec3d(10, 5, 30), 30));
  std::vector<View> views(rig.size());
  for (size_t i = 0; i < rig.size(); ++i) {
    views[i].camera = rig[i];
    views[i].mask = RenderMask(rig[i], scene);
  }
  const PassageSet set = MakePassageSet(views, TightBox(views), 7, -1, 1, 0);
  ASSERT_EQ(set.views.size(), rig.size());
  EXPECT_EQ(set.set_index, 7u);
  for (const PassageView& pv : set.views) {
    const View& full = views[pv.index];
    EXPECT_LT(pv.view.mask.total(), full.mask.total() / 8);  // cropped
    EXPECT_EQ(cv::countNonZero(pv.view.mask), cv::countNonZero(full.mask));
    // A world point falls in the same pixel of the crop as of the frame.
    for (double dz : {5.0, 30.0, 55.0}) {
      const cv::Vec3d x = DefaultRigCentre() + cv::Vec3d(12, 3, dz);
      cv::Point2d a, b;
      ASSERT_TRUE(full.camera.ImgFromWorld(x, &a));
      ASSERT_TRUE(pv.view.camera.ImgFromWorld(x, &b));
      EXPECT_NEAR(a.x - pv.offset.x, b.x, 1e-9);
      EXPECT_NEAR(a.y - pv.offset.y, b.y, 1e-9);
      EXPECT_EQ(InsideSilhouette(full, x), InsideSilhouette(pv.view, x));
    }
  }
}

TEST(PassageSet, ViewsAtTheBorderAreLeftOut) {
  const std::vector<Camera> rig = DefaultRigAt(640);
  Scene scene;
  // Far east: the ball leaves some views.
  scene.Add(MakeSphere(DefaultRigCentre() + cv::Vec3d(230, 0, 30), 30));
  std::vector<View> views(rig.size());
  int clear = 0;
  for (size_t i = 0; i < rig.size(); ++i) {
    views[i].camera = rig[i];
    views[i].mask = RenderMask(rig[i], scene);
    const cv::Rect r = cv::boundingRect(views[i].mask);
    clear += r.area() > 0 && r.x >= 4 && r.y >= 4 && r.x + r.width <= 636 && r.y + r.height <= 476;
  }
  ASSERT_LT(clear, 5);
  const PassageSet set = MakePassageSet(views, Box{0, 1, 0, 1, 0, 1}, 0, -1, 1, 0);
  EXPECT_EQ(static_cast<int>(set.views.size()), clear);
}

TEST(Passage, ThinningKeepsTheEndsAndBoundsTheViews) {
  std::vector<PassageSet> sets(30);
  for (size_t k = 0; k < sets.size(); ++k) {
    sets[k].set_index = k;
    sets[k].views.resize(5);
  }
  ThinPassage(&sets, 52);
  EXPECT_LE(sets.size() * 5, 52u);
  EXPECT_EQ(sets.front().set_index, 0u);
  EXPECT_EQ(sets.back().set_index, 29u);
  // Evenly: no gap between kept sets more than twice another.
  uint64_t smallest = 1000, largest = 0;
  for (size_t k = 1; k < sets.size(); ++k) {
    const uint64_t gap = sets[k].set_index - sets[k - 1].set_index;
    smallest = std::min(smallest, gap);
    largest = std::max(largest, gap);
  }
  EXPECT_LE(largest, 2 * smallest);
}

struct Case {
  const char* name;
  int width;
  bool ball;
};

class PassageVolume : public ::testing::TestWithParam<Case> {};

// The fusion's bias on exact masks, over a passage of 10 mm steps. No
// silhouette method measures below the exact visual hull of the views it
// fuses (the part of the object hidden from every camera, under it, is
// always counted): that hull is computed here exactly, and the fused volume
// must be within 0.5 % of the object's volume (plus three standard errors)
// of it. The displacements are estimated (no known motion) and checked
// against the truth too.
TEST_P(PassageVolume, WithinHalfAPercentOfTheExactPassageHull) {
  const Case c = GetParam();
  const cv::Vec3d axes = c.ball ? cv::Vec3d(36.8, 36.8, 36.8) : cv::Vec3d(40, 28, 22);
  const double yaw = c.ball ? 0 : 30;
  const Passage p = RenderPassage(c.width, Ellipsoid(axes, yaw), 10, 0);
  ASSERT_GE(p.full(), 15);
  ASSERT_GT(p.views(), 5 * p.full());  // sets not fully in view add views too
  PassageParams params;
  params.estimator.points = 100000;
  const PassageResult r = MeasurePassage(p.sets, params);
  ASSERT_TRUE(r.ok) << r.note;
  EXPECT_EQ(r.sets_used, static_cast<int>(p.sets.size()));
  EXPECT_EQ(r.views_used, p.views());
  const double exact = p.exact_mm3, se = r.estimate.stderr_mm3;
  EXPECT_GT(se, 0);
  EXPECT_LT(se, 0.002 * exact);
  const VolumeEstimate hull = ExactPassageHull(
      DefaultRigAt(c.width), p, r,
      Pose::FromYawRollPitch(yaw, 0, 0, {0, 0, 0}).R * cv::Matx33d::diag(axes),
      cv::Vec3d(0, 0, axes[2]));
  EXPECT_GE(hull.volume_mm3, exact);
  const double tolerance = 0.005 * exact + 3 * std::hypot(se, hull.stderr_mm3);
  EXPECT_NEAR(r.estimate.volume_mm3, hull.volume_mm3, tolerance)
      << c.name << ": passage " << r.estimate.volume_mm3 / 1e3 << " cm3, exact hull "
      << hull.volume_mm3 / 1e3 << ", exact " << exact / 1e3 << ", sets' median "
      << r.set_volume_mm3 / 1e3;
  EXPECT_GT(r.estimate.volume_mm3, exact * 0.995 - 3 * se);
  // The sets alone are several per cent above it.
  EXPECT_GT(r.set_volume_mm3, 1.02 * exact);
  // Alignment: every displacement well within a quarter millimetre.
  ASSERT_EQ(r.displacement_mm.size(), r.sets.size());
  const cv::Vec3d ref = p.position[r.reference_set];
  double sq = 0, worst = 0;
  for (size_t k = 0; k < r.sets.size(); ++k) {
    const double e = cv::norm(r.displacement_mm[k] - (p.position[r.sets[k]] - ref));
    sq += e * e;
    worst = std::max(worst, e);
  }
  EXPECT_LT(std::sqrt(sq / r.sets.size()), 0.15) << c.name;
  EXPECT_LT(worst, 0.25) << c.name;
  EXPECT_GE(r.alignment_residual_mm, 0);
  EXPECT_LT(r.alignment_residual_mm, 0.1);
}

INSTANTIATE_TEST_SUITE_P(DefaultRig, PassageVolume,
                         ::testing::Values(Case{"ball 640x480", 640, true},
                                           Case{"ball 1280x720", 1280, true},
                                           Case{"ellipsoid 640x480", 640, false},
                                           Case{"ellipsoid 1280x720", 1280, false}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.ball ? "Ball" : "Ellipsoid") +
                                  std::to_string(info.param.width);
                         });

TEST(Passage, AnObjectThatRollsFallsBackToTheMedian) {
  // An ellipsoid turning about the belt's cross axis as it moves (1.2
  // degrees per mm: it rolls over a third of a turn through the view).
  const Passage p = RenderPassage(640, Ellipsoid({40, 28, 22}, 0, 1.2), 10, 0);
  ASSERT_GE(p.full(), 10);
  PassageParams params;
  params.estimator.points = 20000;
  const PassageResult r = MeasurePassage(p.sets, params);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.note.find("rolled"), std::string::npos) << r.note;
  // The same object fixed on the belt is a passage.
  const Passage fixed = RenderPassage(640, Ellipsoid({40, 28, 22}, 0), 10, 0);
  EXPECT_TRUE(MeasurePassage(fixed.sets, params).ok);
}

TEST(Passage, TooFewSetsIsTheMedian) {
  const Passage p = RenderPassage(640, Ball(30), 10, 0);
  std::vector<PassageSet> two;
  for (const PassageSet& s : p.sets)
    if (s.full && two.size() < 2) two.push_back(s);
  ASSERT_EQ(two.size(), 2u);
  PassageParams params;
  const PassageResult r = MeasurePassage(two, params);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.note.empty());
  EXPECT_DOUBLE_EQ(r.set_volume_mm3, 0.5 * (two[0].volume_mm3 + two[1].volume_mm3));
}

// The passage's observations through a tracker, one set at a time.
std::vector<TrackedObject> Track(const Passage& p, const TrackerParams& tp) {
  ObjectTracker tracker(tp);
  std::vector<TrackedObject> out;
  for (const Observation& o : p.observations)
    for (TrackedObject& t : tracker.UpdateObjects({o})) out.push_back(std::move(t));
  for (TrackedObject& t : tracker.FinishObjects()) out.push_back(std::move(t));
  return out;
}

TEST(Tracker, PassageGivesOneRecordFromEveryView) {
  const Passage p = RenderPassage(640, Ball(30), 12, 10);
  TrackerParams tp;
  tp.combine = CombineKind::kPassage;
  tp.passage.estimator.points = 50000;
  const std::vector<TrackedObject> out = Track(p, tp);
  ASSERT_EQ(out.size(), 1u);
  const TrackedObject& t = out[0];
  ASSERT_TRUE(t.passage_tried);
  ASSERT_TRUE(t.passage.ok) << t.passage.note;
  EXPECT_EQ(t.record.object_id, 0);
  EXPECT_EQ(t.record.views, 5);  // the sets' cameras; the passage's views in views-used
  EXPECT_EQ(t.record.views_used, t.passage.views_used);
  EXPECT_EQ(t.record.set_volume_mm3, t.passage.set_volume_mm3);
  EXPECT_EQ(t.record.alignment_residual_mm, t.passage.alignment_residual_mm);
  EXPECT_EQ(t.record.sets, t.passage.sets);
  EXPECT_EQ(t.passage.views_used, p.views());
  EXPECT_DOUBLE_EQ(t.record.estimate.volume_mm3, t.passage.estimate.volume_mm3);
  EXPECT_TRUE(t.record.note.empty()) << t.record.note;
  // set-volume is the median of the clear sets, as combine=median gives it.
  std::vector<MeasurementRecord> clear;
  for (const Observation& o : p.observations)
    if (o.clear) clear.push_back(o.record);
  EXPECT_DOUBLE_EQ(t.passage.set_volume_mm3,
                   CombineRecords(clear, CombineKind::kMedian).estimate.volume_mm3);
  EXPECT_GE(t.record.sets.size(), clear.size());  // the clear sets and those adding views
  const double exact = p.exact_mm3;
  EXPECT_NEAR(t.record.estimate.volume_mm3, exact, 0.01 * exact);
  // The same observations with combine=median: the record the tracker gave
  // before passages existed.
  ObjectTracker median(TrackerParams{});
  std::vector<MeasurementRecord> m;
  for (const Observation& o : p.observations)
    for (MeasurementRecord& r : median.Update({o})) m.push_back(r);
  for (MeasurementRecord& r : median.Finish()) m.push_back(r);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].estimate.volume_mm3, t.passage.set_volume_mm3);
}

// A passage measurement stopped by the cancel flag (the element's flush or
// stop): the tracker throws Cancelled with the set taken, keeps the object
// waiting, and once the flag is down gives the record it would have given,
// exactly, ahead of anything else.
TEST(Tracker, StoppedPassageIsMeasuredLater) {
  const Passage p = RenderPassage(640, Ball(30), 20, 0);
  std::atomic<bool> stop(false);
  TrackerParams tp;
  tp.combine = CombineKind::kPassage;
  tp.passage.estimator.points = 20000;
  tp.passage.estimator.cancel = &stop;
  const std::vector<TrackedObject> reference = Track(p, tp);
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_TRUE(reference[0].passage.ok) << reference[0].passage.note;

  ObjectTracker tracker(tp);
  stop = true;
  int stopped = 0;
  std::vector<TrackedObject> out;
  for (const Observation& o : p.observations) {
    try {
      for (TrackedObject& t : tracker.UpdateObjects({o})) out.push_back(std::move(t));
    } catch (const Cancelled&) {
      stopped++;
    }
  }
  try {
    for (TrackedObject& t : tracker.FinishObjects()) out.push_back(std::move(t));
  } catch (const Cancelled&) {
    stopped++;
  }
  EXPECT_TRUE(out.empty());
  EXPECT_GE(stopped, 1);
  EXPECT_EQ(tracker.waiting(), 1u);
  EXPECT_EQ(tracker.tracked(), 0u);
  stop = false;
  out = tracker.FinishObjects();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].record.ToJson(), reference[0].record.ToJson());
  EXPECT_EQ(tracker.waiting(), 0u);
}

TEST(Tracker, PassageViewsAreBounded) {
  const Passage p = RenderPassage(640, Ball(30), 8, 0);
  TrackerParams tp;
  tp.combine = CombineKind::kPassage;
  tp.max_passage_views = 40;
  tp.passage.estimator.points = 20000;
  const std::vector<TrackedObject> out = Track(p, tp);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_TRUE(out[0].passage.ok) << out[0].passage.note;
  EXPECT_LE(out[0].passage.views_used, 40);
  EXPECT_GE(out[0].passage.views_used, 30);
}

}  // namespace
}  // namespace mcv
