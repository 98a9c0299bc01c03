// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "calib/chessboard.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mcv {

std::string BoardSpec::Problem() const {
  std::ostringstream msg;
  if (cols < 3 || rows < 3) {
    msg << "board " << cols << "x" << rows << ": needs at least 3x3 inner corners";
  } else if ((cols + rows) % 2 == 0) {
    msg << "board " << cols << "x" << rows
        << ": one count of inner corners must be odd and the other even (e.g. 9x6), "
           "otherwise the board looks the same turned by 180 degrees and the world "
           "frame is ambiguous";
  } else if (!(square_mm > 0) || !std::isfinite(square_mm)) {
    msg << "square size " << square_mm << " mm: must be a positive number of millimetres";
  }
  return msg.str();
}

std::vector<cv::Point3f> BoardSpec::ObjectPoints() const {
  std::vector<cv::Point3f> points;
  points.reserve(CornerCount());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const cv::Point3d p = CornerPosition(c, r);
      points.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), 0.0f);
    }
  return points;
}

BoardSpec ParseBoardSize(const std::string& text, double square_mm) {
  BoardSpec board;
  board.square_mm = square_mm;
  const size_t x = text.find_first_of("xX");
  size_t used_c = 0, used_r = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    const std::string c = text.substr(0, x), r = text.substr(x + 1);
    board.cols = std::stoi(c, &used_c);
    board.rows = std::stoi(r, &used_r);
    if (used_c != c.size() || used_r != r.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("board size '" + text +
                                "': expected COLSxROWS counting inner corners, e.g. 9x6");
  }
  return board;
}

std::vector<cv::Point2f> ReversedOrder(const BoardSpec&, const std::vector<cv::Point2f>& corners) {
  return std::vector<cv::Point2f>(corners.rbegin(), corners.rend());
}

std::vector<cv::Point2f> MirroredOrder(const BoardSpec& board,
                                       const std::vector<cv::Point2f>& corners) {
  std::vector<cv::Point2f> out(corners.size());
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      out[r * board.cols + c] = corners[r * board.cols + (board.cols - 1 - c)];
  return out;
}

double Handedness(const BoardSpec& board, const std::vector<cv::Point2f>& corners) {
  double sum = 0;
  for (int r = 0; r + 1 < board.rows; ++r)
    for (int c = 0; c + 1 < board.cols; ++c) {
      const cv::Point2f p = corners[r * board.cols + c];
      const cv::Point2f u = corners[r * board.cols + c + 1] - p;
      const cv::Point2f v = corners[(r + 1) * board.cols + c] - p;
      sum += static_cast<double>(u.x) * v.y - static_cast<double>(u.y) * v.x;
    }
  return sum;
}

namespace {

// Mean intensity over the middle of square (a, b), through the homography
// from corner units (c, r) to pixels; NaN when it leaves the image.
double SquareMean(const cv::Mat& grey, const cv::Matx33d& H, int a, int b) {
  double sum = 0;
  int n = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const double c = a + 0.5 + 0.12 * (i - 2), r = b + 0.5 + 0.12 * (j - 2);
      const cv::Vec3d q = H * cv::Vec3d(c, r, 1);
      const double u = q[0] / q[2], v = q[1] / q[2];
      const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= grey.cols || y0 + 1 >= grey.rows)
        return std::numeric_limits<double>::quiet_NaN();
      const double fx = u - x0, fy = v - y0;
      const double g00 = grey.at<uchar>(y0, x0), g01 = grey.at<uchar>(y0, x0 + 1);
      const double g10 = grey.at<uchar>(y0 + 1, x0), g11 = grey.at<uchar>(y0 + 1, x0 + 1);
      sum += (1 - fy) * ((1 - fx) * g00 + fx * g01) + fy * ((1 - fx) * g10 + fx * g11);
      ++n;
    }
  return sum / n;
}

cv::Mat Grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace

