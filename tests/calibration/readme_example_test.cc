// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The README's calibration example, run as the README shows it: the shell
// block between the "README test: calibration" marker and "end README test"
// is taken from README.md itself (so the test fails when the README drifts
// from what works) and run by bash -eu in a fresh folder laid out like the
// repository root after ./scripts/demo.sh (build/ is the build tree; the
// README's paths are relative to the root). Then the rig it wrote is the
// sample rig it rendered, within the calibration tests' tolerances, and the
// demo's ball measured through it is the README's figure.
#include "calib_test_util.h"
#include "core/calibration.h"
#include "run_command.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace mcv {
namespace {

constexpr const char* kBegin = "<!-- README test: calibration";
constexpr const char* kEnd = "<!-- end README test -->";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The commands of the one ```sh block between the markers; "" (and a test
// failure) when the markers or the block are not there.
std::string CalibrationBlock(const std::string& readme) {
  const size_t begin = readme.find(kBegin);
  const size_t end = readme.find(kEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) {
    ADD_FAILURE() << "README.md has no block between '" << kBegin << "' and '" << kEnd << "'";
    return "";
  }
  const std::string between = readme.substr(begin, end - begin);
  const size_t open = between.find("```sh\n");
  const size_t close = between.rfind("```");
  if (open == std::string::npos || close == std::string::npos || close <= open) {
    ADD_FAILURE() << "no ```sh block between the README test markers:\n" << between;
    return "";
  }
  return between.substr(open + 6, close - open - 6);
}

TEST(ReadmeCalibration, RunsAsWrittenAndRecoversTheSampleRig) {
  const std::string src = test::Env("MCV_SOURCE_ROOT"), build = test::Env("MCV_BUILD_ROOT");
  ASSERT_FALSE(src.empty());
  ASSERT_FALSE(build.empty());
  const std::string block = CalibrationBlock(ReadFile(src + "/README.md"));
  ASSERT_FALSE(block.empty());
  // What the test relies on is in the block: a change there must be looked
  // at here too.
  EXPECT_NE(block.find("mcv-render-captures"), std::string::npos) << block;
  EXPECT_NE(block.find("mcv-calibrate"), std::string::npos) << block;

  // The repository root as the README's reader has it: the build tree in
  // build/, the sources beside it.
  const std::string dir = test::MakeTempDir("mcv-readme-calibration");
  fs::create_directory_symlink(build, dir + "/build");
  for (const char* d : {"calibration", "pipelines"})
    fs::create_directory_symlink(src + "/" + d, dir + "/" + d);
  {
    std::ofstream script(dir + "/readme-calibration.sh");
    script << block;
  }
  int status = 0;
  std::string err;
  const std::string out = test::RunCommand(
      {"bash", "-c", "cd \"$1\" && bash -eu readme-calibration.sh", "bash", dir}, &status, &err);
  ASSERT_EQ(status, 0) << "the README's calibration block failed:\n" << block << "\n" << out << err;

  // The rig it wrote: five cameras, each the sample rig's camera it rendered.
  const std::vector<Camera> truth = LoadRig(src + "/calibration/rig/default-rig.yml");
  const std::vector<Camera> rig = LoadRig(dir + "/my-rig/rig.yml");
  ASSERT_EQ(rig.size(), truth.size());
  for (size_t i = 0; i < rig.size(); ++i) {
    const test::CameraErrors e = test::Compare(rig[i], truth[i]);
    const std::string what = "cam" + std::to_string(i);
    test::ExpectWithinTolerance(e, what);
    std::printf("%s: %s\n", what.c_str(), test::Describe(e).c_str());
    EXPECT_TRUE(fs::exists(dir + "/my-rig/" + what + ".yml")) << what;
  }

  // The demo's ball through it: the README's 215.92 cm^3 within 0.5 % (the
  // calibration tests' tolerance for a ball through a recovered rig).
  const std::string all = out + err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(all, m, std::regex("measured volume: ([0-9.]+) cm\\^3"))) << all;
  const double volume = std::stod(m[1]);
  std::printf("ball through the recovered rig: %.2f cm^3 (sample rig: 215.92)\n", volume);
  EXPECT_NEAR(volume, 215.92, 0.005 * 215.92) << all;

  fs::remove_all(dir);
}

}  // namespace
}  // namespace mcv
