// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The fast paths of lib/segment against straightforward references over many
// random inputs, and the segmenter's caller-provided output mask.
#include "core/cpu.h"
#include "segment/grey_fast.h"
#include "segment/hysteresis.h"
#include "segment/segmentation.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcv {
namespace {

// ---- hysteresis ----------------------------------------------------------

// The plain flood: from every pixel above `strong`, visit 8-neighbours
// above `weak`, with bounds checks, on a freshly allocated mask.
cv::Mat ReferenceHysteresis(const cv::Mat& e, float weak, float strong) {
  cv::Mat out = cv::Mat::zeros(e.size(), CV_8UC1);
  std::vector<cv::Point> stack;
  for (int r = 0; r < e.rows; ++r)
    for (int c = 0; c < e.cols; ++c) {
      if (e.at<float>(r, c) <= strong || out.at<uint8_t>(r, c)) continue;
      out.at<uint8_t>(r, c) = 255;
      stack.push_back({c, r});
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const cv::Point n(p.x + dx, p.y + dy);
            if (n.x < 0 || n.y < 0 || n.x >= e.cols || n.y >= e.rows) continue;
            if (out.at<uint8_t>(n) || e.at<float>(n) <= weak) continue;
            out.at<uint8_t>(n) = 255;
            stack.push_back(n);
          }
      }
    }
  return out;
}

// Evidence with blobs of several levels on noise, touching the borders too.
cv::Mat RandomEvidence(std::mt19937* rng, cv::Size size, int max_radius = 12) {
  cv::Mat e(size, CV_32F);
  std::normal_distribution<float> noise(0.0f, 1.5f);
  for (int r = 0; r < size.height; ++r)
    for (int c = 0; c < size.width; ++c) e.at<float>(r, c) = std::abs(noise(*rng));
  std::uniform_int_distribution<int> count(0, 6);
  const int blobs = count(*rng);
  for (int k = 0; k < blobs; ++k) {
    std::uniform_int_distribution<int> x(-5, size.width + 5), y(-5, size.height + 5),
        rad(1, max_radius);
    std::uniform_real_distribution<float> level(2.0f, 40.0f);
    cv::circle(e, {x(*rng), y(*rng)}, rad(*rng), cv::Scalar(level(*rng)), -1, cv::LINE_8);
  }
  return e;
}

TEST(Hysteresis, EqualsThePlainFloodOnRandomEvidence) {
  std::mt19937 rng(5);
  HysteresisBuffers buffers;  // reused across sizes, as the segmenter does
  cv::Mat out;
  int nonempty = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Every fifth image larger, with blobs wide enough for runs of many
    // sixteen-byte steps.
    const bool large = trial % 5 == 0;
    std::uniform_int_distribution<int> side(1, large ? 330 : 90);
    const cv::Size size(side(rng), side(rng));
    const cv::Mat e = RandomEvidence(&rng, size, large ? 90 : 12);
    std::uniform_real_distribution<float> weak(0.5f, 6.0f), factor(0.5f, 6.0f);
    const float w = weak(rng);
    const float s = trial % 7 == 0 ? w : w * factor(rng);  // strong below weak too
    Hysteresis(e, w, s, &buffers, &out);
    const cv::Mat ref = ReferenceHysteresis(e, w, s);
    ASSERT_EQ(out.size(), ref.size());
    ASSERT_EQ(cv::countNonZero(out != ref), 0)
        << "trial " << trial << ", " << size << ", weak " << w << ", strong " << s;
    nonempty += cv::countNonZero(ref) > 0;
  }
  EXPECT_GT(nonempty, 200);  // the comparisons were not all on empty masks
}