namespace {

cv::Matx33d GridHomography(const BoardSpec& board, const std::vector<cv::Point2f>& corners) {
  std::vector<cv::Point2f> grid;
  grid.reserve(corners.size());
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      grid.emplace_back(static_cast<float>(c), static_cast<float>(r));
  const cv::Mat Hm = cv::findHomography(grid, corners, 0);
  return Hm.empty() ? cv::Matx33d::zeros() : cv::Matx33d(Hm);
}

double SampleAt(const cv::Mat& grey, const cv::Matx33d& H, double c, double r) {
  const cv::Vec3d q = H * cv::Vec3d(c, r, 1);
  const double u = q[0] / q[2], v = q[1] / q[2];
  const int x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(v));
  if (x < 1 || y < 1 || x + 1 >= grey.cols || y + 1 >= grey.rows)
    return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) sum += grey.at<uchar>(y + dy, x + dx);
  return sum / 9;
}

}  // namespace

std::string PatternContinues(const cv::Mat& image, const BoardSpec& board,
                             const std::vector<cv::Point2f>& corners) {
  const cv::Mat grey = Grey(image);
  const cv::Matx33d H = GridHomography(board, corners);
  if (H == cv::Matx33d::zeros()) return "";
  // Black and white levels from the inner squares.
  double black = 0, white = 0;
  int nb = 0, nw = 0;
  for (int b = 0; b + 1 < board.rows; ++b)
    for (int a = 0; a + 1 < board.cols; ++a) {
      const double m = SampleAt(grey, H, a + 0.5, b + 0.5);
      if (std::isnan(m)) continue;
      (BoardSpec::SquareIsBlack(a, b) ? black : white) += m;
      (BoardSpec::SquareIsBlack(a, b) ? nb : nw) += 1;
    }
  if (nb == 0 || nw == 0) return "";
  const double mid = 0.5 * (black / nb + white / nw);
  // Just beyond the outer squares (a fifth of a square into the margin),
  // next to each white outer square: white card on a real board edge, a
  // black square when the pattern goes on.
  const double d = 1.2;
  int dark = 0;
  std::string sides;
  for (int side = 0; side < 4; ++side) {
    int side_dark = 0;
    const int n = side < 2 ? board.rows + 1 : board.cols + 1;  // outer squares along the side
    for (int k = 0; k < n; ++k) {
      int a, b;
      double c, r;
      if (side == 0) {
        a = -1;
        b = k - 1;
        c = -d;
        r = b + 0.5;
      } else if (side == 1) {
        a = board.cols - 1;
        b = k - 1;
        c = board.cols - 1 + d;
        r = b + 0.5;
      } else if (side == 2) {
        a = k - 1;
        b = -1;
        c = a + 0.5;
        r = -d;
      } else {
        a = k - 1;
        b = board.rows - 1;
        c = a + 0.5;
        r = board.rows - 1 + d;
      }
      if (BoardSpec::SquareIsBlack(a, b)) continue;
      const double m = SampleAt(grey, H, c, r);
      if (std::isnan(m)) continue;
      if (m < mid) ++side_dark, ++dark;
    }
    if (side_dark >= 2) {
      static const char* kNames[] = {"left", "right", "top", "bottom"};
      sides += sides.empty() ? kNames[side] : std::string(", ") + kNames[side];
    }
  }
  if (sides.empty()) return "";
  return "the chessboard pattern goes on beyond the " + std::to_string(board.cols) + "x" +
         std::to_string(board.rows) + " corners (" + sides +
         " side, in the board's own frame): is --board the board's count of inner corners, "
         "and does the board have a white margin?";
}

double OrientationScore(const cv::Mat& image, const BoardSpec& board,
                        const std::vector<cv::Point2f>& corners) {
  const cv::Mat grey = Grey(image);
  const cv::Matx33d H = GridHomography(board, corners);
  if (H == cv::Matx33d::zeros()) return 0;
  std::vector<double> means;
  std::vector<int> signs;  // +1 white, -1 black
  for (int b = 0; b + 1 < board.rows; ++b)
    for (int a = 0; a + 1 < board.cols; ++a) {
      const double m = SquareMean(grey, H, a, b);
      if (std::isnan(m)) continue;
      means.push_back(m);
      signs.push_back(BoardSpec::SquareIsBlack(a, b) ? -1 : 1);
    }
  if (means.size() < 2) return 0;
  double mean = 0;
  for (double m : means) mean += m;
  mean /= means.size();
  double num = 0, den = 0;
  for (size_t i = 0; i < means.size(); ++i) {
    num += signs[i] * (means[i] - mean);
    den += std::abs(means[i] - mean);
  }
  return den > 0 ? num / den : 0;
}

