// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The pipeline scripts, run as a user runs them: the synthetic demo,
// measure-images.sh on the independently rendered development scenes
// (../shared/data/dev, when present) against their exact visual hull, and
// measure-sequence.sh on a realistic moving-belt sequence of PNG files.
#include <glib.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/calibration.h"
#include "core/measure.h"
#include "core/record.h"
#include "devdata.h"
#include "render/renderer.h"
#include "render/shapes.h"
#include "run_command.h"

#include <glib/gstdio.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using mcv::test::Env;
using mcv::test::RunCommand;

// A number of ground_truth.json (not a record): the first value of `key`.
double JsonNumber(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = json.find(k);
  if (at == std::string::npos) return NAN;
  return std::strtod(json.c_str() + at + k.size(), nullptr);
}

// The record of one JSON line, read by lib's reader (a line that is not a
// whole record fails the test).
mcv::MeasurementRecord RecordOf(const std::string& line) {
  mcv::MeasurementRecord r;
  std::string error;
  EXPECT_TRUE(mcv::RecordFromJson(line, &r, &error)) << error << ": " << line;
  return r;
}

// The first record among a script's output lines (those starting with '{').
mcv::MeasurementRecord FirstRecord(const std::string& out) {
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') return RecordOf(line);
  ADD_FAILURE() << "no record: " << out;
  return {};
}

TEST(Scripts, SyntheticDemoPrintsMeasuredAndTrueVolume) {
  const std::string script = Env("MCV_SOURCE_ROOT") + "/pipelines/synthetic.sh";
  int status = 0;
  std::string err;
  const std::string out = RunCommand({"bash", script, "--points", "50000"}, &status, &err);
  ASSERT_EQ(status, 0) << err << out;
  EXPECT_NE(err.find("gst-launch-1.0"), std::string::npos) << "the script prints its launch line";
  EXPECT_NE(out.find("true volume: 208.75 cm^3"), std::string::npos) << out;
  const mcv::MeasurementRecord record = FirstRecord(out);
  const double volume = record.volume_cm3(), se = record.stderr_cm3();
  // The ball's five-view visual hull is larger than the ball, and the
  // estimate is far more precise than that difference.
  EXPECT_GT(volume - 3 * se, 208.75) << out;
  EXPECT_LT(se, 0.01 * volume) << out;
  EXPECT_NE(out.find("\"complete\":true"), std::string::npos) << out;
}

// The development rig's true cameras, as a rig file of ours.
std::string TrueRigFile(const std::string& dev) {
  const std::vector<mcv::Camera> cams = mcv::devdata::LoadCameras(dev + "/gt_cameras.yml");
  const std::string path = std::string(g_get_tmp_dir()) + "/mcv-dev-true-rig-" +
                           std::to_string(getpid()) + ".yml";
  mcv::SaveRig(path, cams);
  return path;
}

struct DevScene {
  std::string id;
  double visual_hull_cm3;
  double hull_error_cm3;  // the dense hull's own numerical error
};

TEST(Scripts, MeasureImagesOnDevMasksMatchesTheirVisualHull) {
  const std::string dev = Env("MCV_DEV_DATA");
  if (dev.empty() || !g_file_test((dev + "/ground_truth.json").c_str(), G_FILE_TEST_EXISTS))
    GTEST_SKIP() << "development data not present (MCV_DEV_DATA=" << dev << ")";
  const std::string rig = TrueRigFile(dev);
  // From ground_truth.json: dense visual hull of the true masks with the
  // true cameras, and its numerical error.
  std::vector<DevScene> scenes = {{"s01_ball_a", 0, 0}, {"s04_egg_a", 0, 0}};
  std::ifstream gt(dev + "/ground_truth.json");
  std::stringstream text;
  text << gt.rdbuf();
  const std::string json = text.str();
  const char* names[5] = {"top", "east", "north", "west", "south"};
  for (DevScene& scene : scenes) {
    const size_t at = json.find("\"id\": \"" + scene.id + "\"");
    ASSERT_NE(at, std::string::npos) << scene.id;
    const size_t vh = json.find("\"visual_hull\"", at);
    ASSERT_NE(vh, std::string::npos) << scene.id;
    scene.visual_hull_cm3 = JsonNumber(json.substr(vh), "volume_cm3");
    const double err_mm3 = JsonNumber(json.substr(vh), "numerical_error_mm3");
    scene.hull_error_cm3 = err_mm3 / 1000.0;

    std::vector<std::string> argv = {
        "bash",    Env("MCV_SOURCE_ROOT") + "/pipelines/measure-images.sh",
        "--masks", "--points",
        "400000",  rig};
    for (int i = 0; i < 5; ++i)
      argv.push_back(dev + "/static/" + scene.id + "/mask_cam" + std::to_string(i) + "_" +
                     names[i] + ".png");
    int status = 0;
    std::string err;
    const std::string out = RunCommand(argv, &status, &err);
    ASSERT_EQ(status, 0) << err;
    const mcv::MeasurementRecord record = FirstRecord(out);
    const double volume = record.volume_cm3(), se = record.stderr_cm3();
    const double tolerance = 3 * std::sqrt(se * se + scene.hull_error_cm3 * scene.hull_error_cm3);
    EXPECT_NEAR(volume, scene.visual_hull_cm3, tolerance) << scene.id << ": " << out;
    EXPECT_NE(out.find("\"complete\":true"), std::string::npos) << out;
  }
  std::remove(rig.c_str());
}