TEST(Hysteresis, WritesIntoAViewWithItsOwnStride) {
  std::mt19937 rng(9);
  const cv::Mat e = RandomEvidence(&rng, {61, 47});
  cv::Mat buffer(47, 80, CV_8UC1, cv::Scalar(7));
  cv::Mat view = buffer.colRange(3, 64);
  const uchar* data = view.data;
  HysteresisBuffers buffers;
  Hysteresis(e, 3.0f, 9.0f, &buffers, &view);
  EXPECT_EQ(view.data, data);
  EXPECT_EQ(cv::countNonZero(view != ReferenceHysteresis(e, 3.0f, 9.0f)), 0);
  EXPECT_EQ(cv::countNonZero(buffer.colRange(0, 3) != 7), 0);
  EXPECT_EQ(cv::countNonZero(buffer.colRange(64, 80) != 7), 0);
}

TEST(Hysteresis, RejectsEvidenceThatIsNotFloat) {
  HysteresisBuffers buffers;
  cv::Mat out;
  EXPECT_THROW(Hysteresis(cv::Mat::zeros(4, 4, CV_8UC1), 1, 2, &buffers, &out),
               std::invalid_argument);
}

// ---- grey path: blur with histogram, threshold --------------------------

// Random grey images: uniform noise, or smooth shapes with noise (the
// rounding of the blur then meets every remainder).
cv::Mat RandomGrey(std::mt19937* rng, cv::Size size, bool smooth) {
  cv::Mat g(size, CV_8UC1);
  std::uniform_int_distribution<int> level(0, 255);
  for (int r = 0; r < size.height; ++r)
    for (int c = 0; c < size.width; ++c) g.at<uint8_t>(r, c) = static_cast<uint8_t>(level(*rng));
  if (smooth) {
    cv::Mat base(size, CV_8UC1, cv::Scalar(level(*rng)));
    cv::circle(base, {size.width / 2, size.height / 2}, std::max(size.width, size.height) / 3,
               cv::Scalar(level(*rng)), -1, cv::LINE_AA);
    cv::addWeighted(base, 0.9, g, 0.1, 0, g);
  }
  return g;
}

class GaussianBlur5 : public ::testing::TestWithParam<bool> {
 protected:
  // false: held to the SSE2 path (core/cpu.h's scalar limit).
  void SetUp() override {
    previous_ = SetCpuPathLimit(GetParam() ? CpuPathLimit() : CpuPath::kScalar);
  }
  void TearDown() override { SetCpuPathLimit(previous_); }
  CpuPath previous_ = CpuPath::kAvx512;
};

// Both instruction paths (AVX2 where the CPU has it, SSE2) against OpenCV.
INSTANTIATE_TEST_SUITE_P(Paths, GaussianBlur5, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "Avx2WhereAvailable" : "Sse2";
                         });

