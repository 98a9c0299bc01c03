// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// A planar chessboard renderer for calibration tests: a printed board with a
// white margin in any pose, seen by a calibrated camera (lens distortion
// included), anti-aliased by supersampling, on a dark belt.
#pragma once

#include "calib/chessboard.h"
#include "core/camera.h"

#include <cstdint>
#include <vector>

namespace mcv {

struct BoardRenderOptions {
  double margin_mm = 15;  // white card beyond the outer squares
  int supersample = 4;    // rays per pixel side
  double black = 25;      // grey levels of the print
  double white = 215;
  double belt = 38;  // the belt plane z = 0 (dark grey, as on the line)
  // Draw the belt plane. Off for hand-held views taken with the camera off
  // the rig (intrinsics do not need the belt), where the board may be
  // anywhere in front of the camera.
  bool draw_belt = true;
  double far = 12;           // rays that hit neither board nor belt
  double noise_sigma = 1.0;  // Gaussian pixel noise, grey levels
  uint64_t seed = 1;
};

// Pose of the board in the world: X_world = R * X_board + t, where the board
// frame is the one of BoardSpec::ObjectPoints (origin at the first inner
// corner, z out of the printed face). Identity = lying flat on the belt and
// defining the world frame.
struct BoardPose {
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t = cv::Vec3d(0, 0, 0);
};

// 8-bit BGR image (grey content) of the board as `camera` sees it. Each pixel
// averages supersample^2 rays through the camera's WorldRayFromImg; a ray hits
// the board's printed face if it meets the card plane within the card, else
// the belt plane z = 0 if it meets it (and draw_belt). Only pixels near an edge are
// supersampled (the others see one region); rows run in parallel.
cv::Mat RenderBoard(const Camera& camera, const BoardSpec& board, const BoardPose& pose,
                    const BoardRenderOptions& options = {});

// A board pose held in front of `camera`: the board centre at
// (x_offset, y_offset, depth) in the camera frame, facing the camera and
// turned by the given angles (degrees) about the camera's x, y and z axes.
BoardPose BoardPoseInFrontOf(const Camera& camera, const BoardSpec& board, double x_offset_mm,
                             double y_offset_mm, double depth_mm, double tilt_x_deg,
                             double tilt_y_deg, double roll_deg);

// True when the whole printed pattern (the inner corners and the outer
// squares) projects inside the image with `border_px` to spare, in front of
// the camera; the white margin may be cut.
bool BoardFullyVisible(const Camera& camera, const BoardSpec& board, const BoardPose& pose,
                       double border_px);

}  // namespace mcv
