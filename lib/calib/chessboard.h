// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The calibration chessboard: its geometry in the world frame (README, "Units and frames"),
// detection with sub-pixel refinement, and the orientation check that makes
// every camera agree on which inner corner is the origin.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace mcv {

// A chessboard counted by inner corners: `cols` along a row (the x direction
// of the board frame), `rows` rows. One odd and one even count make the
// 180-degree orientation unambiguous (README, "Units and frames").
struct BoardSpec {
  int cols = 9;
  int rows = 6;
  double square_mm = 25;

  cv::Size PatternSize() const { return {cols, rows}; }
  int CornerCount() const { return cols * rows; }
  // Empty when usable; otherwise what is wrong (sizes, square size).
  std::string Problem() const;
  // Inner corner (c, r) -> (s*c, -s*r, 0): x along the row, rows towards -y,
  // z up out of the printed face. Row-major, c fastest.
  std::vector<cv::Point3f> ObjectPoints() const;
  cv::Point3d CornerPosition(double c, double r) const {
    return {square_mm * c, -square_mm * r, 0.0};
  }
  // True when square (a, b) -- spanning corners c in [a, a+1], r in [b, b+1],
  // a in [-1, cols-1], b in [-1, rows-1] -- is printed black. The square
  // diagonally beyond the first inner corner, (-1, -1), is black.
  static bool SquareIsBlack(int a, int b) { return ((a + b) % 2 + 2) % 2 == 0; }
};

// Parses "COLSxROWS" (e.g. "9x6"); throws std::invalid_argument.
BoardSpec ParseBoardSize(const std::string& text, double square_mm);

enum class Detector {
  kClassic,      // findChessboardCorners + cornerSubPix
  kSectorBased,  // findChessboardCornersSB
  kAuto,         // classic first, sector-based when the classic one fails
};

struct Detection {
  bool found = false;
  std::vector<cv::Point2f> corners;  // row-major as BoardSpec::ObjectPoints
  // How the detector's order was changed to the board's own order:
  // "" (unchanged), "reversed", "mirrored", "mirrored+reversed".
  std::string reordered;
  // True when the square colours decided the 180-degree orientation with a
  // clear margin; false leaves the detector's order (after the handedness
  // fix) and says so in `note`.
  bool orientation_verified = false;
  // Colour score in [-1, 1]: +1 when every inner square is where the board's
  // colouring puts it, after reordering.
  double orientation_score = 0;
  std::string note;      // why not found / why not verified
  std::string detector;  // which detector found it
};

// Detects the inner corners in an 8-bit grey or BGR image, refines them to
// sub-pixel precision and puts them in the board's own order:
//  1. handedness: the board is seen from its printed face, so the order whose
//     row direction and column direction have a positive cross product in
//     image coordinates (y down) is kept (a mirrored order is flipped);
//  2. 180 degrees: with an odd and an even count, rotating the board by 180
//     degrees swaps every square's colour, so the order whose inner square
//     (0, 0) -- and with it the outer square diagonally beyond the first
//     corner -- is black is kept;
//  3. the pattern must end at the outer squares (PatternContinues), so a
//     sub-grid of a bigger board is not taken for the board.
Detection DetectBoard(const cv::Mat& image, const BoardSpec& board,
                      Detector detector = Detector::kAuto);

// The colour score of a corner order (see Detection::orientation_score):
// mean intensities of the inner squares, sampled through the homography of
// the corners, correlated with the board's colouring. Exposed for tests.
double OrientationScore(const cv::Mat& grey, const BoardSpec& board,
                        const std::vector<cv::Point2f>& corners);

// Empty when the pattern ends at the outer squares (white card just beyond
// them); otherwise a message: a bigger board, or a wrong --board, would let
// a detector find a sub-grid and put the origin on the wrong corner. Needs a
// white margin of at least a quarter square, as printed boards have.
std::string PatternContinues(const cv::Mat& grey, const BoardSpec& board,
                             const std::vector<cv::Point2f>& corners);

// Sum of the image cross products of the row and column directions over the
// grid: positive for the order seen from the printed face. Exposed for tests.
double Handedness(const BoardSpec& board, const std::vector<cv::Point2f>& corners);

// Reorders a row-major corner list: rotate by 180 degrees, or mirror along
// the rows (c -> cols-1-c).
std::vector<cv::Point2f> ReversedOrder(const BoardSpec& board,
                                       const std::vector<cv::Point2f>& corners);
std::vector<cv::Point2f> MirroredOrder(const BoardSpec& board,
                                       const std::vector<cv::Point2f>& corners);

}  // namespace mcv
