// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Operations on binary silhouette masks: CV_8UC1 images, 0 = belt,
// non-zero (255) = object. Pure functions of the mask's pixels, shared by
// the segmenter (lib/segment) and the per-set work on its masks.
// (Where a mask's pixels are, found once for several questions:
// core/mask_extent.h.)
#pragma once

#include <opencv2/core.hpp>

namespace mcv {

// Opening then closing with elliptical kernels of the given sizes in px
// (0 or 1 = off), in place. The closing does not invent object at the
// image border: a silhouette that touches it stays as it is there.
void OpenClose(cv::Mat* mask, int open_size, int close_size);

// The part of a mask whose foreground lies in `box` that OpenClose(open_size,
// close_size) can read or change: `box` grown on every side by
// open_size + 2 close_size + 1 px, clipped to an image of size `image`.
// Opening and closing that region alone (a view into the mask) gives the
// same mask as opening and closing the whole of it.
cv::Rect MorphologyRegion(const cv::Rect& box, int open_size, int close_size, cv::Size image);

// Keeps only the largest 8-connected component (the first of equal ones),
// in place; a mask with at most one component is left as it is.
void KeepLargestComponent(cv::Mat* mask);

// Fills background regions that do not reach the image border (4-connected
// through background), in place; the result is 0 or 255.
void FillHoles(cv::Mat* mask);

// Intersection over union of two masks of the same size (non-zero =
// foreground); 1 when both are empty. Throws std::invalid_argument when
// their sizes differ.
double MaskIoU(const cv::Mat& a, const cv::Mat& b);

// True when any non-zero pixel lies on the outermost rows or columns (the
// object is cut by the frame); false for an empty mask.
bool TouchesBorder(const cv::Mat& mask);

// True when the mask has foreground and all of it keeps at least
// `margin_px` px from every image border (margin 0: any non-empty mask).
bool ClearOfBorder(const cv::Mat& mask, int margin_px);

// Sets every pixel of `mask` outside `keep` to 0 and leaves those inside
// as they are; `keep` must lie inside the mask.
void ZeroOutside(const cv::Rect& keep, cv::Mat* mask);

}  // namespace mcv