TEST_P(GaussianBlur5, EqualsOpenCVBitForBitWithItsHistogram) {
  std::mt19937 rng(17);
  std::vector<uint16_t> rows;
  cv::Mat smooth;
  std::vector<cv::Size> sizes = {{1, 1},  {1, 7},  {7, 1},   {2, 2},     {3, 4},  {5, 5},
                                 {16, 3}, {17, 6}, {31, 33}, {32, 5},    {33, 5}, {47, 9},
                                 {48, 9}, {63, 4}, {64, 4},  {1280, 720}};
  for (int k = 0; k < 60; ++k) {
    std::uniform_int_distribution<int> side(1, 120);
    sizes.push_back({side(rng), side(rng)});
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    for (bool smooth_input : {false, true}) {
      const cv::Mat g = RandomGrey(&rng, sizes[i], smooth_input);
      cv::Mat ref;
      cv::GaussianBlur(g, ref, cv::Size(5, 5), 0, 0, cv::BORDER_REPLICATE);
      std::array<double, 256> hist;
      GaussianBlur5WithHistogram(g, &smooth, &hist, &rows);
      ASSERT_EQ(smooth.size(), ref.size());
      ASSERT_EQ(cv::countNonZero(smooth != ref), 0) << sizes[i] << (smooth_input ? " smooth" : "");
      ASSERT_EQ(hist, Histogram(ref)) << sizes[i];
    }
  }
  // Flat stretches (a belt, black beyond it) counted as whole runs of
  // sixteen, next to runs cut at every offset and isolated levels: the same
  // histogram as counting pixel by pixel.
  for (int k = 0; k < 40; ++k) {
    std::uniform_int_distribution<int> side(1, 200), level(0, 255);
    const cv::Size size(k == 0 ? 1280 : side(rng), k == 0 ? 720 : side(rng));
    cv::Mat g(size, CV_8UC1, cv::Scalar(level(rng)));
    for (int b = 0; b < k % 7; ++b) {
      const cv::Rect rect(side(rng) % size.width, side(rng) % size.height, side(rng) % 33 + 1,
                          side(rng) % 9 + 1);
      g(rect & cv::Rect({0, 0}, size)).setTo(cv::Scalar(level(rng)));
    }
    if (k % 3 == 1) {
      const cv::Mat noise = RandomGrey(&rng, size, false);
      noise(cv::Rect(0, 0, size.width / 3, size.height))
          .copyTo(g(cv::Rect(0, 0, size.width / 3, size.height)));
    }
    cv::Mat ref;
    cv::GaussianBlur(g, ref, cv::Size(5, 5), 0, 0, cv::BORDER_REPLICATE);
    std::array<double, 256> hist;
    GaussianBlur5WithHistogram(g, &smooth, &hist, &rows);
    ASSERT_EQ(cv::countNonZero(smooth != ref), 0) << size << " flat " << k;
    ASSERT_EQ(hist, Histogram(ref)) << size << " flat " << k;
  }
  // A header onto a padded plane (its own stride), as the segmenter borrows
  // a frame's luma: no parent image, so OpenCV replicates its edge too
  // (a submatrix would let OpenCV read the pixels beyond it).
  cv::Mat big = RandomGrey(&rng, {200, 90}, true);
  const cv::Mat view(80, 150, CV_8UC1, big.ptr<uint8_t>(2) + 3, big.step[0]);
  cv::Mat ref;
  cv::GaussianBlur(view, ref, cv::Size(5, 5), 0, 0, cv::BORDER_REPLICATE);
  std::array<double, 256> hist;
  GaussianBlur5WithHistogram(view, &smooth, &hist, &rows);
  EXPECT_EQ(cv::countNonZero(smooth != ref), 0);
  EXPECT_THROW(GaussianBlur5WithHistogram(cv::Mat(4, 4, CV_8UC3), &smooth, &hist, &rows),
               std::invalid_argument);
}

// Level counts pixel by pixel: the oracle for the blur's own histogram.
std::array<double, 256> CountEachPixel(const cv::Mat& grey) {
  std::array<double, 256> hist{};
  for (int r = 0; r < grey.rows; ++r)
    for (int c = 0; c < grey.cols; ++c) hist[grey.at<uint8_t>(r, c)] += 1;
  return hist;
}

// The histogram counts runs of pixels whose levels lie within eight of one
// another in a moving window, and the rest one by one. Images that move the
// window often, pin it at either end of the level range, keep it for more
// than 255 vectors in a row, or break it every few pixels: the same counts
// as pixel by pixel.
TEST_P(GaussianBlur5, HistogramOfNarrowAndWideSpreadsIsExact) {
  std::mt19937 rng(23);
  std::vector<uint16_t> rows;
  cv::Mat smooth;
  auto check = [&](const cv::Mat& g, const std::string& what) {
    cv::Mat ref;
    cv::GaussianBlur(g, ref, cv::Size(5, 5), 0, 0, cv::BORDER_REPLICATE);
    std::array<double, 256> hist;
    GaussianBlur5WithHistogram(g, &smooth, &hist, &rows);
    ASSERT_EQ(cv::countNonZero(smooth != ref), 0) << what;
    ASSERT_EQ(hist, CountEachPixel(ref)) << what;
  };
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int level : {0, 1, 3, 4, 100, 251, 252, 254, 255}) {
    for (double sigma : {0.0, 1.5, 4.0, 12.0}) {
      for (cv::Size size : {cv::Size(1280, 24), cv::Size(9000, 6), cv::Size(97, 13)}) {
        cv::Mat g(size, CV_8UC1);
        for (int r = 0; r < size.height; ++r)
          for (int c = 0; c < size.width; ++c)
            g.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(level + sigma * unit(rng));
        check(g, "level " + std::to_string(level) + " sigma " + std::to_string(sigma) + " " +
                     std::to_string(size.width));
      }
    }
  }
  // Ramps along the row (the window moves every few vectors, or cannot
  // hold one), and steps between far levels every 8 .. 40 pixels.
  for (double slope : {0.01, 0.1, 0.25, 0.5, 1.0, 3.0}) {
    cv::Mat g(16, 1280, CV_8UC1);
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c)
        g.at<uint8_t>(
            r, c) = cv::saturate_cast<uint8_t>(std::fmod(slope * c + r, 300.0) + 0.7 * unit(rng));
    check(g, "ramp " + std::to_string(slope));
  }
  for (int period : {8, 13, 32, 40}) {
    cv::Mat g(12, 1280, CV_8UC1);
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c)
        g.at<uint8_t>(r, c) = static_cast<uint8_t>((c / period) % 2 ? 40 + (c + r) % 3
                                                                    : 200 + (c * 7 + r) % 5);
    check(g, "steps " + std::to_string(period));
  }
}

