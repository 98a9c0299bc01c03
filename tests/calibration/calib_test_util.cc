// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "calib_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <sys/wait.h>

namespace mcv::test {

namespace {

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

RunResult RunTool(const std::string& tool, const std::vector<std::string>& args) {
  std::string cmd = Quote(tool);
  for (const std::string& a : args) cmd += " " + Quote(a);
  cmd += " 2>&1";
  RunResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

CameraErrors Compare(const Camera& recovered, const Camera& truth) {
  CameraErrors e;
  e.fx_pct = 100 * std::abs(recovered.K(0, 0) / truth.K(0, 0) - 1);
  e.fy_pct = 100 * std::abs(recovered.K(1, 1) / truth.K(1, 1) - 1);
  e.pp_px = std::hypot(recovered.K(0, 2) - truth.K(0, 2), recovered.K(1, 2) - truth.K(1, 2));
  e.centre_mm = cv::norm(recovered.Centre() - truth.Centre());
  const cv::Matx33d d = truth.R.t() * recovered.R;
  const double c = std::clamp((d(0, 0) + d(1, 1) + d(2, 2) - 1) / 2, -1.0, 1.0);
  e.rotation_deg = std::acos(c) * 180 / 3.14159265358979323846;
  return e;
}

std::string Describe(const CameraErrors& e) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "fx %.3f %%  fy %.3f %%  pp %.2f px  centre %.3f mm  rotation %.4f deg", e.fx_pct,
                e.fy_pct, e.pp_px, e.centre_mm, e.rotation_deg);
  return buf;
}

void ExpectWithinTolerance(const CameraErrors& e, const std::string& what) {
  EXPECT_LT(e.fx_pct, 0.5) << what;
  EXPECT_LT(e.fy_pct, 0.5) << what;
  EXPECT_LT(e.pp_px, 2.0) << what;
  EXPECT_LT(e.centre_mm, 1.0) << what;
  EXPECT_LT(e.rotation_deg, 0.1) << what;
}

std::string MakeTempDir(const std::string& prefix) {
  std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

std::string g_tool;

int ToolTestMain(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH_TO_MCV_CALIBRATE [gtest options]\n", argv[0]);
    return 2;
  }
  g_tool = argv[1];
  return RUN_ALL_TESTS();
}

}  // namespace mcv::test
