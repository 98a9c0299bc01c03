// The installed program, mcv-calibrate (its path is the first argument), on
// rendered captures of a synthetic five-camera rig: rig mode and one-camera
// mode recover the true cameras; outliers are named and left out; bad input
// is a clear message, a non-zero exit, and no file written.
#include "calib/chessboard.h"
#include "calib/board_render.h"
#include "calib_test_util.h"
#include "core/calibration.h"
#include "synthetic_rig.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace mcv {
namespace {

std::string g_tool;

class Tool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    captures_ = test::MakeTempDir("mcv-calib-captures");
    truth_ = test::WriteSyntheticCaptures(captures_, test::SyntheticBoard());
  }
  static void TearDownTestSuite() { fs::remove_all(captures_); }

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
  std::string out_;
};
std::string Tool::captures_;
std::vector<Camera> Tool::truth_;

TEST_F(Tool, RigModeRecoversEveryCamera) {
  const std::string annotate = out_ + "/annotated";
  const test::RunResult r =
      test::RunTool(g_tool, Args({"--rig", captures_, "--output", out_ + "/rig", "--annotate", annotate}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Progress and the summary table.
  EXPECT_NE(r.output.find("[cam3] 5/12 board_04.png: board found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("viewing direction"), std::string::npos);
  const std::vector<Camera> rig = LoadRig(out_ + "/rig/rig.yml");
  ASSERT_EQ(rig.size(), 5u);
  for (size_t i = 0; i < rig.size(); ++i) {
    const Camera one = LoadCamera(out_ + "/rig/cam" + std::to_string(i) + ".yml");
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

  const test::RunResult r =
      test::RunTool(g_tool, Args({"--intrinsics", (dir / "board_*.png").string(), "--extrinsic",
                                  (dir / "belt.png").string(), "--output", out_ + "/cam1.yml"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("board_12.png             left out: outlier"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("board_13.png: left out: no 10x7 chessboard found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("intrinsics from 12 of 14 images"), std::string::npos) << r.output;
  test::ExpectWithinTolerance(test::Compare(LoadCamera(out_ + "/cam1.yml"), truth_[1]), "cam1 with outlier");
}

TEST_F(Tool, TooFewImagesSaysHowManyWereUsable) {
  const test::RunResult r = test::RunTool(
      g_tool, Args({"--intrinsics", captures_ + "/cam0/board_0[0-3].png", "--extrinsic",
                    captures_ + "/cam0/belt.png", "--output", out_ + "/cam0.yml"}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("only 4 usable board images of 4, at least 6 needed"), std::string::npos) << r.output;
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
      {"--board", "10x7", "--square", "0"},
      {"--board", "10x7", "--square", "-5"},
      {"--board", "10x7", "--square", "abc"},
      {"--board", "10by7", "--square", "18"},
      {"--board", "8x6", "--square", "18"},
  };
  const std::vector<std::string> expect = {"square size", "square size", "not a number", "COLSxROWS",
                                           "odd"};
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
  EXPECT_NE(r.output.find("usage"), std::string::npos);
}

TEST_F(Tool, RigCameraWhoseBeltImageShowsNoBoard) {
  const fs::path rig = fs::path(out_) / "captures";
  fs::copy(captures_, rig, fs::copy_options::recursive);
  // cam3's belt image without the board on it.
  BoardPose away;
  away.t = cv::Vec3d(5000, 0, 0);
  cv::imwrite((rig / "cam3" / "belt.png").string(),
              RenderBoard(truth_[3], test::SyntheticBoard(), away));
  const fs::path out = fs::path(out_) / "rig-out";
  const test::RunResult r =
      test::RunTool(g_tool, Args({"--rig", rig.string(), "--output", out.string()}));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("error: cam3: " + (rig / "cam3" / "belt.png").string() +
                          ": the board flat on the belt is not found"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("1 of 5 cameras failed; nothing written"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace mcv

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH_TO_MCV_CALIBRATE [gtest options]\n", argv[0]);
    return 2;
  }
  mcv::g_tool = argv[1];
  return RUN_ALL_TESTS();
}
