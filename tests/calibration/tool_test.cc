// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The installed program, mcv-calibrate (its path is the first argument), on
// rendered captures of a synthetic five-camera rig: rig mode and one-camera
// mode recover the true cameras; outliers are named and left out; bad input
// is a clear message, a non-zero exit, and no file written.
#include "calib/chessboard.h"
#include "calib/board_render.h"
#include "calib_test_util.h"
#include "core/calibration.h"
#include "core/measure.h"
#include "render/renderer.h"
#include "render/shapes.h"
#include "synthetic_rig.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace mcv {
namespace {

using test::g_tool;

class Tool : public ::testing::Test {
 protected:
  // Renders the captures and calibrates the whole rig once; the tests look
  // at the result.
  static void SetUpTestSuite() {
    captures_ = test::MakeTempDir("mcv-calib-captures");
    truth_ = test::WriteSyntheticCaptures(captures_, test::SyntheticBoard());
    rig_out_ = test::MakeTempDir("mcv-calib-rig");
    rig_run_ = test::RunTool(g_tool, Args({"--rig", captures_, "--output", rig_out_ + "/rig",
                                           "--annotate", rig_out_ + "/annotated"}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(captures_);
    fs::remove_all(rig_out_);
  }

  void SetUp() override { out_ = test::MakeTempDir("mcv-calib-out"); }
  void TearDown() override { fs::remove_all(out_); }

  static std::vector<std::string> BoardArgs() { return {"--board", "10x7", "--square", "18"}; }
  static std::vector<std::string> Args(std::vector<std::string> more) {
    std::vector<std::string> a = BoardArgs();
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
  bool OutputEmpty() const { return fs::is_empty(out_); }

  static std::string captures_;
  static std::vector<Camera> truth_;
  static std::string rig_out_;
  static test::RunResult rig_run_;
  std::string out_;
};
std::string Tool::captures_;
std::vector<Camera> Tool::truth_;
std::string Tool::rig_out_;
test::RunResult Tool::rig_run_;

TEST_F(Tool, RigModeRecoversEveryCamera) {
  const std::string annotate = rig_out_ + "/annotated";
  const test::RunResult& r = rig_run_;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Progress and the summary table.
  EXPECT_NE(r.output.find("[cam3] 5/12 board_04.png: board found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("viewing direction"), std::string::npos);
  const std::vector<Camera> rig = LoadRig(rig_out_ + "/rig/rig.yml");
  ASSERT_EQ(rig.size(), 5u);
  for (size_t i = 0; i < rig.size(); ++i) {
    const Camera one = LoadCamera(rig_out_ + "/rig/cam" + std::to_string(i) + ".yml");
    EXPECT_EQ(one.K, rig[i].K);
    EXPECT_EQ(one.R, rig[i].R);
    const test::CameraErrors e = test::Compare(rig[i], truth_[i]);
    std::printf("synthetic cam%zu: %s  RMS %.3f px\n", i, test::Describe(e).c_str(),
                rig[i].rms_reprojection_error);
    test::ExpectWithinTolerance(e, "synthetic cam" + std::to_string(i));
    EXPECT_GT(rig[i].rms_reprojection_error, 0);
    EXPECT_LT(rig[i].rms_reprojection_error, 0.5);
    EXPECT_TRUE(fs::is_regular_file(annotate + "/cam" + std::to_string(i) + "_belt_axes.png"));
  }
  EXPECT_TRUE(fs::is_regular_file(annotate + "/cam0_board_00_corners.png"));
}

// The end-to-end check: the paper's ball measured through the
// recovered calibration comes out as through the true one.
TEST_F(Tool, BallMeasuresTheSameWithTheRecoveredCalibration) {
  ASSERT_EQ(rig_run_.exit_code, 0) << rig_run_.output;
  const std::vector<Camera> recovered = LoadRig(rig_out_ + "/rig/rig.yml");
  ASSERT_EQ(recovered.size(), truth_.size());
  const BoardSpec b = test::SyntheticBoard();
  const double radius = 36.8;
  Scene scene;
  scene.objects.push_back(MakeSphere(
      {b.square_mm * (b.cols - 1) / 2, -b.square_mm * (b.rows - 1) / 2, radius}, radius));
  std::vector<View> true_views, recovered_views;
  std::vector<std::string> names;
  for (size_t i = 0; i < truth_.size(); ++i) {
    const cv::Mat mask = RenderMask(truth_[i], scene);  // what the cameras really see
    true_views.push_back({truth_[i], mask});
    recovered_views.push_back({recovered[i], mask});
    names.push_back("cam" + std::to_string(i));
  }
  MeasureParams params;
  params.estimator.points = 1 << 20;
  params.estimator.seed = 7;
  const MeasurementRecord with_truth = Measure(true_views, names, params);
  const MeasurementRecord with_recovered = Measure(recovered_views, names, params);
  const double v_true = with_truth.estimate.volume_mm3, v_rec = with_recovered.estimate.volume_mm3;
  ASSERT_GT(v_true, 0);
  EXPECT_TRUE(with_truth.complete);
  EXPECT_TRUE(with_recovered.complete);
  const double rel = v_rec / v_true - 1;
  std::printf(
      "ball: true calibration %.1f mm^3 (stderr %.1f), recovered %.1f mm^3 (stderr %.1f): %+.3f "
      "%%\n",
      v_true, with_truth.estimate.stderr_mm3, v_rec, with_recovered.estimate.stderr_mm3, 100 * rel);
  EXPECT_LT(std::abs(rel), 0.005);
}

TEST_F(Tool, OneCameraWithGlobAndQuiet) {
  const std::string out = out_ + "/calibration/cam2.yml";
  const test::RunResult r = test::RunTool(
      g_tool, Args({"--intrinsics", captures_ + "/cam2/board_*.png", "--extrinsic",
                    captures_ + "/cam2/belt.png", "--output", out, "--quiet"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet: nothing unless there is an error
  const Camera cam = LoadCamera(out);
  test::ExpectWithinTolerance(test::Compare(cam, truth_[2]), "cam2 alone");
}

// A calibration that cannot be written is a failure naming the file, never
// "wrote" over a full disk.
TEST_F(Tool, UnwritableOutputFailsNamingTheFile) {
  const test::RunResult r = test::RunTool(
      g_tool, Args({"--intrinsics", captures_ + "/cam2/board_*.png", "--extrinsic",
                    captures_ + "/cam2/belt.png", "--output", "/dev/full"}));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/dev/full"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot be written"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("wrote"), std::string::npos) << r.output;
}

TEST_F(Tool, OutlierIsNamedAndTheRestStillCalibrate) {
  // cam1's captures, plus a frame from another camera that slipped in.
  const fs::path dir = fs::path(out_) / "in";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(fs::path(captures_) / "cam1"))
    fs::copy_file(e.path(), dir / e.path().filename());
  const BoardSpec board = test::SyntheticBoard();
  Camera other = truth_[1];
  other.K(0, 0) *= 0.9;
  other.K(1, 1) *= 0.9;
  other.distortion = {0.15, 0, 0, 0, 0};
  BoardRenderOptions opt;
  opt.draw_belt = false;
  const std::vector<BoardPose> poses = test::HandHeldPoses(truth_[1], board);
  cv::imwrite((dir / "board_12.png").string(), RenderBoard(other, board, poses[1], opt));
  // And one with no board at all.
  BoardPose away;
  away.t = cv::Vec3d(5000, 0, 0);
  cv::imwrite((dir / "board_13.png").string(), RenderBoard(truth_[1], board, away, opt));

  const test::RunResult r = test::RunTool(
      g_tool, Args({"--intrinsics", (dir / "board_*.png").string(), "--extrinsic",
                    (dir / "belt.png").string(), "--output", out_ + "/cam1.yml"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("board_12.png             left out: outlier"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("board_13.png: left out: no 10x7 chessboard found"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("intrinsics from 12 of 14 images"), std::string::npos) << r.output;
  test::ExpectWithinTolerance(test::Compare(LoadCamera(out_ + "/cam1.yml"), truth_[1]),
                              "cam1 with outlier");
}

TEST_F(Tool, TooFewImagesSaysHowManyWereUsable) {
  const test::RunResult r = test::RunTool(
      g_tool, Args({"--intrinsics", captures_ + "/cam0/board_0[0-3].png", "--extrinsic",
                    captures_ + "/cam0/belt.png", "--output", out_ + "/cam0.yml"}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("only 4 usable board images of 4, at least 6 needed"), std::string::npos)
      << r.output;
  EXPECT_TRUE(OutputEmpty());
}

TEST_F(Tool, NoImagesMatchTheGlob) {
  const test::RunResult r = test::RunTool(
      g_tool, Args({"--intrinsics", captures_ + "/cam0/nothing_*.png", "--extrinsic",
                    captures_ + "/cam0/belt.png", "--output", out_ + "/cam0.yml"}));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no files match"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nothing_*.png"), std::string::npos) << r.output;
  EXPECT_TRUE(OutputEmpty());
}

TEST_F(Tool, AFileThatIsNotAnImage) {
  const std::string bogus = out_ + "/board_99.png";
  std::ofstream(bogus) << "not a picture\n";
  const std::string out = out_ + "/result/cam0.yml";
  test::RunResult r = test::RunTool(
      g_tool, Args({"--intrinsics", captures_ + "/cam0/board_*.png", "--intrinsics", bogus,
                    "--extrinsic", captures_ + "/cam0/belt.png", "--output", out}));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(bogus + ": not an image"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // As the belt image too.
  r = test::RunTool(g_tool, Args({"--intrinsics", captures_ + "/cam0/board_*.png", "--extrinsic",
                                  bogus, "--output", out}));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(bogus + ": not an image"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Tool, BoardSizeThatDoesNotMatch) {
  const test::RunResult r = test::RunTool(
      g_tool, {"--board", "9x6", "--square", "18", "--intrinsics",
               captures_ + "/cam4/board_0[0-2].png", "--extrinsic", captures_ + "/cam4/belt.png",
               "--output", out_ + "/cam4.yml", "--min-images", "3"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("only 0 usable board images of 3"), std::string::npos) << r.output;
  EXPECT_TRUE(OutputEmpty());
}

TEST_F(Tool, SquareSizeOfZeroAndOtherUsageErrors) {
  const std::vector<std::vector<std::string>> cases = {
      {"--board", "10x7", "--square", "0"},   {"--board", "10x7", "--square", "-5"},
      {"--board", "10x7", "--square", "abc"}, {"--board", "10by7", "--square", "18"},
      {"--board", "8x6", "--square", "18"},
  };
  const std::vector<std::string> expect = {"square size", "square size", "not a number",
                                           "COLSxROWS", "odd"};
  for (size_t i = 0; i < cases.size(); ++i) {
    std::vector<std::string> a = cases[i];
    for (const char* s : {"--intrinsics"}) a.push_back(s);
    a.push_back(captures_ + "/cam0/board_*.png");
    a.insert(a.end(), {"--extrinsic", captures_ + "/cam0/belt.png", "--output", out_ + "/c.yml"});
    const test::RunResult r = test::RunTool(g_tool, a);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(expect[i]), std::string::npos) << r.output;
    EXPECT_TRUE(OutputEmpty());
  }
  const test::RunResult r = test::RunTool(g_tool, {"--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--frobnicate"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mcv-calibrate --help"), std::string::npos) << r.output;
}

TEST_F(Tool, RigCameraWhoseBeltImageShowsNoBoard) {
  // A two-camera rig (any count works; two keep the test quick) whose
  // cam1's belt image has no board on it.
  const fs::path rig = fs::path(out_) / "captures";
  fs::create_directories(rig);
  for (const char* cam : {"cam0", "cam1"})
    fs::copy(fs::path(captures_) / cam, rig / cam, fs::copy_options::recursive);
  BoardPose away;
  away.t = cv::Vec3d(5000, 0, 0);
  cv::imwrite((rig / "cam1" / "belt.png").string(),
              RenderBoard(truth_[1], test::SyntheticBoard(), away));
  const fs::path out = fs::path(out_) / "rig-out";
  const test::RunResult r = test::RunTool(g_tool,
                                          Args({"--rig", rig.string(), "--output", out.string()}));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("error: cam1: " + (rig / "cam1" / "belt.png").string() +
                          ": the board flat on the belt is not found"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("1 of 2 cameras failed; nothing written"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace mcv

int main(int argc, char** argv) { return mcv::test::ToolTestMain(argc, argv); }
