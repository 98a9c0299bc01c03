// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// One measurement from one set of silhouettes (Measure), and its record as
// one line of JSON with the keys of docs/RECORD.md.
#include "core/measure.h"
#include "core/record.h"
#include "test_rig.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcv {
namespace {

// The record ToJson's line reads back to by lib's reader (RecordFromJson,
// which holds to JSON's grammar), and that the line is one line.
MeasurementRecord ReadBack(const std::string& json) {
  MeasurementRecord r;
  std::string error;
  EXPECT_TRUE(RecordFromJson(json, &r, &error)) << error << ": " << json;
  EXPECT_EQ(json.find('\n'), std::string::npos) << "one line";
  EXPECT_EQ(r.ToJson(), json);
  return r;
}

bool Has(const std::string& json, const std::string& text) {
  return json.find(text) != std::string::npos;
}

struct BallViews {
  test::Ellipsoid ball = test::PaperBall();
  std::vector<View> views = test::ExactViews(test::PaperRig(), ball);
  std::vector<std::string> names = {"sink_0", "sink_1", "sink_2", "sink_3", "sink_4"};
};

const BallViews& B() {
  static const BallViews b;
  return b;
}

MeasureParams Params(BoundsKind bounds, SamplerKind sampler = SamplerKind::kSobol) {
  MeasureParams p;
  p.bounds = bounds;
  p.estimator.sampler = sampler;
  p.estimator.points = 100000;
  p.estimator.seed = 3;
  return p;
}

TEST(MeasureTest, TouchesBorder) {
  cv::Mat m(10, 12, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(TouchesBorder(m));
  EXPECT_FALSE(TouchesBorder(cv::Mat()));
  m.at<uint8_t>(5, 6) = 255;
  EXPECT_FALSE(TouchesBorder(m));
  m.at<uint8_t>(1, 1) = 255;  // next to the border, not on it
  EXPECT_FALSE(TouchesBorder(m));
  for (const cv::Point& p : {cv::Point(0, 4), cv::Point(11, 4), cv::Point(3, 0), cv::Point(3, 9)}) {
    cv::Mat n = m.clone();
    n.at<uint8_t>(p) = 1;
    EXPECT_TRUE(TouchesBorder(n)) << p;
  }
  EXPECT_FALSE(TouchesBorder(B().views[0].mask));
}

TEST(MeasureTest, TightAndPaperBoxesMeasureTheSameHull) {
  const MeasurementRecord tight = Measure(B().views, B().names, Params(BoundsKind::kTight));
  const MeasurementRecord paper = Measure(B().views, B().names, Params(BoundsKind::kPaper));
  for (const MeasurementRecord* r : {&tight, &paper}) {
    EXPECT_TRUE(r->complete);
    EXPECT_EQ(r->views, 5);
    EXPECT_TRUE(r->note.empty()) << r->note;
    EXPECT_TRUE(r->incomplete_views.empty());
    EXPECT_EQ(r->sampler, "sobol");
    EXPECT_DOUBLE_EQ(r->volume_cm3(), r->estimate.volume_mm3 / 1000);
    EXPECT_DOUBLE_EQ(r->stderr_cm3(), r->estimate.stderr_mm3 / 1000);
    EXPECT_DOUBLE_EQ(r->box_volume_cm3(), r->estimate.box.VolumeMm3() / 1000);
    EXPECT_FALSE(r->has_mass());
  }
  EXPECT_EQ(tight.bounds, "tight");
  EXPECT_EQ(paper.bounds, "paper");
  EXPECT_LT(tight.box_volume_cm3(), paper.box_volume_cm3());
  // Two independent estimates of one hull: within 3 combined standard errors.
  const double se = std::hypot(tight.stderr_cm3(), paper.stderr_cm3());
  EXPECT_LE(std::abs(tight.volume_cm3() - paper.volume_cm3()), 3 * se)
      << tight.volume_cm3() << " vs " << paper.volume_cm3();
  // The tighter box gives the smaller error at the same N.
  EXPECT_LT(tight.stderr_cm3(), paper.stderr_cm3());
  // The ball is 208.75 cm^3; the five-view hull is larger (4.8 %, see the
  // estimator test's grid count).
  EXPECT_GT(tight.volume_cm3(), 208.75);
  EXPECT_LT(tight.volume_cm3(), 208.75 * 1.10);
}

TEST(MeasureTest, StratifiedMeasuresTheSameHullWithASmallerError) {
  const MeasurementRecord plain = Measure(B().views, B().names, Params(BoundsKind::kTight));
  MeasureParams p = Params(BoundsKind::kTight);
  p.method = MethodKind::kStratified;
  p.estimator.seed = 4;  // independent of plain's points
  const MeasurementRecord strat = Measure(B().views, B().names, p);
  EXPECT_TRUE(strat.complete);
  EXPECT_EQ(strat.sampler, "sobol-stratified");
  EXPECT_STREQ(MethodName(MethodKind::kStratified), "stratified");
  const double se = std::hypot(plain.stderr_cm3(), strat.stderr_cm3());
  EXPECT_LE(std::abs(plain.volume_cm3() - strat.volume_cm3()), 3 * se)
      << plain.volume_cm3() << " vs " << strat.volume_cm3();
  // Only the undecided cells are sampled: the same points give a smaller error.
  EXPECT_LT(strat.stderr_cm3(), plain.stderr_cm3());
}

// Soft masks: a fringe of low coverage (< 128) outside the silhouette is
// outside with soft_masks, so the record is the hard masks' to the bit; read
// as hard masks (non-zero inside) the same fringe makes the hull larger.
TEST(MeasureTest, SoftMasksCountFromOneHalf) {
  std::vector<View> soft = B().views;
  for (View& v : soft) {
    cv::Mat grown;
    cv::dilate(v.mask, grown, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
    cv::Mat fringe = grown & ~v.mask;
    v.mask = v.mask.clone();
    v.mask.setTo(100, fringe);
  }
  const MeasureParams hard = Params(BoundsKind::kTight);
  MeasureParams as_soft = hard;
  as_soft.soft_masks = true;
  const MeasurementRecord ref = Measure(B().views, B().names, hard);
  const MeasurementRecord r = Measure(soft, B().names, as_soft);
  EXPECT_EQ(r.estimate.hits, ref.estimate.hits);
  EXPECT_DOUBLE_EQ(r.volume_cm3(), ref.volume_cm3());
  const MeasurementRecord wrong = Measure(soft, B().names, hard);
  EXPECT_GT(wrong.volume_cm3() - ref.volume_cm3(),
            3 * std::hypot(wrong.stderr_cm3(), ref.stderr_cm3()));
  // On a 4x finer grid the fringe at 100/255 moves the one-half outline out
  // by less than a pixel: still the same hull within the standard errors.
  as_soft.subpixel = 4;
  const MeasurementRecord fine = Measure(soft, B().names, as_soft);
  EXPECT_TRUE(fine.complete);
  EXPECT_LT(std::abs(fine.volume_cm3() - ref.volume_cm3()), wrong.volume_cm3() - ref.volume_cm3());
}

TEST(MeasureTest, MassAndAdjustment) {
  MeasureParams p = Params(BoundsKind::kTight);
  p.density_g_cm3 = 1.05;
  p.estimator.adjustment = 0.955;
  const MeasurementRecord r = Measure(B().views, B().names, p);
  ASSERT_TRUE(r.has_mass());
  EXPECT_DOUBLE_EQ(r.mass_g(), r.volume_cm3() * 1.05);
  EXPECT_DOUBLE_EQ(r.volume_cm3(), 0.955 * r.raw_volume_cm3());
  EXPECT_NE(r.ToJson().find("\"mass\":"), std::string::npos);
}

TEST(MeasureTest, EmptySilhouetteGivesZeroAndNamesTheView) {
  std::vector<View> views = B().views;
  views[2].mask = cv::Mat(views[2].mask.size(), CV_8UC1, cv::Scalar(0));
  const MeasurementRecord r = Measure(views, B().names, Params(BoundsKind::kTight));
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.volume_cm3(), 0.0);
  EXPECT_EQ(r.estimate.points, 0u);
  EXPECT_EQ(r.incomplete_views, std::vector<std::string>{"sink_2"});
  EXPECT_FALSE(r.note.empty());
  ReadBack(r.ToJson());
}

TEST(MeasureTest, SilhouetteCutByTheBorderIsMeasuredButIncomplete) {
  std::vector<View> views = B().views;
  views[4].mask = views[4].mask.clone();
  views[4].mask.at<uint8_t>(0, 700) = 255;
  const MeasurementRecord r = Measure(views, {"a", "b", "c", "d", "e"}, Params(BoundsKind::kTight));
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.incomplete_views, std::vector<std::string>{"e"});
  EXPECT_GT(r.volume_cm3(), 200.0);
}

// Given the masks' extents, Measure gives the same record, to the last
// digit of its JSON, as when it scans the masks itself; extents of other
// masks are refused.
TEST(MeasureTest, GivenMaskExtentsGiveTheSameRecord) {
  std::vector<View> cut = B().views, empty = B().views;
  cut[4].mask = cut[4].mask.clone();
  cut[4].mask.at<uint8_t>(0, 700) = 255;
  empty[2].mask = cv::Mat(empty[2].mask.size(), CV_8UC1, cv::Scalar(0));
  for (const std::vector<View>* views : {&B().views, static_cast<const std::vector<View>*>(&cut),
                                         static_cast<const std::vector<View>*>(&empty)})
    for (BoundsKind bounds : {BoundsKind::kTight, BoundsKind::kPaper}) {
      std::vector<MaskExtent> extents;
      for (const View& v : *views) extents.push_back(ScanMask(v.mask));
      const MeasureParams p = Params(bounds);
      EXPECT_EQ(Measure(*views, B().names, p, extents).ToJson(),
                Measure(*views, B().names, p).ToJson());
    }
  std::vector<MaskExtent> extents;
  for (const View& v : B().views) extents.push_back(ScanMask(v.mask));
  extents.pop_back();
  EXPECT_THROW(Measure(B().views, B().names, Params(BoundsKind::kTight), extents),
               std::invalid_argument);
  extents.push_back(ScanMask(cv::Mat(720, 1279, CV_8UC1, cv::Scalar(0))));
  EXPECT_THROW(Measure(B().views, B().names, Params(BoundsKind::kTight), extents),
               std::invalid_argument);
}

TEST(MeasureTest, UnnamedViewsAreNumbered) {
  std::vector<View> views = B().views;
  views[3].mask = cv::Mat();
  const MeasurementRecord r = Measure(views, {}, Params(BoundsKind::kTight));
  EXPECT_EQ(r.incomplete_views, std::vector<std::string>{"view 3"});
}

TEST(MeasureTest, FewerThanTwoViewsGiveZeroWithANote) {
  for (const std::vector<View>& views : {std::vector<View>{}, std::vector<View>{B().views[0]}}) {
    const MeasurementRecord r = Measure(views, B().names, Params(BoundsKind::kTight));
    EXPECT_FALSE(r.complete);
    EXPECT_EQ(r.volume_cm3(), 0.0);
    EXPECT_EQ(r.views, static_cast<int>(views.size()));
    EXPECT_NE(r.note.find("two views"), std::string::npos) << r.note;
  }
}

TEST(MeasureTest, UnboundedAndInconsistentViewsGiveZeroWithANote) {
  // Two level cameras on one line of sight: no bounded hull.
  const test::Ellipsoid& ball = B().ball;
  const Camera near = test::LookAt({80 + 350, -50, 36.8}, {80, -50, 36.8});
  const Camera far = test::LookAt({80 + 700, -50, 36.8}, {80, -50, 36.8});
  const std::vector<View> open = {{near, test::ExactMask(near, ball)},
                                  {far, test::ExactMask(far, ball)}};
  const MeasurementRecord r = Measure(open, {}, Params(BoundsKind::kTight));
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.volume_cm3(), 0.0);
  EXPECT_NE(r.note.find("unbounded"), std::string::npos) << r.note;
  // The top view sees the ball, the side views see it 150 mm away.
  test::Ellipsoid moved = ball;
  moved.centre[1] += 150;
  std::vector<View> views = test::ExactViews(test::PaperRig(), moved);
  views[0] = B().views[0];
  const MeasurementRecord e = Measure(views, B().names, Params(BoundsKind::kTight));
  EXPECT_EQ(e.volume_cm3(), 0.0);
  EXPECT_FALSE(e.note.empty());
}

