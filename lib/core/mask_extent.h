// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Where a silhouette mask's pixels are, from one pass over it: its bounding
// rectangle and each row's first and last non-zero column. What the per-set
// work needs of a 1280x720 mask (is it empty, does it touch the border,
// where is its outline) lies in that rectangle, usually a few per cent of
// the frame, so everything after the pass works on the rectangle alone.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace mcv {

struct MaskExtent {
  cv::Rect rect;  // bounding rectangle of the non-zero pixels; empty if none
  cv::Size size;  // the mask's size
  // Per row of rect (row rect.y + i at index i): the first and last non-zero
  // column, absolute; -1 and -1 for a row of rect without any.
  std::vector<int> first, last;

  bool Empty() const { return rect.area() == 0; }
  // True when a non-zero pixel lies on the outermost rows or columns
  // (the same as TouchesBorder, core/mask.h).
  bool TouchesBorder() const {
    return !Empty() && (rect.x == 0 || rect.y == 0 || rect.x + rect.width == size.width ||
                        rect.y + rect.height == size.height);
  }
};

// Scans `mask` (CV_8UC1, any stride; non-zero = inside) once, reusing
// out's buffers. Throws std::invalid_argument when the mask is not 8-bit
// single-channel; an empty cv::Mat gives an empty extent.
void ScanMask(const cv::Mat& mask, MaskExtent* out);
MaskExtent ScanMask(const cv::Mat& mask);

// The bounding rectangle of `mask`'s non-zero pixels (CV_8UC1, any stride;
// empty when there are none), as ScanMask finds it but without the per-row
// lists. Use it instead of cv::boundingRect on a mask: OpenCV 4.6 scans a
// row's bytes before its first 4-byte boundary only up to their first
// non-zero one, so a pixel after it there is lost (e.g. x = 1 of a row
// whose x = 0 is set too, on an odd-width mask or a view into a padded
// buffer). Throws std::invalid_argument when the mask is not 8-bit
// single-channel.
cv::Rect MaskBoundingRect(const cv::Mat& mask);

// The number of 8-connected components of `mask`'s non-zero pixels that
// have at least min_area_px pixels: the same count as
// cv::connectedComponentsWithStats(mask, ..., 8) filtered on CC_STAT_AREA,
// computed on the mask's bounding rectangle by joining each row's runs of
// non-zero pixels to the runs they touch in the row above, on the calling
// thread (no parallel_for_). Throws std::invalid_argument like ScanMask.
int CountObjects(const cv::Mat& mask, int min_area_px);
// The same from an extent already taken of that mask.
int CountObjects(const cv::Mat& mask, const MaskExtent& extent, int min_area_px);

}  // namespace mcv
