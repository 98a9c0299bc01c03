// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "synthetic_rig.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace mcv::test {

namespace {

constexpr double kPi = 3.14159265358979323846;

Camera LookAt(const cv::Vec3d& centre, const cv::Vec3d& target, const cv::Vec3d& up_hint, double f,
              double aspect, double cx, double cy, std::vector<double> distortion) {
  const cv::Vec3d z = cv::normalize(target - centre);
  const cv::Vec3d x = cv::normalize(z.cross(up_hint));
  const cv::Vec3d y = z.cross(x);
  Camera cam;
  cam.width = 1280;
  cam.height = 720;
  cam.K = cv::Matx33d(f, 0, cx, 0, f * aspect, cy, 0, 0, 1);
  cam.distortion = std::move(distortion);
  cam.R = cv::Matx33d(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);
  cam.t = -(cam.R * centre);
  return cam;
}

}  // namespace

BoardSpec SyntheticBoard() {
  BoardSpec b;
  b.cols = 10;
  b.rows = 7;
  b.square_mm = 18;
  return b;
}

std::vector<Camera> SyntheticRig(const BoardSpec& board) {
  const cv::Vec3d mid(board.square_mm * (board.cols - 1) / 2.0,
                      -board.square_mm * (board.rows - 1) / 2.0, 0);
  std::vector<Camera> rig;
  // Top: 380 mm above the board, slightly off its middle.
  rig.push_back(LookAt(mid + cv::Vec3d(4, -3, 380), mid, {0, 1, 0}, 1004, 1.0005, 643.5, 356.2,
                       {-0.06, 0.04, 0.0004, -0.0003, 0}));
  // East, north, west, south: 400 mm away, 40 degrees down (dev rig: 38-42).
  const double elevation[] = {40, 41.5, 38.5, 40.5};
  const double focal[] = {996, 1009, 992, 1001};
  const double cxs[] = {634.2, 641.9, 637.2, 645.9};
  const double cys[] = {361.9, 363.4, 355.3, 361.2};
  const double k1[] = {-0.05, -0.07, -0.04, -0.065};
  for (int i = 0; i < 4; ++i) {
    const double az = i * 90.0 * kPi / 180, el = elevation[i] * kPi / 180, d = 400;
    const cv::Vec3d c = mid + d * cv::Vec3d(std::cos(el) * std::cos(az),
                                            std::cos(el) * std::sin(az), std::sin(el));
    rig.push_back(LookAt(c, mid, {0, 0, 1}, focal[i], 1.0 - 0.0004 * i, cxs[i], cys[i],
                         {k1[i], 0.03, -0.0002 * i, 0.0003, 0}));
  }
  return rig;
}

std::vector<BoardPose> HandHeldPoses(const Camera& camera, const BoardSpec& board) {
  struct P {
    double x, y, depth, tilt_x, tilt_y, roll;
  };
  // Offsets in mm at the given depth; tilts and roll in degrees.
  const P poses[] = {
      {0, 0, 300, 0, 0, 0},      {-40, -30, 320, 35, 0, 5},   {40, 30, 320, -35, 0, -5},
      {-45, 30, 310, 0, 38, 10}, {45, -30, 310, 0, -38, -10}, {0, 0, 290, 25, 25, 0},
      {0, 0, 295, -25, -25, 20}, {-50, 0, 330, 20, -30, -15}, {50, 0, 330, -20, 30, 15},
      {0, -35, 340, 40, 0, 0},   {0, 30, 350, -30, 10, 90},   {0, 0, 320, 10, -15, 180},
  };
  std::vector<BoardPose> out;
  for (const P& p : poses) {
    // Move the board towards the middle of the view, then back it off, until
    // the whole pattern is in view, as a person holding it would.
    bool placed = false;
    for (int back = 0; back < 16 && !placed; ++back)
      for (int in = 0; in < 8 && !placed; ++in) {
        const double depth = p.depth * (1 + 0.03 * back), shrink = std::pow(0.85, in);
        const BoardPose pose = BoardPoseInFrontOf(camera, board, p.x * shrink, p.y * shrink, depth,
                                                  p.tilt_x, p.tilt_y, p.roll);
        if (BoardFullyVisible(camera, board, pose, 4)) {
          out.push_back(pose);
          placed = true;
        }
      }
    if (!placed)
      throw std::logic_error("hand-held board pose " + std::to_string(out.size()) +
                             " never fits in the view");
  }
  return out;
}

void WriteCaptures(const std::string& dir, const BoardSpec& board, const std::vector<Camera>& rig,
                   bool progress) {
  namespace fs = std::filesystem;
  const auto write = [](const std::string& path, const cv::Mat& image) {
    if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write");
  };
  BoardRenderOptions options;
  for (size_t i = 0; i < rig.size(); ++i) {
    const fs::path cam_dir = fs::path(dir) / ("cam" + std::to_string(i));
    fs::create_directories(cam_dir);
    const std::vector<BoardPose> poses = HandHeldPoses(rig[i], board);
    options.draw_belt = false;
    options.far = 60;  // a grey wall behind the hand-held board
    for (size_t k = 0; k < poses.size(); ++k) {
      options.seed = 1000 * i + k + 1;
      char name[32];
      std::snprintf(name, sizeof name, "board_%02zu.png", k);
      write((cam_dir / name).string(), RenderBoard(rig[i], board, poses[k], options));
    }
    options.draw_belt = true;
    options.far = 12;
    options.seed = 1000 * i + 999;
    write((cam_dir / "belt.png").string(), RenderBoard(rig[i], board, BoardPose{}, options));
    if (progress) {
      std::printf("%s: %zu board views and belt.png\n", cam_dir.string().c_str(), poses.size());
      std::fflush(stdout);
    }
  }
}

std::vector<Camera> WriteSyntheticCaptures(const std::string& dir, const BoardSpec& board) {
  const std::vector<Camera> rig = SyntheticRig(board);
  WriteCaptures(dir, board, rig);
  return rig;
}

}  // namespace mcv::test