TEST(RecordTest, JsonHasTheDesignKeysAndReadsBack) {
  MeasureParams p = Params(BoundsKind::kTight, SamplerKind::kRandom);
  p.density_g_cm3 = 0.97;
  MeasurementRecord r = Measure(B().views, B().names, p);
  r.object_id = 12;
  r.set_index = 40;
  r.pts_ns = 1333333333;
  r.running_time_ns = 1000000000;
  const std::string json = r.ToJson();
  const MeasurementRecord m = ReadBack(json);
  for (const char* key : {"volume", "stderr", "raw-volume", "points", "hits", "box", "box-volume",
                          "views", "complete", "object-id", "pts", "running-time", "mass"})
    EXPECT_TRUE(Has(json, "\"" + std::string(key) + "\":")) << key;
  // Numbers read back to the same doubles.
  EXPECT_EQ(m.volume_cm3(), r.volume_cm3());
  EXPECT_EQ(m.stderr_cm3(), r.stderr_cm3());
  EXPECT_EQ(m.box_volume_cm3(), r.box_volume_cm3());
  EXPECT_EQ(m.mass_g(), r.mass_g());
  EXPECT_EQ(m.estimate.points, r.estimate.points);
  EXPECT_EQ(m.estimate.hits, r.estimate.hits);
  EXPECT_TRUE(Has(json, "\"points\":" + std::to_string(r.estimate.points) + ","));
  EXPECT_TRUE(Has(json, "\"views\":5,"));
  EXPECT_TRUE(Has(json, "\"complete\":true,"));
  EXPECT_TRUE(Has(json, "\"object-id\":12,"));
  EXPECT_TRUE(Has(json, "\"pts\":1333333333,"));
  EXPECT_TRUE(Has(json, "\"running-time\":1000000000,"));
  EXPECT_EQ(m.object_id, 12);
  EXPECT_EQ(m.pts_ns, 1333333333);
  EXPECT_EQ(m.running_time_ns, 1000000000);
  // The box in mm, in the order x_l, x_u, y_l, y_u, z_l, z_u.
  const Box& b = r.estimate.box;
  EXPECT_EQ(std::vector<double>({m.estimate.box.x_l, m.estimate.box.x_u, m.estimate.box.y_l,
                                 m.estimate.box.y_u, m.estimate.box.z_l, m.estimate.box.z_u}),
            std::vector<double>({b.x_l, b.x_u, b.y_l, b.y_u, b.z_l, b.z_u}));
}

