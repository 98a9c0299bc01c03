// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/view.h"

namespace mcv {

bool InsideSilhouette(const View& view, const cv::Vec3d& x_world) {
  cv::Point2d px;
  if (!view.camera.ImgFromWorld(x_world, &px)) return false;
  const cv::Point pixel = Camera::PixelOf(px);
  if (pixel.x < 0 || pixel.y < 0 || pixel.x >= view.mask.cols || pixel.y >= view.mask.rows)
    return false;
  return view.mask.at<uint8_t>(pixel) != 0;
}

}  // namespace mcv
