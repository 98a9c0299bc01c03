// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-render-captures: the chessboard images a person would take to
// calibrate a rig, rendered by lib/calib/board_render for the cameras of a
// calibration file, so that mcv-calibrate can be tried (and tested, the
// README's example) with no camera:
//
//   mcv-render-captures [--rig FILE] [--board COLSxROWS] [--square MM] DIR
//
// writes, per camera N of the rig, DIR/camN/board_00.png .. board_11.png
// (twelve hand-held views, tilted up to 40 degrees, towards the image
// corners, one upside down; the camera off the rig, no belt) and
// DIR/camN/belt.png (the board lying flat on the belt, defining the world
// frame, seen by the mounted camera): the layout `mcv-calibrate --rig DIR`
// reads. Without --rig, the synthetic webcam rig of the calibration tests
// (tests/calibration/synthetic_rig.h, barrel distortion) with its 10x7, 18 mm
// board.
#include "calib/board_render.h"
#include "calib/chessboard.h"
#include "core/calibration.h"
#include "synthetic_rig.h"

#include <glib.h>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// A rig's cameras with the flat board at the world origin fully in view of
// each: otherwise its belt image could not calibrate the pose.
void CheckBeltViews(const std::vector<mcv::Camera>& rig, const mcv::BoardSpec& board,
                    const std::string& rig_name) {
  for (size_t i = 0; i < rig.size(); ++i)
    if (!mcv::BoardFullyVisible(rig[i], board, mcv::BoardPose{}, 4))
      throw std::runtime_error(rig_name + ": camera_" + std::to_string(i) + " does not see the " +
                               std::to_string(board.cols) + "x" + std::to_string(board.rows) +
                               " board lying at the world origin whole");
}

}  // namespace

int main(int argc, char** argv) {
  gchar* rig_file = nullptr;
  gchar* board_text = nullptr;
  gdouble square = 0;
  const GOptionEntry entries[] = {
      {"rig", 0, 0, G_OPTION_ARG_FILENAME, &rig_file,
       "Rig calibration file whose cameras take the images (default: the synthetic webcam rig "
       "of the calibration tests)",
       "FILE"},
      {"board", 0, 0, G_OPTION_ARG_STRING, &board_text,
       "Inner corners of the board, COLSxROWS (default 10x7 without --rig, 9x6 with it)",
       "COLSxROWS"},
      {"square", 0, 0, G_OPTION_ARG_DOUBLE, &square,
       "Square size in mm (default 18 without --rig, 20 with it)", "MM"},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext* context = g_option_context_new("DIR");
  g_option_context_set_summary(
      context,
      "Renders the chessboard images for calibrating every camera of a rig into DIR/camN/\n"
      "(board_00.png .. board_11.png hand-held, belt.png flat on the belt), the layout\n"
      "`mcv-calibrate --rig DIR` reads.");
  g_option_context_add_main_entries(context, entries, nullptr);
  GError* error = nullptr;
  const gboolean parsed = g_option_context_parse(context, &argc, &argv, &error);
  g_option_context_free(context);
  if (!parsed || argc != 2) {
    std::fprintf(stderr, "mcv-render-captures: %s (see --help)\n",
                 error ? error->message : "give one output folder, DIR");
    if (error) g_error_free(error);
    return 2;
  }
  int status = 0;
  try {
    mcv::BoardSpec board = mcv::test::SyntheticBoard();
    std::vector<mcv::Camera> rig;
    if (rig_file) {
      board = mcv::ParseBoardSize(board_text ? board_text : "9x6", square > 0 ? square : 20);
      rig = mcv::LoadRig(rig_file);
      CheckBeltViews(rig, board, rig_file);
    } else {
      if (board_text || square > 0)
        board = mcv::ParseBoardSize(board_text ? board_text : "10x7", square > 0 ? square : 18);
      rig = mcv::test::SyntheticRig(board);
      CheckBeltViews(rig, board, "the synthetic rig");
    }
    mcv::test::WriteCaptures(argv[1], board, rig, /*progress=*/true);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcv-render-captures: %s\n", e.what());
    status = 1;
  }
  g_free(rig_file);
  g_free(board_text);
  return status;
}
