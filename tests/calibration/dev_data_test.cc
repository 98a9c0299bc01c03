// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-calibrate (path as the first argument) on the realistic dev renders
// (MCV_DEV_DATA/calib: Blender Cycles, 12 hand-held views and one flat view
// per camera): all five cameras against gt_cameras.yml, every view used.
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
  // The options spelled --opt=value, as --opt value.
  const test::RunResult r = test::RunTool(
      g_tool, {"--board=9x6", "--square=20", "--rig", (dev / "calib").string(), "--output=" + out});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Every board a person can see is used: 12 of 12 views on every camera
  // (cam1's intr_03.png, under-exposed, was once refused by the quick check).
  for (const char* cam :
       {"cam0 (top)", "cam1 (east)", "cam2 (north)", "cam3 (west)", "cam4 (south)"}) {
    const std::string label = std::string("[") + cam + "] intrinsics from 12 of 12 images";
    EXPECT_NE(r.output.find(label), std::string::npos) << label << "\n" << r.output;
  }
  EXPECT_EQ(r.output.find("left out"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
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

// The board given the other way round (6x9 for the 9x6 board) calibrates,
// the world frame turned by 90 degrees, and says so on stderr.
TEST(DevData, TransposedBoardIsWarnedOf) {
  const std::string env = devdata::DirFromEnv();
  if (env.empty() || !fs::is_directory(fs::path(env) / "calib"))
    GTEST_SKIP() << "MCV_DEV_DATA (" << (env.empty() ? "unset" : env)
                 << ") has no calib/ folder: dev data not present, test skipped";
  const fs::path cam = fs::path(env) / "calib";
  const std::string out = test::MakeTempDir("mcv-calib-dev-6x9");
  const test::RunResult r = test::RunTool(
      g_tool, {"--board", "6x9", "--square", "20", "--intrinsics",
               (cam / "cam3_west" / "intr_*.png").string(), "--extrinsic",
               (cam / "flat" / "cam3_west.png").string(), "--output", out + "/cam3.yml", "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mcv-calibrate: warning: --board 6x9 gives the shorter side first"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("turned by 90 degrees from --board 9x6"), std::string::npos) << r.output;
  // And it is so: the camera's x axis in the world frame is the 9x6 one's y.
  const std::vector<Camera> truth = devdata::LoadCameras(
      (fs::path(env) / "gt_cameras.yml").string());
  const Camera turned = LoadCamera(out + "/cam3.yml");
  const cv::Matx33d d = truth[3].R.t() * turned.R;  // world 9x6 <- world 6x9
  EXPECT_NEAR(std::abs(d(0, 1)), 1.0, 0.01) << cv::Mat(d);
  fs::remove_all(out);
}

}  // namespace
}  // namespace mcv

int main(int argc, char** argv) { return mcv::test::ToolTestMain(argc, argv); }
