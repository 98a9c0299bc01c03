// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// trigger=per-object on a synthetic belt: three balls of known volume move
// through the five default views, two of them in view at once for part of
// the run, and the stream ends while the last is still in view. Exactly three
// records must come out, ids in belt order, each the mean over the sets it
// lists of what that ball measures alone in those sets, within three
// standard errors.
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/calibration.h"
#include "core/measure.h"
#include "core/record.h"
#include <gst/mcvolume/gstmcvolumemeta.h>
#include "../elements/mcvolume_harness.h"
#include "render/renderer.h"
#include "render/shapes.h"

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr int kViews = 5;
constexpr int kSets = 26;
constexpr double kStepMm = 12.0;  // belt travel per frame set
const GstClockTime kFrame = GST_SECOND / 30;

struct Ball {
  double radius;
  double x0;  // x offset from the rig centre at set 0
  double y;   // y offset (two staggered rows, so no view sees one behind another)
};
const Ball kBalls[3] = {{30.0, -40.0, 32.0}, {24.0, -130.0, -30.0}, {27.0, -230.0, 32.0}};

std::shared_ptr<const mcv::Shape> BallAt(int k, int set) {
  const cv::Vec3d c = mcv::DefaultRigCentre();
  const Ball& b = kBalls[k];
  return mcv::MakeSphere(c + cv::Vec3d(b.x0 + kStepMm * set, b.y, b.radius), b.radius);
}

std::vector<cv::Mat> Masks(const std::vector<mcv::Camera>& rig,
                           const std::vector<std::shared_ptr<const mcv::Shape>>& shapes) {
  mcv::Scene scene;
  scene.objects = shapes;
  std::vector<cv::Mat> masks;
  for (const mcv::Camera& cam : rig) masks.push_back(mcv::RenderMask(cam, scene));
  return masks;
}

// One frame of masks, as the element tests make them.
GstBuffer* MaskBuffer(const cv::Mat& mask, GstClockTime pts) {
  return mcvtest::MaskBuffer(mask, pts, kFrame);
}

// One output buffer: its bytes (the record's JSON line) and its meta are
// kept, the buffer released.
void TakeRecord(GstBuffer* out, std::vector<std::string>* records,
                std::vector<GstMcVolumeMeta>* metas) {
  GstMapInfo map;
  gst_buffer_map(out, &map, GST_MAP_READ);
  records->emplace_back(reinterpret_cast<const char*>(map.data), map.size);
  gst_buffer_unmap(out, &map);
  metas->push_back(*gst_buffer_get_mcvolume_meta(out));
  gst_buffer_unref(out);
}

// The sets a per-object record combines, read by lib's record reader.
std::vector<uint64_t> SetsOf(const std::string& json) {
  mcv::MeasurementRecord r;
  std::string error;
  EXPECT_TRUE(mcv::RecordFromJson(json, &r, &error)) << error << ": " << json;
  return r.sets;
}