TEST(RecordTest, UnsetFieldsAreNullAndNoMassWithoutDensity) {
  MeasurementRecord r;
  const std::string json = r.ToJson();
  const MeasurementRecord m = ReadBack(json);
  EXPECT_TRUE(Has(json, "\"object-id\":null,"));
  EXPECT_TRUE(Has(json, "\"pts\":null,"));
  EXPECT_TRUE(Has(json, "\"running-time\":null,"));
  EXPECT_TRUE(Has(json, "\"complete\":false,"));
  EXPECT_FALSE(Has(json, "\"mass\":"));
  EXPECT_FALSE(m.has_mass());
  EXPECT_EQ(m.volume_cm3(), 0.0);
}

TEST(RecordTest, StringsAreEscaped) {
  MeasurementRecord r;
  r.note = "bad \"file\"\\ name\n\twith\x01 control";
  r.missing = {"sink_\"1\"", "caf\xc3\xa9"};
  r.incomplete_views = {"a\\b"};
  const MeasurementRecord m = ReadBack(r.ToJson());
  EXPECT_EQ(m.note, r.note);
  EXPECT_EQ(m.missing, r.missing);
  EXPECT_EQ(m.incomplete_views, r.incomplete_views);
  EXPECT_EQ(JsonString("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
  EXPECT_EQ(JsonString(std::string("\x1f", 1)), "\"\\u001f\"");
}

TEST(RecordTest, NonFiniteNumbersBecomeNull) {
  MeasurementRecord r;
  r.estimate.volume_mm3 = std::nan("");
  r.estimate.stderr_mm3 = INFINITY;
  const std::string json = r.ToJson();
  ReadBack(json);
  EXPECT_TRUE(Has(json, "\"volume\":null,"));
  EXPECT_TRUE(Has(json, "\"stderr\":null,"));
}

TEST(RecordTest, NumbersAreShortestRoundTrip) {
  MeasurementRecord r;
  r.estimate.volume_mm3 = 208750.0;  // 208.75 cm^3
  r.estimate.stderr_mm3 = 1000.0 / 3.0;
  r.estimate.box = {0.1, 0.2, -1e-7, 3e10, 0, 1};
  const std::string json = r.ToJson();
  const MeasurementRecord m = ReadBack(json);
  EXPECT_TRUE(Has(json, "\"volume\":208.75,"));
  EXPECT_EQ(m.stderr_cm3(), r.stderr_cm3());
  EXPECT_TRUE(Has(json, "\"box\":[0.1,0.2,-1e-07,3e+10,0,1],"));
}

}  // namespace
}  // namespace mcv
