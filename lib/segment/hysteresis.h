// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Hysteresis on a float evidence image: the kernel of the background
// difference (segmentation.cc). It allocates nothing once its buffers have
// grown to the image size. Public so tests can compare it with a
// straightforward flood.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace mcv {

// Working memory of Hysteresis(), kept by the caller between frames.
struct HysteresisBuffers {
  std::vector<uint8_t> state;  // (w + 2) x (h + 2): 0 off, 1 weak, 2 in the mask
  std::vector<int> stack;
};

// Sets every pixel of `out` from `evidence` (CV_32F):
//   - 255 where the evidence is above `strong`, or is above `weak` and
//     8-connected through pixels above `weak` to such a pixel;
//   - 0 elsewhere.
// "Above" means not at or below: NaN is above.
// `out` is CV_8UC1 of the evidence's size, reallocated only when its size
// or type differ; it may be a view with its own stride.
// Throws std::invalid_argument for evidence that is not CV_32F.
void Hysteresis(const cv::Mat& evidence, float weak, float strong, HysteresisBuffers* buffers,
                cv::Mat* out);

}  // namespace mcv