TEST(PerObject, ThreeBallsOnABeltGiveThreeRecords) {
  gst_init(nullptr, nullptr);
  const std::vector<mcv::Camera> rig = mcv::DefaultRig();
  const std::string rig_file = std::string(g_get_tmp_dir()) + "/mcv-per-object-rig-" +
                               std::to_string(getpid()) + ".yml";
  mcv::SaveRig(rig_file, rig);

  GstElement* element = gst_parse_launch(
      ("mcvolume rig=" + rig_file + " trigger=per-object combine=mean points=100000 seed=3")
          .c_str(),
      nullptr);
  ASSERT_NE(element, nullptr);
  for (int i = 0; i < kViews; ++i) {
    GstPad* p = gst_element_request_pad_simple(element, ("sink_" + std::to_string(i)).c_str());
    gst_object_unref(p);
  }
  std::vector<GstHarness*> h;
  for (int i = 0; i < kViews; ++i) {
    h.push_back(gst_harness_new_with_element(element, ("sink_" + std::to_string(i)).c_str(),
                                             i == 0 ? "src" : nullptr));
    gst_harness_set_src_caps_str(h[i],
                                 "video/x-raw,format=GRAY8,width=1280,height=720,framerate=30/1");
  }

  // Which balls the top camera sees at each set, and when two are in view.
  int sets_with_two = 0;
  for (int set = 0; set < kSets; ++set) {
    std::vector<std::shared_ptr<const mcv::Shape>> shapes;
    for (int k = 0; k < 3; ++k) shapes.push_back(BallAt(k, set));
    const std::vector<cv::Mat> masks = Masks(rig, shapes);
    cv::Mat labels;
    sets_with_two += cv::connectedComponents(masks[0], labels) - 1 >= 2;
    for (int i = 0; i < kViews; ++i)
      ASSERT_EQ(gst_harness_push(h[i], MaskBuffer(masks[i], set * kFrame)), GST_FLOW_OK);
  }
  EXPECT_GE(sets_with_two, 5) << "two balls should share the view for part of the run";
  // The last ball is still in view (and clear) when the stream ends.
  {
    const std::vector<cv::Mat> last = Masks(rig, {BallAt(2, kSets - 1)});
    for (const cv::Mat& m : last) ASSERT_FALSE(mcv::TouchesBorder(m));
  }
  for (int i = 0; i < kViews; ++i) ASSERT_TRUE(gst_harness_push_event(h[i], gst_event_new_eos()));

  std::vector<std::string> records;
  std::vector<GstMcVolumeMeta> metas;
  for (;;) {
    GstBuffer* out = gst_harness_try_pull(h[0]);
    if (!out) {
      // Records come as each ball leaves and at end of stream; wait for EOS.
      GstEvent* ev = gst_harness_try_pull_event(h[0]);
      bool eos = false;
      while (ev) {
        eos = eos || GST_EVENT_TYPE(ev) == GST_EVENT_EOS;
        gst_event_unref(ev);
        ev = gst_harness_try_pull_event(h[0]);
      }
      if (eos) {
        while ((out = gst_harness_try_pull(h[0]))) TakeRecord(out, &records, &metas);
        break;
      }
      g_usleep(20000);
      continue;
    }
    TakeRecord(out, &records, &metas);
  }
  for (auto it = h.rbegin(); it != h.rend(); ++it) gst_harness_teardown(*it);
  gst_object_unref(element);

  ASSERT_EQ(records.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(records[k]);
    EXPECT_EQ(metas[k].object_id, k);  // belt order: the first ball on the belt is 0
    EXPECT_TRUE(metas[k].complete);
    const std::vector<uint64_t> sets = SetsOf(records[k]);
    ASSERT_GE(sets.size(), 3u);
    // The reference: ball k alone, in the same sets, measured independently.
    double mean = 0, sum_sq = 0;
    for (uint64_t set : sets) {
      std::vector<mcv::View> views;
      const std::vector<cv::Mat> alone = Masks(rig, {BallAt(k, static_cast<int>(set))});
      for (int i = 0; i < kViews; ++i) views.push_back({rig[i], alone[i]});
      mcv::MeasureParams p;
      p.estimator.points = 100000;
      p.estimator.seed = 1000 + set;
      const mcv::MeasurementRecord r = mcv::Measure(views, {}, p);
      EXPECT_TRUE(r.complete);
      mean += r.estimate.volume_mm3 / 1000.0 / sets.size();
      sum_sq += std::pow(r.estimate.stderr_mm3 / 1000.0, 2);
    }
    const double ref_se = std::sqrt(sum_sq) / sets.size();
    EXPECT_NEAR(metas[k].volume, mean, 3 * std::hypot(metas[k].stderr_, ref_se));
    // A visual hull is never smaller than the ball.
    const double true_cm3 = 4.0 / 3.0 * M_PI * std::pow(kBalls[k].radius, 3) / 1000.0;
    EXPECT_GT(metas[k].volume - 3 * metas[k].stderr_, true_cm3);
  }
  std::remove(rig_file.c_str());
}

}  // namespace
