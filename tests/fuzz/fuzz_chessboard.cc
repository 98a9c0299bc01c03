// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The chessboard detector (calib/chessboard.h) on small images made of the
// input: its front picks the board (2..12 inner corners each way, any
// square size), the detector, the image size (8..160 px each way), grey or
// BGR; the rest is the pixels, row by row. A found board has exactly the
// board's corner count, all finite, and its reported order is one of the
// four the docs name. Then the helpers DetectBoard uses are called on
// corners the input places anywhere around the image (OrientationScore,
// PatternContinues, Handedness, the two reorderings): never a crash, a
// read outside the image, or a score outside [-1, 1].
#include "calib/chessboard.h"
#include "fuzz_input.h"
#include "fuzz_target.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace {

using mcv::fuzz::FuzzInput;

bool Finite(const std::vector<cv::Point2f>& corners) {
  for (const cv::Point2f& p : corners)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return true;
}

}  // namespace

MCV_FUZZ_OPENCV_ONE_THREAD()

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzInput in(data, size);
  mcv::BoardSpec board;
  board.cols = in.Int(2, 12);
  board.rows = in.Int(2, 12);
  board.square_mm = in.Real(1, 50);
  const mcv::Detector detector = static_cast<mcv::Detector>(in.Int(0, 2));
  const int w = in.Int(8, 160), h = in.Int(8, 160);
  const bool colour = in.Bool();
  const bool probe_helpers = in.Bool();
  cv::Mat image(h, w, colour ? CV_8UC3 : CV_8UC1);
  const size_t bytes = image.total() * image.elemSize();
  in.Bytes(image.data, bytes);

  try {
    const mcv::Detection d = mcv::DetectBoard(image, board, detector);
    if (FuzzVerbose())
      std::fprintf(stderr, "%dx%d board in %dx%d: %s %s\n", board.cols, board.rows, w, h,
                   d.found ? "found" : "not found", d.note.c_str());
    if (d.found) {
      MCV_FUZZ_CHECK(static_cast<int>(d.corners.size()) == board.CornerCount(),
                     "%zu corners for a %dx%d board", d.corners.size(), board.cols, board.rows);
      MCV_FUZZ_CHECK(Finite(d.corners), "a non-finite corner");
      MCV_FUZZ_CHECK(d.reordered == "" || d.reordered == "reversed" || d.reordered == "mirrored" ||
                         d.reordered == "mirrored+reversed",
                     "reordered \"%s\"", d.reordered.c_str());
      MCV_FUZZ_CHECK(
          std::isfinite(d.orientation_score) && std::abs(d.orientation_score) <= 1 + 1e-9,
          "orientation score %g", d.orientation_score);
    }
  } catch (const std::exception& e) {
    MCV_FUZZ_CHECK(false, "DetectBoard threw: %s", e.what());
  }

  if (!probe_helpers) return 0;
  // Corners anywhere from one image size before to one beyond, and the
  // helpers on them.
  cv::Mat grey = image;
  if (colour) {
    grey.create(h, w, CV_8UC1);
    for (int i = 0; i < w * h; ++i) grey.data[i] = image.data[3 * i + 1];
  }
  std::vector<cv::Point2f> corners(board.CornerCount());
  const cv::Point2f origin{static_cast<float>(in.Real(-w, 2 * w)),
                           static_cast<float>(in.Real(-h, 2 * h))};
  const cv::Point2f du{static_cast<float>(in.Real(-w, w) / board.cols),
                       static_cast<float>(in.Real(-h, h) / board.cols)};
  const cv::Point2f dv{static_cast<float>(in.Real(-w, w) / board.rows),
                       static_cast<float>(in.Real(-h, h) / board.rows)};
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c) {
      const cv::Point2f jitter{static_cast<float>(in.Real(-2, 2)),
                               static_cast<float>(in.Real(-2, 2))};
      corners[r * board.cols + c] = origin + du * float(c) + dv * float(r) + jitter;
    }
  try {
    const double score = mcv::OrientationScore(grey, board, corners);
    MCV_FUZZ_CHECK(std::isnan(score) || std::abs(score) <= 1 + 1e-9, "orientation score %g", score);
    mcv::PatternContinues(grey, board, corners);
    mcv::Handedness(board, corners);
    const std::vector<cv::Point2f> reversed = mcv::ReversedOrder(board, corners);
    const std::vector<cv::Point2f> mirrored = mcv::MirroredOrder(board, corners);
    MCV_FUZZ_CHECK(reversed.size() == corners.size() && mirrored.size() == corners.size(),
                   "a reordering changed the corner count");
    MCV_FUZZ_CHECK(mcv::ReversedOrder(board, reversed) == corners, "reversing twice differs");
    MCV_FUZZ_CHECK(mcv::MirroredOrder(board, mirrored) == corners, "mirroring twice differs");
  } catch (const std::exception& e) {
    MCV_FUZZ_CHECK(false, "a chessboard helper threw: %s", e.what());
  }
  return 0;
}