TEST(ThresholdInto, EqualsOpenCVAtEveryLevelIntoAStridedView) {
  std::mt19937 rng(23);
  const cv::Mat g = RandomGrey(&rng, {37, 19}, false);
  cv::Mat buffer(19, 50, CV_8UC1, cv::Scalar(3));
  cv::Mat out = buffer.colRange(4, 41);
  for (int level = -3; level <= 258; ++level)
    for (bool invert : {false, true}) {
      cv::Mat ref;
      cv::threshold(g, ref, level, 255, invert ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
      ThresholdInto(g, level, invert, &out);
      ASSERT_EQ(cv::countNonZero(out != ref), 0) << "level " << level << " invert " << invert;
    }
  EXPECT_EQ(cv::countNonZero(buffer.colRange(0, 4) != 3), 0);
  EXPECT_EQ(cv::countNonZero(buffer.colRange(41, 50) != 3), 0);
}

// ---- Segment(frame, mask_out) --------------------------------------------

// A grey belt with noise and a coloured disc, and the belt alone.
struct Pair {
  cv::Mat frame, background;
};

Pair MakePair(cv::Size size, cv::Point centre, int radius, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.2);
  Pair p{cv::Mat(size, CV_8UC3), cv::Mat(size, CV_8UC3)};
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const bool in = std::hypot(x - centre.x, y - centre.y) < radius;
      const cv::Vec3d belt(38, 36, 35), object(60, 120, 190);
      for (int k = 0; k < 3; ++k) {
        p.background.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uint8_t>(belt[k] + noise(rng));
        p.frame.at<cv::Vec3b>(
            y, x)[k] = cv::saturate_cast<uint8_t>((in ? object[k] : belt[k]) + noise(rng));
      }
    }
  return p;
}