// A moving belt recorded as image files: mcvscenesrc renders three paper
// balls (r = 36.8 mm) in line, 150 mm apart, moving 25 mm per frame
// (belt-speed 250 mm/s at 10 fps), style=realistic, eight PNG frames per
// camera (multifilesink), plus each camera's empty belt (output=background).
// measure-sequence.sh runs them through the real segmentation with
// trigger=per-object: exactly three records, ids in belt order, each volume
// against the true-mask hull of that ball over the sets its record lists
// (each ball rendered alone as exact masks at its position in those frames).
// Tolerance: 0.5 % (issue #4's goal for the segmentation; the segmented
// masks of the realistic dev renders are documented at -0.13..+0.01 % of
// the true-mask hull in docs/ACCURACY-DEV.md) plus three standard errors;
// at this spacing the east and west views see one ball behind the next, so
// the records are upper bounds (shared-views, docs/RECORD.md) by at most a
// few tenths of a percent (tests/production "objects sharing a view").
TEST(Scripts, MeasureSequenceGivesOneRecordPerObjectOfABelt) {
  const std::string root = Env("MCV_SOURCE_ROOT");
  const std::string rig = root + "/calibration/rig/default-rig.yml";
  gchar* tmp = g_dir_make_tmp("mcv-sequence-XXXXXX", nullptr);
  const std::string dir = tmp;
  g_free(tmp);
  constexpr int kFrames = 8, kBalls = 3;
  constexpr double kRadius = 36.8, kSpacing = 150, kStep = 25, kStartX = 130;
  std::ostringstream render;
  render << "set -e; cd " << dir << "; pids=''; for c in 0 1 2 3 4; do "
         << "gst-launch-1.0 -q mcvscenesrc camera=$c rig=" << rig
         << " style=realistic belt-speed=" << kStep * 10 << " count=" << kBalls
         << " spacing=" << kSpacing << " position='<" << kStartX << ".0,-50.0," << kRadius
         << ">' num-buffers=" << kFrames
         << " ! video/x-raw,format=BGR,framerate=10/1 ! videoconvert ! pngenc ! "
            "multifilesink location=cam$c-%02d.png & pids=\"$pids $!\"; "
         << "gst-launch-1.0 -q mcvscenesrc camera=$c rig=" << rig
         << " style=realistic output=background num-buffers=1 ! videoconvert ! "
            "pngenc snapshot=true ! filesink location=bg$c.png & pids=\"$pids $!\"; done; "
            "for p in $pids; do wait $p; done";
  int status = 0;
  std::string err;
  RunCommand({"bash", "-c", render.str()}, &status, &err);
  ASSERT_EQ(status, 0) << err;

  std::vector<std::string> argv = {"bash",         root + "/pipelines/measure-sequence.sh",
                                   "--points",     "50000",
                                   "--framerate",  "10",
                                   "--backgrounds"};
  std::string bgs;
  for (int c = 0; c < 5; ++c) bgs += (c ? "," : "") + dir + "/bg" + std::to_string(c) + ".png";
  argv.push_back(bgs);
  argv.push_back(rig);
  for (int c = 0; c < 5; ++c) argv.push_back(dir + "/cam" + std::to_string(c) + "-%02d.png");
  const std::string out = RunCommand(argv, &status, &err);
  ASSERT_EQ(status, 0) << err << out;
  EXPECT_NE(err.find("gst-launch-1.0 -q mcvolume"), std::string::npos) << err;
  EXPECT_NE(err.find("trigger=per-object"), std::string::npos) << err;
  std::vector<std::string> records;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) records.push_back(line);
  ASSERT_EQ(records.size(), static_cast<size_t>(kBalls)) << out;

  const std::vector<mcv::Camera> cams = mcv::DefaultRig();
  const cv::Vec3d c = mcv::DefaultRigCentre();
  for (int k = 0; k < kBalls; ++k) {
    const std::string& r = records[k];
    const mcv::MeasurementRecord record = RecordOf(r);
    EXPECT_EQ(record.object_id, k) << r;  // belt order: the leading ball first
    EXPECT_TRUE(record.complete) << r;
    // The sets it combined (frame indices: every frame gives one set).
    const std::vector<int> sets(record.sets.begin(), record.sets.end());
    ASSERT_FALSE(sets.empty()) << r;
    double truth = 0, truth_var = 0;
    for (int f : sets) {
      mcv::Scene scene;
      scene.objects.push_back(
          mcv::MakeSphere(cv::Vec3d(kStartX + kStep * f - kSpacing * k, c[1], kRadius), kRadius));
      std::vector<mcv::View> views;
      for (const mcv::Camera& cam : cams) views.push_back({cam, mcv::RenderMask(cam, scene)});
      mcv::MeasureParams p;
      p.estimator.points = 200000;
      p.estimator.seed = 1000 + f;
      const mcv::MeasurementRecord hull = mcv::Measure(views, {}, p);
      truth += hull.volume_cm3() / sets.size();
      truth_var += hull.stderr_cm3() * hull.stderr_cm3() / (sets.size() * sets.size());
    }
    const double v = record.volume_cm3(), se = record.stderr_cm3();
    const double tolerance = 0.005 * truth + 3 * std::sqrt(se * se + truth_var);
    EXPECT_NEAR(v, truth, tolerance) << "ball " << k << ": " << r;
    std::printf("ball %d: %.3f cm^3 from sets", k, v);
    for (int f : sets) std::printf(" %d", f);
    std::printf(", true-mask hull %.3f cm^3: %+.2f %%\n", truth, 100 * (v - truth) / truth);
  }
  // The files are the test's own.
  for (int cam = 0; cam < 5; ++cam) {
    for (int f = 0; f < kFrames; ++f) {
      char name[64];
      std::snprintf(name, sizeof name, "/cam%d-%02d.png", cam, f);
      g_remove((dir + name).c_str());
    }
    g_remove((dir + "/bg" + std::to_string(cam) + ".png").c_str());
  }
  g_rmdir(dir.c_str());
}

}  // namespace
