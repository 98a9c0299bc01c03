// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-calibrate (path as the first argument) on the realistic dev renders
// (MCV_DEV_DATA/calib: Blender Cycles, 12 hand-held views and one flat view
// per camera): all five cameras against gt_cameras.yml.
#include "calib_test_util.h"
#include "core/calibration.h"
#include "devdata.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace mcv {
namespace {

using test::g_tool;

TEST(DevData, FiveCamerasMatchTheTruth) {
  const std::string env = devdata::DirFromEnv();
  if (env.empty() || !fs::is_directory(fs::path(env) / "calib"))
    GTEST_SKIP() << "MCV_DEV_DATA (" << (env.empty() ? "unset" : env)
                 << ") has no calib/ folder: dev data not present, test skipped";
  const fs::path dev(env);
  const std::vector<Camera> truth = devdata::LoadCameras((dev / "gt_cameras.yml").string());
  ASSERT_EQ(truth.size(), 5u);
  const std::string out = test::MakeTempDir("mcv-calib-dev");
  const test::RunResult r = test::RunTool(g_tool, {"--board", "9x6", "--square", "20", "--rig",
                                                   (dev / "calib").string(), "--output", out});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The dev folders are camN_name/ with the flat views in flat/.
  EXPECT_NE(r.output.find("cam2 (north)"), std::string::npos) << r.output;
  const std::vector<Camera> rig = LoadRig(out + "/rig.yml");
  ASSERT_EQ(rig.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    const test::CameraErrors e = test::Compare(rig[i], truth[i]);
    std::printf("dev cam%zu: %s  RMS %.3f px\n", i, test::Describe(e).c_str(),
                rig[i].rms_reprojection_error);
    test::ExpectWithinTolerance(e, "dev cam" + std::to_string(i));
    EXPECT_LT(rig[i].rms_reprojection_error, 0.5);
    const Camera one = LoadCamera(out + "/cam" + std::to_string(i) + ".yml");
    EXPECT_EQ(one.t, rig[i].t);
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace mcv

int main(int argc, char** argv) { return mcv::test::ToolTestMain(argc, argv); }