Detection DetectBoard(const cv::Mat& image, const BoardSpec& board, Detector detector) {
  Detection det;
  if (image.empty()) {
    det.note = "empty image";
    return det;
  }
  const cv::Mat grey = Grey(image);
  std::vector<cv::Point2f> corners;
  const cv::Size pattern = board.PatternSize();

  // Both detectors search at most ~800 px wide: the classic one takes
  // seconds to give up on a full 1280x720 frame (a tenth of that at half
  // size), and the corners are refined at full resolution anyway.
  int scale = 1;
  while (std::max(grey.cols, grey.rows) / scale > 700) scale *= 2;
  cv::Mat small = grey;
  if (scale > 1) cv::resize(grey, small, cv::Size(), 1.0 / scale, 1.0 / scale, cv::INTER_AREA);

  // The quick test for anything chessboard-like first: both detectors take
  // long to give up on a frame without a board. It thresholds at fixed grey
  // levels (black below 20-120, white 70 above that), so an under-exposed
  // view (whites near 100 of 255, as cam1's intr_03.png of the development
  // renders) fails it although both detectors find the board: failing, it
  // looks again at the image stretched to the full grey range.
  auto stretched = [&small] {
    cv::Mat out;
    cv::normalize(small, out, 0, 255, cv::NORM_MINMAX);
    return out;
  };
  if (!cv::checkChessboard(small, pattern) && !cv::checkChessboard(stretched(), pattern)) {
    det.note = "no " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
               " chessboard found";
    return det;
  }
  if (detector != Detector::kSectorBased) {
    const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
    if (cv::findChessboardCorners(small, pattern, corners, flags)) {
      det.found = true;
      det.detector = "classic";
    }
  }
  if (!det.found && detector != Detector::kClassic) {
    corners.clear();
    if (cv::findChessboardCornersSB(small, pattern, corners, cv::CALIB_CB_ACCURACY)) {
      det.found = true;
      det.detector = "sector-based";
    }
  }
  if (det.found && static_cast<int>(corners.size()) == board.CornerCount()) {
    // Back to full-resolution pixels (INTER_AREA: small pixel centre i is at
    // scale * i + (scale - 1) / 2), then sub-pixel refinement there. The
    // window must stay inside the squares next to each corner: a bit over a
    // third of the shortest corner spacing.
    for (cv::Point2f& p : corners)
      p = p * static_cast<float>(scale) + cv::Point2f(0.5f, 0.5f) * static_cast<float>(scale - 1);
    double spacing = 1e9;
    for (int r = 0; r < board.rows; ++r)
      for (int c = 0; c < board.cols; ++c) {
        const cv::Point2f p = corners[r * board.cols + c];
        if (c + 1 < board.cols)
          spacing = std::min(spacing, cv::norm(corners[r * board.cols + c + 1] - p));
        if (r + 1 < board.rows)
          spacing = std::min(spacing, cv::norm(corners[(r + 1) * board.cols + c] - p));
      }
    const int half = std::clamp(static_cast<int>(spacing * 0.35), 2, 11);
    cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  }
  if (!det.found || static_cast<int>(corners.size()) != board.CornerCount()) {
    det.found = false;
    det.note = "no " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
               " chessboard found";
    return det;
  }

  std::string reordered;
  if (Handedness(board, corners) < 0) {
    corners = MirroredOrder(board, corners);
    reordered = "mirrored";
  }
  double score = OrientationScore(grey, board, corners);
  if (score < 0) {
    corners = ReversedOrder(board, corners);
    score = -score;
    reordered = reordered.empty() ? "reversed" : reordered + "+reversed";
  }
  const std::string continues = PatternContinues(grey, board, corners);
  if (!continues.empty()) {
    det.found = false;
    det.note = continues;
    return det;
  }
  det.corners = std::move(corners);
  det.reordered = reordered;
  det.orientation_score = score;
  // A clean board scores close to 1; half of that leaves room for glare and
  // shading while still telling black from white everywhere.
  det.orientation_verified = score > 0.5;
  if (!det.orientation_verified) {
    std::ostringstream msg;
    msg << "square colours do not settle the orientation (score " << score << ")";
    det.note = msg.str();
  }
  return det;
}

}  // namespace mcv