// Segments through both entry points (a fresh segmenter each, so both see
// the same history) and compares masks and statistics; the output lies in a
// wider buffer whose padding must stay untouched.
void ExpectSameThroughBothEntryPoints(const SegmentParams& params, const Pair& p, bool background,
                                      PixelFormat format) {
  cv::Mat image = p.frame;
  if (format == PixelFormat::kBGRx) cv::cvtColor(p.frame, image, cv::COLOR_BGR2BGRA);
  if (format == PixelFormat::kGray8) cv::cvtColor(p.frame, image, cv::COLOR_BGR2GRAY);
  const ImageView view = ImageView::FromMat(image);
  Segmenter a(params), b(params);
  if (background) {
    a.SetBackground(p.background);
    b.SetBackground(p.background);
  }
  // Padding all round, set to foreground: a filter that read beyond the
  // output's edge would see it.
  cv::Mat buffer(image.rows + 6, image.cols + 37, CV_8UC1, cv::Scalar(255));
  cv::Mat out = buffer(cv::Rect(5, 3, image.cols, image.rows));
  for (int frame = 0; frame < 2; ++frame) {  // the second reuses the working images
    const SegmentResult ra = a.Segment(view);
    buffer.setTo(255);
    const SegmentResult rb = b.Segment(view, &out);
    EXPECT_EQ(rb.mask.data, out.data) << "result.mask is not a header onto mask_out";
    EXPECT_EQ(rb.mask.step[0], buffer.step[0]);
    EXPECT_EQ(cv::countNonZero(ra.mask != out), 0);
    cv::Mat outside = buffer.clone();
    outside(cv::Rect(5, 3, image.cols, image.rows)).setTo(255);
    EXPECT_EQ(cv::countNonZero(outside != 255), 0) << "pixels around mask_out were written";
    EXPECT_EQ(ra.area, rb.area);
    EXPECT_EQ(ra.bbox, rb.bbox);
    EXPECT_EQ(ra.touches_border, rb.touches_border);
    EXPECT_EQ(ra.threshold, rb.threshold);
    EXPECT_EQ(ra.noise_sigma, rb.noise_sigma);
  }
}

TEST(SegmentInto, SameMaskAsSegmentWithAStrideWiderThanTheFrame) {
  // A small change in a large frame (the region path), a change over most of
  // it (the whole-frame path), the grey threshold, and an empty belt.
  const Pair small = MakePair({640, 360}, {400, 200}, 40, 1);
  const Pair large = MakePair({201, 151}, {100, 75}, 70, 2);
  const Pair empty{small.background, small.background};
  // Silhouettes cut by the image edge: the filters meet the edge there.
  const Pair corner = MakePair({640, 360}, {10, 350}, 60, 4);
  const Pair cut = MakePair({201, 151}, {0, 75}, 90, 5);
  for (PixelFormat format : {PixelFormat::kBGR, PixelFormat::kBGRx, PixelFormat::kGray8}) {
    SCOPED_TRACE(PixelFormatName(format));
    SegmentParams params;
    ExpectSameThroughBothEntryPoints(params, small, true, format);
    ExpectSameThroughBothEntryPoints(params, large, true, format);
    ExpectSameThroughBothEntryPoints(params, empty, true, format);
    ExpectSameThroughBothEntryPoints(params, small, false, format);
    ExpectSameThroughBothEntryPoints(params, corner, true, format);
    ExpectSameThroughBothEntryPoints(params, cut, true, format);
    ExpectSameThroughBothEntryPoints(params, cut, false, format);
    params.soft_edges = true;
    params.keep_largest = params.fill_holes = true;
    ExpectSameThroughBothEntryPoints(params, small, true, format);
    ExpectSameThroughBothEntryPoints(params, large, true, format);
    ExpectSameThroughBothEntryPoints(params, large, false, format);
    ExpectSameThroughBothEntryPoints(params, cut, true, format);
    ExpectSameThroughBothEntryPoints(params, cut, false, format);
  }
  // While learning the background: empty masks through both.
  Segmenter learner;
  learner.LearnBackground(1);
  cv::Mat out(small.frame.rows, small.frame.cols, CV_8UC1, cv::Scalar(5));
  const SegmentResult r = learner.Segment(ImageView::FromMat(small.frame), &out);
  EXPECT_EQ(cv::countNonZero(out), 0);
  EXPECT_EQ(r.area, 0);
}

TEST(SegmentInto, ABadOutputIsReported) {
  const Pair p = MakePair({64, 48}, {30, 20}, 10, 3);
  const ImageView view = ImageView::FromMat(p.frame);
  Segmenter s;
  cv::Mat wrong_size(47, 64, CV_8UC1), wrong_type(48, 64, CV_16UC1);
  EXPECT_THROW(s.Segment(view, nullptr), std::invalid_argument);
  EXPECT_THROW(s.Segment(view, &wrong_size), std::invalid_argument);
  EXPECT_THROW(s.Segment(view, &wrong_type), std::invalid_argument);
  try {
    s.Segment(view, &wrong_size);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("64x47"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mcv
