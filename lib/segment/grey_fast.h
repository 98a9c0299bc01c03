// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Single-threaded kernels of the grey-threshold path (segmentation.cc):
// they stay on the calling thread (OpenCV's parallel loops would hand the
// work to worker threads that then spin), and fuse the histogram into the
// blur's output pass. Public so tests compare them with OpenCV.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace mcv {

// cv::GaussianBlur(grey, smooth, {5, 5}, 0, 0, cv::BORDER_REPLICATE) on a
// CV_8UC1 image, bit for bit: with sigma 0 the 5-tap kernel is
// (1 4 6 4 1) / 16 each way, exact in OpenCV's 8-bit fixed point, so the
// result is (sum of w_ij p_ij + 128) >> 8 with the outer-product weights.
// Also returns the 256-bin histogram of `smooth` (as mcv::Histogram would).
// `rows` is working memory kept by the caller. `smooth` is reallocated
// only when its size or type differ. AVX2 where core/cpu.h allows it, else
// SSE2: the same results either way.
void GaussianBlur5WithHistogram(const cv::Mat& grey, cv::Mat* smooth,
                                std::array<double, 256>* histogram, std::vector<uint16_t>* rows);

// 256-bin level counts in eight interleaved tables, so that a run of equal
// levels (the belt) does not wait on one counter's previous increment, and
// read eight levels per load. Integer counts are exact (up to 2^32 per
// table, far beyond any frame).
struct LevelCounts {
  std::array<std::array<uint32_t, 256>, 8> t{};

  // Counts the n levels v[0 .. n-1].
  void Add(const uint8_t* v, int n) {
    int k = 0;
    for (; k + 8 <= n; k += 8) {
      uint64_t w;
      std::memcpy(&w, v + k, 8);
      ++t[0][w & 0xff];
      ++t[1][(w >> 8) & 0xff];
      ++t[2][(w >> 16) & 0xff];
      ++t[3][(w >> 24) & 0xff];
      ++t[4][(w >> 32) & 0xff];
      ++t[5][(w >> 40) & 0xff];
      ++t[6][(w >> 48) & 0xff];
      ++t[7][w >> 56];
    }
    for (; k < n; ++k) ++t[0][v[k]];
  }
  // The tables summed, as a histogram.
  std::array<double, 256> Histogram() const {
    std::array<double, 256> hist{};
    for (int i = 0; i < 256; ++i) {
      uint64_t sum = 0;
      for (const auto& table : t) sum += table[i];
      hist[i] = static_cast<double>(sum);
    }
    return hist;
  }
};

// cv::threshold(src, out, level, 255, THRESH_BINARY or, with `invert`,
// THRESH_BINARY_INV) on CV_8UC1, for an integer level: 255 where
// src > level (<= level inverted), else 0. `out` may be a view with its own
// stride; it is reallocated only when its size or type differ.
void ThresholdInto(const cv::Mat& src, int level, bool invert, cv::Mat* out);

}  // namespace mcv
