// Single-threaded kernels of the grey-threshold path (segmentation.cc):
// they stay on the calling thread (OpenCV's parallel loops would hand the
// work to worker threads that then spin), and fuse the histogram into the
// blur's output pass. Public so tests compare them with OpenCV.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace mcv {

// cv::GaussianBlur(grey, smooth, {5, 5}, 0, 0, cv::BORDER_REPLICATE) on a
// CV_8UC1 image, bit for bit: with sigma 0 the 5-tap kernel is
// (1 4 6 4 1) / 16 each way, exact in OpenCV's 8-bit fixed point, so the
// result is (sum of w_ij p_ij + 128) >> 8 with the outer-product weights.
// Also returns the 256-bin histogram of `smooth` (as mcv::Histogram would).
// `rows` is working memory kept by the caller. `smooth` is reallocated
// only when its size or type differ.
// Tests: false keeps GaussianBlur5WithHistogram on its SSE2 path; true (the
// default) lets it take AVX2 where the CPU has it. Same results either way.
void UseGreyFastAvx2(bool enabled);

void GaussianBlur5WithHistogram(const cv::Mat& grey, cv::Mat* smooth,
                                std::array<double, 256>* histogram,
                                std::vector<uint16_t>* rows);

// cv::threshold(src, out, level, 255, THRESH_BINARY or, with `invert`,
// THRESH_BINARY_INV) on CV_8UC1, for an integer level: 255 where
// src > level (<= level inverted), else 0. `out` may be a view with its own
// stride; it is reallocated only when its size or type differ.
void ThresholdInto(const cv::Mat& src, int level, bool invert, cv::Mat* out);

}  // namespace mcv
