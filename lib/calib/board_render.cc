// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "calib/board_render.h"

#include <opencv2/core/utility.hpp>

#include <cmath>
#include <random>

namespace mcv {

namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Matx33d RotX(double deg) {
  const double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
cv::Matx33d RotY(double deg) {
  const double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}
cv::Matx33d RotZ(double deg) {
  const double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}

// Card extent in the board frame: x in [x0, x1], y in [y0, y1].
struct Card {
  double x0, x1, y0, y1;
};

Card CardOf(const BoardSpec& board, double margin) {
  const double s = board.square_mm;
  return {-s - margin, s * board.cols + margin, -s * board.rows - margin, s + margin};
}

}  // namespace

cv::Mat RenderBoard(const Camera& camera, const BoardSpec& board, const BoardPose& pose,
                    const BoardRenderOptions& options) {
  const int w = camera.width, h = camera.height;
  const int n = std::max(1, options.supersample);
  const double s = board.square_mm;
  const Card card = CardOf(board, options.margin_mm);
  // Board plane in the world: normal = R * e_z, through t.
  const cv::Vec3d normal = pose.R * cv::Vec3d(0, 0, 1);
  const double plane_d = normal.dot(pose.t);
  const cv::Matx33d board_from_world = pose.R.t();
  const cv::Vec3d up(0, 0, 1);
  // What one ray sees: the board's printed face, its white back, the belt,
  // or nothing.
  auto sample = [&](const cv::Point2d& px) -> double {
    const Ray ray = camera.WorldRayFromImg(px);
    double value = options.far;
    double board_s = std::numeric_limits<double>::infinity();
    cv::Vec3d hit;
    if (IntersectPlane(ray, normal, plane_d, &hit)) {
      const cv::Vec3d q = board_from_world * (hit - pose.t);
      if (q[0] >= card.x0 && q[0] <= card.x1 && q[1] >= card.y0 && q[1] <= card.y1) {
        board_s = cv::norm(hit - ray.origin);
        const double cu = q[0] / s, rv = -q[1] / s;
        const int a = static_cast<int>(std::floor(cu)), b = static_cast<int>(std::floor(rv));
        const bool in_squares = a >= -1 && a <= board.cols - 1 && b >= -1 && b <= board.rows - 1;
        const bool front = normal.dot(ray.direction) < 0;
        value = (front && in_squares && BoardSpec::SquareIsBlack(a, b)) ? options.black
                                                                        : options.white;
      }
    }
    cv::Vec3d belt_hit;
    // The board lying on the belt is on top of it (same plane).
    if (options.draw_belt && IntersectPlane(ray, up, 0.0, &belt_hit) &&
        cv::norm(belt_hit - ray.origin) < board_s - 1e-3)
      value = options.belt;
    return value;
  };

  // Rays through the pixel corners first: a pixel whose four corners, and
  // whose neighbours' corners, all see the same thing lies inside one
  // region (the smallest feature, a square, spans many pixels), so only the
  // pixels near an edge need the n x n supersampling. Same image as
  // supersampling everything, several times faster.
  cv::Mat corner_value(h + 1, w + 1, CV_64F);
  cv::parallel_for_(cv::Range(0, h + 1), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      double* row = corner_value.ptr<double>(y);
      for (int x = 0; x <= w; ++x) row[x] = sample({x - 0.5, y - 0.5});
    }
  });
  cv::Mat mixed(h, w, CV_8U);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double v = corner_value.at<double>(y, x);
      mixed.at<uchar>(y, x) = (corner_value.at<double>(y, x + 1) != v ||
                               corner_value.at<double>(y + 1, x) != v ||
                               corner_value.at<double>(y + 1, x + 1) != v)
                                  ? 1
                                  : 0;
    }
  cv::Mat near_edge(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mixed.at<uchar>(y, x)) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if (yy >= 0 && xx >= 0 && yy < h && xx < w) near_edge.at<uchar>(yy, xx) = 1;
        }
    }

  cv::Mat grey(h, w, CV_64F);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      double* out = grey.ptr<double>(y);
      for (int x = 0; x < w; ++x) {
        if (!near_edge.at<uchar>(y, x)) {
          out[x] = corner_value.at<double>(y, x);
          continue;
        }
        double sum = 0;
        // Sub-sample centres spread evenly over the pixel's square
        // [col - 0.5, col + 0.5] x [row - 0.5, row + 0.5].
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i)
            sum += sample({x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n});
        out[x] = sum / (n * n);
      }
    }
  });

  if (options.noise_sigma > 0) {
    std::mt19937_64 rng(options.seed);
    std::normal_distribution<double> noise(0.0, options.noise_sigma);
    for (int y = 0; y < h; ++y) {
      double* row = grey.ptr<double>(y);
      for (int x = 0; x < w; ++x) row[x] += noise(rng);
    }
  }
  cv::Mat grey8, bgr;
  grey.convertTo(grey8, CV_8U);  // rounds and saturates
  cv::Mat channels[] = {grey8, grey8, grey8};
  cv::merge(channels, 3, bgr);
  return bgr;
}

BoardPose BoardPoseInFrontOf(const Camera& camera, const BoardSpec& board, double x_offset_mm,
                             double y_offset_mm, double depth_mm, double tilt_x_deg,
                             double tilt_y_deg, double roll_deg) {
  // Facing the camera: board x -> camera x, board y -> camera -y (up in the
  // image), board z (printed face) -> camera -z (towards the camera).
  const cv::Matx33d facing(1, 0, 0, 0, -1, 0, 0, 0, -1);
  const cv::Matx33d cam_from_board = RotX(tilt_x_deg) * RotY(tilt_y_deg) * RotZ(roll_deg) * facing;
  const cv::Vec3d centre_board(board.square_mm * (board.cols - 1) / 2.0,
                               -board.square_mm * (board.rows - 1) / 2.0, 0);
  const cv::Vec3d centre_cam(x_offset_mm, y_offset_mm, depth_mm);
  const cv::Vec3d t_cam = centre_cam - cam_from_board * centre_board;
  // X_world = R^T (X_cam - t)
  BoardPose pose;
  pose.R = camera.R.t() * cam_from_board;
  pose.t = camera.R.t() * (t_cam - camera.t);
  return pose;
}

bool BoardFullyVisible(const Camera& camera, const BoardSpec& board, const BoardPose& pose,
                       double border_px) {
  // The pattern's outline, sampled densely so that lens distortion cannot
  // bend an edge out of the image between two samples.
  std::vector<cv::Vec3d> points;
  const int steps = 50;
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const double c = -1 + f * (board.cols + 1), r = -1 + f * (board.rows + 1);
    const cv::Point3d p[] = {board.CornerPosition(c, -1), board.CornerPosition(c, board.rows),
                             board.CornerPosition(-1, r), board.CornerPosition(board.cols, r)};
    for (const cv::Point3d& q : p) points.emplace_back(q.x, q.y, q.z);
  }
  for (const cv::Vec3d& p : points) {
    cv::Point2d px;
    if (!camera.ImgFromWorld(pose.R * p + pose.t, &px)) return false;
    if (px.x < border_px || px.y < border_px || px.x > camera.width - 1 - border_px ||
        px.y > camera.height - 1 - border_px)
      return false;
  }
  return true;
}

}  // namespace mcv
