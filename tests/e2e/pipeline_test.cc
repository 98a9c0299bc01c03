// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// End to end: five mcvscenesrc views of a known object through the real
// silhouettesegment and mcvolume elements. The measured volume must agree,
// within three standard errors, with the visual hull computed here,
// independently (OpenCV's own projection, a randomly shifted dense grid), on
// the very masks mcvolume measured (teed off before it).
#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/calibration.h"
#include <gst/mcvolume/gstmcvolumemeta.h>
#include "render/renderer.h"
#include "render/shapes.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

std::string SourceRoot() {
  const char* root = g_getenv("MCV_SOURCE_ROOT");
  return root ? root : ".";
}

std::string RigFile() { return SourceRoot() + "/calibration/rig/default-rig.yml"; }

struct PipelineRun {
  GstMcVolumeMeta meta{};
  std::string json;
  std::vector<cv::Mat> masks;  // what mcvolume measured, sink order
};

cv::Mat MaskFromSample(GstSample* sample) {
  GstVideoInfo info;
  gst_video_info_from_caps(&info, gst_sample_get_caps(sample));
  GstVideoFrame frame;
  gst_video_frame_map(&frame, &info, gst_sample_get_buffer(sample), GST_MAP_READ);
  cv::Mat view(info.height, info.width, CV_8UC1, GST_VIDEO_FRAME_PLANE_DATA(&frame, 0),
               GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0));
  cv::Mat mask = view.clone();
  gst_video_frame_unmap(&frame);
  return mask;
}

// Runs the five-camera pipeline with `scene` as mcvscenesrc properties.
PipelineRun RunPipeline(const std::string& scene, const std::string& measure) {
  std::string desc = "mcvolume name=m rig=" + RigFile() + " " + measure +
                     " ! appsink name=out sync=false";
  for (int i = 0; i < 5; ++i) {
    const std::string n = std::to_string(i);
    desc += " mcvscenesrc camera=" + n + " " + scene +
            " num-buffers=1 ! silhouettesegment ! tee name=t" + n + " ! queue ! m.sink_" + n +
            " t" + n + ". ! queue ! appsink name=mask" + n + " sync=false";
  }
  GError* err = nullptr;
  GstElement* pipe = gst_parse_launch(desc.c_str(), &err);
  EXPECT_EQ(err, nullptr) << (err ? err->message : "") << "\n" << desc;
  PipelineRun run;
  if (!pipe) return run;
  EXPECT_NE(gst_element_set_state(pipe, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);

  GstElement* out = gst_bin_get_by_name(GST_BIN(pipe), "out");
  GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(out), 60 * GST_SECOND);
  EXPECT_NE(sample, nullptr) << "no measurement from:\n" << desc;
  if (sample) {
    GstBuffer* buf = gst_sample_get_buffer(sample);
    GstMcVolumeMeta* meta = gst_buffer_get_mcvolume_meta(buf);
    EXPECT_NE(meta, nullptr);
    if (meta) run.meta = *meta;
    GstMapInfo map;
    gst_buffer_map(buf, &map, GST_MAP_READ);
    run.json.assign(reinterpret_cast<const char*>(map.data), map.size);
    gst_buffer_unmap(buf, &map);
    gst_sample_unref(sample);
  }
  gst_object_unref(out);
  for (int i = 0; i < 5; ++i) {
    GstElement* sink = gst_bin_get_by_name(GST_BIN(pipe), ("mask" + std::to_string(i)).c_str());
    GstSample* s = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 60 * GST_SECOND);
    EXPECT_NE(s, nullptr);
    if (s) {
      run.masks.push_back(MaskFromSample(s));
      gst_sample_unref(s);
    }
    gst_object_unref(sink);
  }
  GstBus* bus = gst_element_get_bus(pipe);
  GstMessage* msg = gst_bus_timed_pop_filtered(
      bus, 30 * GST_SECOND, (GstMessageType)(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  EXPECT_NE(msg, nullptr);
  if (msg) {
    EXPECT_EQ(GST_MESSAGE_TYPE(msg), GST_MESSAGE_EOS);
    gst_message_unref(msg);
  }
  gst_object_unref(bus);
  gst_element_set_state(pipe, GST_STATE_NULL);
  gst_object_unref(pipe);
  return run;
}

struct Hull {
  double volume_mm3;
  double stderr_mm3;
};

// Visual hull volume by a randomly shifted regular grid (each shift an
// unbiased estimate; their spread is the error), projecting with OpenCV's
// cv::projectPoints rather than the product's camera code. The region is
// the object's bounds grown by `margin` mm (the hull lies inside it: checked
// by requiring no hit on the region's faces) and cut at the belt.
Hull DenseVisualHull(const std::vector<mcv::Camera>& cams, const std::vector<cv::Mat>& masks,
                     const mcv::Aabb& object, double margin, double spacing, int shifts) {
  const cv::Vec3d lo(object.lo[0] - margin, object.lo[1] - margin, 0.0);
  const cv::Vec3d hi(object.hi[0] + margin, object.hi[1] + margin, object.hi[2] + margin);
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(std::ceil((hi[a] - lo[a]) / spacing));
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> estimates;
  for (int s = 0; s < shifts; ++s) {
    const cv::Vec3d shift(uni(rng), uni(rng), uni(rng));
    std::vector<cv::Point3d> pts;
    pts.reserve(static_cast<size_t>(n[0]) * n[1] * n[2]);
    for (int i = 0; i < n[0]; ++i)
      for (int j = 0; j < n[1]; ++j)
        for (int k = 0; k < n[2]; ++k)
          pts.emplace_back(lo[0] + (i + shift[0]) * spacing, lo[1] + (j + shift[1]) * spacing,
                           lo[2] + (k + shift[2]) * spacing);
    for (size_t v = 0; v < cams.size() && !pts.empty(); ++v) {
      cv::Mat rvec;
      cv::Rodrigues(cv::Mat(cams[v].R), rvec);
      std::vector<cv::Point2d> px;
      cv::projectPoints(pts, rvec, cv::Mat(cams[v].t), cv::Mat(cams[v].K),
                        cams[v].distortion.empty() ? cv::Mat() : cv::Mat(cams[v].distortion), px);
      std::vector<cv::Point3d> kept;
      for (size_t p = 0; p < pts.size(); ++p) {
        const int col = static_cast<int>(std::floor(px[p].x + 0.5));
        const int row = static_cast<int>(std::floor(px[p].y + 0.5));
        if (col >= 0 && row >= 0 && col < masks[v].cols && row < masks[v].rows &&
            masks[v].at<uint8_t>(row, col))
          kept.push_back(pts[p]);
      }
      pts.swap(kept);
    }
    for (const cv::Point3d& p : pts) {
      // Nothing of the hull may touch the region's side or top faces.
      EXPECT_GT(p.x, lo[0] + spacing);
      EXPECT_LT(p.x, hi[0] - spacing);
      EXPECT_GT(p.y, lo[1] + spacing);
      EXPECT_LT(p.y, hi[1] - spacing);
      EXPECT_LT(p.z, hi[2] - spacing);
      if (::testing::Test::HasFailure()) break;
    }
    estimates.push_back(static_cast<double>(pts.size()) * spacing * spacing * spacing);
  }
  double mean = 0;
  for (double e : estimates) mean += e;
  mean /= estimates.size();
  double var = 0;
  for (double e : estimates) var += (e - mean) * (e - mean);
  var /= (estimates.size() - 1);
  return {mean, std::sqrt(var / estimates.size())};
}

class EndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { gst_init(nullptr, nullptr); }
};

