// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/mask.h"

#include "core/mask_extent.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace mcv {

bool TouchesBorder(const cv::Mat& mask) {
  if (mask.empty()) return false;
  const int last_row = mask.rows - 1, last_col = mask.cols - 1;
  if (cv::countNonZero(mask.row(0)) || cv::countNonZero(mask.row(last_row))) return true;
  return cv::countNonZero(mask.col(0)) || cv::countNonZero(mask.col(last_col));
}

void OpenClose(cv::Mat* mask, int open_size, int close_size) {
  if (open_size > 1) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(open_size, open_size));
    cv::morphologyEx(*mask, *mask, cv::MORPH_OPEN, k);
  }
  if (close_size > 1) {
    // Closing near the image border must not invent foreground there:
    // dilation pads with background, erosion with foreground (OpenCV's
    // default), which keeps border-touching silhouettes as they are.
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                                cv::Size(close_size, close_size));
    cv::morphologyEx(*mask, *mask, cv::MORPH_CLOSE, k);
  }
}

// The erosion of the opening reads `open` around the foreground, the
// dilations grow it by `open` and `close`, the closing's erosion reads
// `close` around that. Each reach is bounded by the kernel size (more than
// its half-width, for even sizes too), plus one pixel; clipped to the
// image, whose edge the whole-frame passes meet in the same place.
cv::Rect MorphologyRegion(const cv::Rect& box, int open_size, int close_size, cv::Size image) {
  const int pad = std::max(open_size, 0) + 2 * std::max(close_size, 0) + 1;
  cv::Rect region(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad);
  return region & cv::Rect(cv::Point(0, 0), image);
}

void KeepLargestComponent(cv::Mat* mask) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(*mask, labels, stats, centroids, 8, CV_32S);
  if (n <= 2) return;  // background only, or a single component
  int best = 1;
  for (int i = 2; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  cv::compare(labels, best, *mask, cv::CMP_EQ);
}

void FillHoles(cv::Mat* mask) {
  // Flood the background from a one-pixel frame around the image: whatever
  // background it cannot reach is a hole.
  cv::Mat padded;
  cv::copyMakeBorder(*mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::floodFill(padded, cv::Point(0, 0), cv::Scalar(128), nullptr, cv::Scalar(0), cv::Scalar(0), 4);
  const cv::Mat inner = padded(cv::Rect(1, 1, mask->cols, mask->rows));
  cv::Mat reached;
  cv::compare(inner, 128, reached, cv::CMP_EQ);
  cv::bitwise_not(reached, *mask);
}

double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size()) throw std::invalid_argument("MaskIoU: masks differ in size");
  cv::Mat fa = a != 0, fb = b != 0, both, either;
  cv::bitwise_and(fa, fb, both);
  cv::bitwise_or(fa, fb, either);
  const int u = cv::countNonZero(either);
  return u == 0 ? 1.0 : static_cast<double>(cv::countNonZero(both)) / u;
}

bool ClearOfBorder(const cv::Mat& mask, int margin_px) {
  const cv::Rect r = MaskBoundingRect(mask);
  if (r.area() == 0) return false;
  return r.x >= margin_px && r.y >= margin_px && r.x + r.width <= mask.cols - margin_px &&
         r.y + r.height <= mask.rows - margin_px;
}

void ZeroOutside(const cv::Rect& keep, cv::Mat* mask) {
  const int w = mask->cols;
  for (int r = 0; r < mask->rows; ++r) {
    uint8_t* m = mask->ptr<uint8_t>(r);
    if (r < keep.y || r >= keep.y + keep.height) {
      std::memset(m, 0, w);
    } else {
      std::memset(m, 0, keep.x);
      std::memset(m + keep.x + keep.width, 0, w - keep.x - keep.width);
    }
  }
}

}  // namespace mcv
