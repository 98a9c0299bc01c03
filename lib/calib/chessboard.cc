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

double OrientationScore(const cv::Mat& grey, const BoardSpec& board,
                        const std::vector<cv::Point2f>& corners) {
  std::vector<cv::Point2f> grid;
  grid.reserve(corners.size());
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c) grid.emplace_back(static_cast<float>(c), static_cast<float>(r));
  const cv::Mat Hm = cv::findHomography(grid, corners, 0);
  if (Hm.empty()) return 0;
  const cv::Matx33d H(Hm);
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

  if (detector != Detector::kSectorBased) {
    const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
    if (cv::findChessboardCorners(grey, pattern, corners, flags)) {
      // The refinement window must stay inside the squares next to each
      // corner: a bit over a third of the shortest corner spacing.
      double spacing = 1e9;
      for (int r = 0; r < board.rows; ++r)
        for (int c = 0; c < board.cols; ++c) {
          const cv::Point2f p = corners[r * board.cols + c];
          if (c + 1 < board.cols) spacing = std::min(spacing, cv::norm(corners[r * board.cols + c + 1] - p));
          if (r + 1 < board.rows) spacing = std::min(spacing, cv::norm(corners[(r + 1) * board.cols + c] - p));
        }
      const int half = std::clamp(static_cast<int>(spacing * 0.35), 2, 11);
      cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
      det.found = true;
      det.detector = "classic";
    }
  }
  if (!det.found && detector != Detector::kClassic) {
    corners.clear();
    if (cv::findChessboardCornersSB(grey, pattern, corners,
                                    cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
      det.found = true;
      det.detector = "sector-based";
    }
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