void ExpectAgreesWithHull(const PipelineRun& run, const Hull& hull) {
  const double measured = run.meta.volume * 1000.0, se = run.meta.stderr_ * 1000.0;
  const double tolerance = 3.0 * std::sqrt(se * se + hull.stderr_mm3 * hull.stderr_mm3);
  EXPECT_NEAR(measured, hull.volume_mm3, tolerance)
      << "measured " << measured << " +- " << se << " mm^3, dense visual hull " << hull.volume_mm3
      << " +- " << hull.stderr_mm3 << " mm^3\n"
      << run.json;
  // The estimator's error must be honest but not vacuous: well under 1 %.
  EXPECT_LT(se, 0.005 * measured);
}

TEST_F(EndToEnd, PaperBallMeasuresItsVisualHull) {
  const PipelineRun run = RunPipeline("", "points=200000 seed=11");
  ASSERT_EQ(run.masks.size(), 5u);
  EXPECT_TRUE(run.meta.complete) << run.json;
  EXPECT_EQ(run.meta.views, 5u);

  const std::unique_ptr<mcv::Shape> ball = mcv::PaperBall();
  const double true_mm3 = ball->VolumeMm3();
  EXPECT_NEAR(true_mm3 / 1000.0, 208.75, 0.01);
  const Hull hull = DenseVisualHull(mcv::LoadRig(RigFile()), run.masks, ball->Bounds(), 12.0, 0.5,
                                    4);
  ExpectAgreesWithHull(run, hull);
  // Theory: five silhouettes bound a shape at least as large as the ball;
  // here strictly larger, by far more than the errors.
  EXPECT_GT(hull.volume_mm3 - 3 * hull.stderr_mm3, true_mm3);
  EXPECT_GT(run.meta.volume - 3 * run.meta.stderr_, true_mm3 / 1000.0);
}

TEST_F(EndToEnd, NonConvexMeshMeasuresItsVisualHull) {
  // A dumbbell lying along the belt: two balls joined by a thin neck. Its
  // visual hull fills in part of the waist, so it exceeds the mesh volume.
  const mcv::TriangleMesh mesh = mcv::MakeDumbbellMesh(34.0, 20.0, 9.0, 48);
  double z_min = 1e9;
  for (const cv::Vec3d& v : mesh.vertices) z_min = std::min(z_min, v[2]);
  const std::string path = std::string(g_get_tmp_dir()) + "/mcv-e2e-dumbbell-" +
                           std::to_string(getpid()) + ".obj";
  mcv::SaveMeshObj(path, mesh);
  const cv::Vec3d centre = mcv::DefaultRigCentre();
  const cv::Vec3d position(centre[0], centre[1], -z_min);
  char pos[128];
  std::snprintf(pos, sizeof pos, "position=\"<%.6f,%.6f,%.6f>\"", position[0], position[1],
                position[2]);
  const std::string scene = std::string("shape=mesh mesh=") + path + " " + pos;
  const PipelineRun run = RunPipeline(scene, "points=200000 seed=5");
  ASSERT_EQ(run.masks.size(), 5u);
  EXPECT_TRUE(run.meta.complete) << run.json;

  mcv::Pose pose;
  pose.t = position;
  const std::unique_ptr<mcv::Shape> solid = mcv::MakeMesh(pose, mesh);
  const Hull hull = DenseVisualHull(mcv::LoadRig(RigFile()), run.masks, solid->Bounds(), 12.0, 0.5,
                                    4);
  ExpectAgreesWithHull(run, hull);
  EXPECT_GT(hull.volume_mm3 - 3 * hull.stderr_mm3, solid->VolumeMm3());
  std::remove(path.c_str());
}

}  // namespace
