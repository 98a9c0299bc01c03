// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// A synthetic five-camera rig like the default one (one camera above the
// belt, four around it 40 degrees down, 1280x720, about 65 degrees of
// horizontal field, webcam-like barrel distortion), in the world frame of the
// flat calibration board, and the board views a person would capture for it.
#pragma once

#include "calib/board_render.h"
#include "calib/chessboard.h"
#include "core/camera.h"

#include <string>
#include <vector>

namespace mcv::test {

// The board used for the synthetic captures: 10x7 inner corners, 18 mm
// squares (the other parity from the dev data's 9x6, 20 mm).
BoardSpec SyntheticBoard();

// Cameras 0..4 (top, east, north, west, south) aimed at the middle of the
// flat board, each with slightly different intrinsics and distortion.
std::vector<Camera> SyntheticRig(const BoardSpec& board);

// Twelve hand-held board poses in front of `camera` (tilted up to 40 degrees,
// turned, towards the corners of the image, one upside down), the whole
// pattern in view in every one. Taken with the camera off the rig: no belt.
std::vector<BoardPose> HandHeldPoses(const Camera& camera, const BoardSpec& board);

// Renders the captures of `rig` into `dir` in the layout mcv-calibrate --rig
// reads: dir/camN/board_NN.png (HandHeldPoses) and dir/camN/belt.png (the
// board flat at the world origin). Throws naming a file it cannot write;
// with `progress`, says on stdout what each camera's folder holds.
void WriteCaptures(const std::string& dir, const BoardSpec& board, const std::vector<Camera>& rig,
                   bool progress = false);

// WriteCaptures of SyntheticRig(board). Returns the rig.
std::vector<Camera> WriteSyntheticCaptures(const std::string& dir, const BoardSpec& board);

}  // namespace mcv::test
