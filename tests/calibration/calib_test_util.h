// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Helpers for the calibration tests: running the mcv-calibrate binary, and
// comparing a recovered camera with the true one.
#pragma once

#include "core/camera.h"

#include <string>
#include <vector>

namespace mcv::test {

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `tool` with the arguments (each shell-quoted) and collects its output.
RunResult RunTool(const std::string& tool, const std::vector<std::string>& args);

// How far a recovered camera is from the truth.
struct CameraErrors {
  double fx_pct = 0, fy_pct = 0;  // relative focal length error, %
  double pp_px = 0;               // principal point distance, px
  double centre_mm = 0;           // camera centre distance, mm
  double rotation_deg = 0;        // angle of R_true^T R, degrees
};
CameraErrors Compare(const Camera& recovered, const Camera& truth);
std::string Describe(const CameraErrors& e);

// The tolerances: fx, fy within 0.5 %, principal point within 2 px,
// centre within 1 mm, rotation within 0.1 degree.
void ExpectWithinTolerance(const CameraErrors& e, const std::string& what);

// A fresh empty folder under the system temp dir.
std::string MakeTempDir(const std::string& prefix);

// The mcv-calibrate binary the tests below run (the first argument).
extern std::string g_tool;

// main() of a test that runs the binary: takes its path from argv[1] into
// g_tool, then runs every test.
int ToolTestMain(int argc, char** argv);

}  // namespace mcv::test
