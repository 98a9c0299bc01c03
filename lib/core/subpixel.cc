// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/subpixel.h"

#include "core/mask_extent.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace mcv {

Camera FinerGridCamera(const Camera& camera, int factor) {
  if (factor < 1)
    throw std::invalid_argument("FinerGridCamera: factor must be at least 1, got " +
                                std::to_string(factor));
  Camera fine = camera;
  const double f = factor, shift = 0.5 * (f - 1.0);
  fine.width = camera.width * factor;
  fine.height = camera.height * factor;
  // Rows 0 and 1 of K map normalised coordinates to pixels; u' = f u + shift
  // scales them and adds the shift times row 2 (which is (0, 0, 1)).
  for (int c = 0; c < 3; ++c) {
    fine.K(0, c) = f * camera.K(0, c) + shift * camera.K(2, c);
    fine.K(1, c) = f * camera.K(1, c) + shift * camera.K(2, c);
  }
  return fine;
}

View SubpixelView(const View& soft_view, int factor) {
  const Camera& camera = soft_view.camera;
  const cv::Mat& soft = soft_view.mask;
  if (factor < 1 || factor > 16)
    throw std::invalid_argument("SubpixelView: factor must be 1..16, got " +
                                std::to_string(factor));
  if (soft.type() != CV_8UC1)
    throw std::invalid_argument("SubpixelView: the soft mask must be CV_8UC1 (coverage 0..255)");
  if (soft.cols != camera.width || soft.rows != camera.height)
    throw std::invalid_argument("SubpixelView: the mask is " + std::to_string(soft.cols) + "x" +
                                std::to_string(soft.rows) + " but the camera's image is " +
                                std::to_string(camera.width) + "x" + std::to_string(camera.height));
  View fine;
  fine.camera = FinerGridCamera(camera, factor);
  // Where the soft mask is zero, so is every interpolation that involves
  // no other pixel: only the bounding rectangle of its non-zero pixels
  // (one ScanMask pass), widened by one pixel of zeros, needs interpolating;
  // and at factor 1, only that rectangle needs thresholding.
  fine.mask = cv::Mat::zeros(fine.camera.height, fine.camera.width, CV_8UC1);
  cv::Rect roi = ScanMask(soft).rect;
  if (roi.empty()) return fine;
  if (factor == 1) {
    cv::Mat inside = fine.mask(roi);
    cv::threshold(soft(roi), inside, 127, 255, cv::THRESH_BINARY);
    return fine;
  }
  roi -= cv::Point(1, 1);
  roi += cv::Size(2, 2);
  roi &= cv::Rect(0, 0, soft.cols, soft.rows);
  // cv::resize with INTER_LINEAR samples the source at
  // ((x' + 0.5) / f - 0.5, (y' + 0.5) / f - 0.5) for destination pixel
  // (x', y'): the fine pixel centres above, replicating beyond the edge
  // (zeros inside the image, the outermost pixels at its border). The
  // rectangle starts at a whole pixel, f fine pixels per pixel, so its
  // fine pixels sample the same points as the full image's would. Float
  // keeps the one-half level exact (8-bit resizing rounds weights to 1/2048).
  cv::Mat soft_f, fine_f;
  soft(roi).convertTo(soft_f, CV_32F);
  cv::resize(soft_f, fine_f, cv::Size(roi.width * factor, roi.height * factor), 0, 0,
             cv::INTER_LINEAR);
  // Inside where the coverage is at least 128: above the float just below it.
  cv::threshold(fine_f, fine_f, std::nextafter(128.0f, 0.0f), 255, cv::THRESH_BINARY);
  fine_f.convertTo(
      fine.mask(cv::Rect(roi.x * factor, roi.y * factor, roi.width * factor, roi.height * factor)),
      CV_8U);
  return fine;
}

}  // namespace mcv
