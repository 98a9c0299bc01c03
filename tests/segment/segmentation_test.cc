// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Unit tests of lib/segment: thresholds with hand-computed answers, grey and
// plane extraction from every pixel format (padded strides, odd widths),
// the border flag, and the segmenter on constructed frames. (The mask
// operations are tested in tests/core/mask_test.cc.)
#include "core/measure.h"
#include "segment/segmentation.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

namespace mcv {
namespace {

std::array<double, 256> Levels(std::initializer_list<std::pair<int, double>> bins) {
  std::array<double, 256> h{};
  for (const auto& [level, count] : bins) h[level] += count;
  return h;
}

// ---- thresholds ----------------------------------------------------------

TEST(IterativeThreshold, TwoLevelsGiveTheMidpointWhateverTheWeights) {
  // Start at the mean (0.9*20 + 0.1*200 = 38): below it only 20, above it
  // only 200, so T = (20 + 200) / 2 = 110, and the next step stays there.
  EXPECT_DOUBLE_EQ(IterativeThreshold(Levels({{20, 900}, {200, 100}})), 110.0);
  EXPECT_DOUBLE_EQ(IterativeThreshold(Levels({{20, 1}, {200, 1000}})), 110.0);
  EXPECT_DOUBLE_EQ(IterativeThreshold(Levels({{0, 5}, {255, 5}})), 127.5);
}

TEST(IterativeThreshold, ThreeLevelsPutTheMeanLevelBelow) {
  // Mean = 100; {0, 100} <= 100 has mean 50, {200} mean 200: T = 125, and
  // with T = 125 the classes do not change.
  EXPECT_DOUBLE_EQ(IterativeThreshold(Levels({{0, 100}, {100, 100}, {200, 100}})), 125.0);
  // Mean = (3*10 + 1*50 + 1*250)/5 = 66; {10, 50} -> 20, {250}: T = 135;
  // {10, 50} still below 135: converged.
  EXPECT_DOUBLE_EQ(IterativeThreshold(Levels({{10, 3}, {50, 1}, {250, 1}})), 135.0);
}

TEST(IterativeThreshold, DegenerateHistograms) {
  EXPECT_DOUBLE_EQ(IterativeThreshold(std::array<double, 256>{}), 0.0);
  EXPECT_DOUBLE_EQ(IterativeThreshold(Levels({{77, 10}})), 77.0);
}

TEST(IterativeThreshold, SeparatesTwoGaussianModes) {
  std::array<double, 256> h{};
  for (int i = 0; i < 256; ++i)
    h[i] = 1000 * std::exp(-0.5 * std::pow((i - 40) / 8.0, 2)) +
           300 * std::exp(-0.5 * std::pow((i - 180) / 8.0, 2));
  const double t = IterativeThreshold(h);
  EXPECT_GT(t, 90);
  EXPECT_LT(t, 130);
  EXPECT_NEAR(t, 110, 2.0);  // equal widths: the midpoint of the means
}

TEST(OtsuThreshold, TwoLevelsGiveTheMiddleOfTheEmptyGap) {
  // Any t in [20, 199] splits {20} from {200} alike: the middle is 109.5.
  EXPECT_DOUBLE_EQ(OtsuThreshold(Levels({{20, 900}, {200, 100}})), 109.5);
}

TEST(OtsuThreshold, ThreeLevelsByHand) {
  // 200 px at 50, 100 at 100, 100 at 200 (weights 1/2, 1/4, 1/4).
  // {50} | {100, 200}: 1/2 * 1/2 * (150 - 50)^2 = 2500.
  // {50, 100} | {200}: 3/4 * 1/4 * (200 - 66.67)^2 = 3333.3: wins, for every
  // t in [100, 199], whose middle is 149.5.
  EXPECT_DOUBLE_EQ(OtsuThreshold(Levels({{50, 200}, {100, 100}, {200, 100}})), 149.5);
}

TEST(OtsuThreshold, AgreesWithOpenCVOnANoisyImage) {
  cv::Mat image(200, 200, CV_8UC1);
  std::mt19937 rng(7);
  std::normal_distribution<double> dark(60, 12), bright(170, 20);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      image.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(c < 120 ? dark(rng) : bright(rng));
  cv::Mat unused;
  const double opencv = cv::threshold(image, unused, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  EXPECT_DOUBLE_EQ(OtsuThreshold(Histogram(image)), opencv);
}

TEST(Histogram, CountsEveryPixelOfAView) {
  cv::Mat big(10, 10, CV_8UC1, cv::Scalar(3));
  big(cv::Rect(2, 2, 4, 3)).setTo(9);
  const auto h = Histogram(big(cv::Rect(1, 1, 6, 5)));  // non-continuous view
  EXPECT_DOUBLE_EQ(h[9], 12);
  EXPECT_DOUBLE_EQ(h[3], 18);
}

TEST(Histogram, AgreesWithOpenCVOnARandomImageOfOddWidth) {
  // Odd width: the tail after the four-way unrolled part is counted too.
  cv::Mat image(37, 1283, CV_8UC1);
  cv::randu(image, 0, 256);
  const auto h = Histogram(image);
  cv::Mat expected;
  const int channels[] = {0}, bins[] = {256};
  const float range[] = {0, 256};
  const float* ranges[] = {range};
  cv::calcHist(&image, 1, channels, cv::Mat(), expected, 1, bins, ranges);
  double total = 0;
  for (int i = 0; i < 256; ++i) {
    EXPECT_DOUBLE_EQ(h[i], expected.at<float>(i)) << "level " << i;
    total += h[i];
  }
  EXPECT_DOUBLE_EQ(total, image.total());
}

TEST(RobustSigma, RecoversTheStdOfGaussianSamplesDespiteOutliers) {
  std::vector<double> h(201, 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 3.0);
  for (int i = 0; i < 100000; ++i) h[std::clamp<int>(std::lround(noise(rng)) + 100, 0, 200)] += 1;
  // 2 % outliers (an object) move the quartiles little: to the 25.5 % and
  // 76.5 % points of the noise, an IQR of 1.381 sigma instead of 1.349.
  h[200] += 2000;
  EXPECT_NEAR(RobustSigmaFromHistogram(h.data(), 201), 3.0, 0.25);
}

// ---- grey and planes from every format -----------------------------------

// A synthetic frame of known RGB content in any format, with padded rows
// (the padding holds junk that must never be read as pixels).
struct TestFrame {
  ImageView view;
  std::vector<uint8_t> storage[3];
  cv::Mat expected_grey;  // what GreyFromImage must return
};

uint8_t R(int x, int y) { return static_cast<uint8_t>(17 + 23 * x + 5 * y); }
uint8_t G(int x, int y) { return static_cast<uint8_t>(200 - 11 * x + 7 * y); }
uint8_t B(int x, int y) { return static_cast<uint8_t>(31 * y + 3 * x + 1); }
uint8_t Y(int x, int y) { return static_cast<uint8_t>(16 + 13 * x + 9 * y); }
uint8_t U(int x, int y) { return static_cast<uint8_t>(100 + 3 * x - 2 * y); }
uint8_t V(int x, int y) { return static_cast<uint8_t>(150 - 4 * x + 5 * y); }

TestFrame MakeFrame(PixelFormat format, int w, int h) {
  constexpr int kPad = 5;
  constexpr uint8_t kJunk = 0xEE;
  TestFrame f;
  f.view.format = format;
  f.view.width = w;
  f.view.height = h;
  f.expected_grey.create(h, w, CV_8UC1);
  auto plane = [&](int i, int row_bytes, int rows) {
    f.view.strides[i] = row_bytes + kPad;
    f.storage[i].assign(static_cast<size_t>(f.view.strides[i]) * rows, kJunk);
    f.view.planes[i] = f.storage[i].data();
    return f.storage[i].data();
  };
  const int cw = (w + 1) / 2, ch = (h + 1) / 2;
  switch (format) {
    case PixelFormat::kGray8: {
      uint8_t* p = plane(0, w, h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          f.expected_grey.at<uint8_t>(y, x) = p[y * f.view.strides[0] + x] = Y(x, y);
      break;
    }
    case PixelFormat::kI420: {
      uint8_t* py = plane(0, w, h);
      uint8_t* pu = plane(1, cw, ch);
      uint8_t* pv = plane(2, cw, ch);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          f.expected_grey.at<uint8_t>(y, x) = py[y * f.view.strides[0] + x] = Y(x, y);
      for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x) {
          pu[y * f.view.strides[1] + x] = U(x, y);
          pv[y * f.view.strides[2] + x] = V(x, y);
        }
      break;
    }
    case PixelFormat::kNV12: {
      uint8_t* py = plane(0, w, h);
      uint8_t* puv = plane(1, 2 * cw, ch);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          f.expected_grey.at<uint8_t>(y, x) = py[y * f.view.strides[0] + x] = Y(x, y);
      for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x) {
          puv[y * f.view.strides[1] + 2 * x] = U(x, y);
          puv[y * f.view.strides[1] + 2 * x + 1] = V(x, y);
        }
      break;
    }
    case PixelFormat::kYUY2: {
      uint8_t* p = plane(0, 4 * cw, h);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          p[y * f.view.strides[0] + 2 * x] = Y(x, y);
          f.expected_grey.at<uint8_t>(y, x) = Y(x, y);
        }
        for (int x = 0; x < cw; ++x) {
          p[y * f.view.strides[0] + 4 * x + 1] = U(x, y);
          p[y * f.view.strides[0] + 4 * x + 3] = V(x, y);
        }
      }
      break;
    }
    default: {
      int n = 4, r = 0, g = 1, b = 2;
      switch (format) {
        case PixelFormat::kRGB: n = 3; break;
        case PixelFormat::kBGR:
          n = 3;
          r = 2;
          b = 0;
          break;
        case PixelFormat::kBGRx:
        case PixelFormat::kBGRA:
          r = 2;
          b = 0;
          break;
        case PixelFormat::kxRGB:
          r = 1;
          g = 2;
          b = 3;
          break;
        case PixelFormat::kxBGR:
          r = 3;
          g = 2;
          b = 1;
          break;
        default: break;
      }
      uint8_t* p = plane(0, n * w, h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          uint8_t* px = p + y * f.view.strides[0] + n * x;
          px[r] = R(x, y);
          px[g] = G(x, y);
          px[b] = B(x, y);
          if (n == 4) px[6 - r - g - b] = 0x55;  // the x / alpha byte
          f.expected_grey.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(
              0.299 * R(x, y) + 0.587 * G(x, y) + 0.114 * B(x, y));
        }
      break;
    }
  }
  return f;
}

const PixelFormat kAllFormats[] = {
    PixelFormat::kGray8, PixelFormat::kRGB,  PixelFormat::kBGR,  PixelFormat::kRGBx,
    PixelFormat::kBGRx,  PixelFormat::kxRGB, PixelFormat::kxBGR, PixelFormat::kRGBA,
    PixelFormat::kBGRA,  PixelFormat::kI420, PixelFormat::kNV12, PixelFormat::kYUY2,
};

class EveryFormat : public ::testing::TestWithParam<PixelFormat> {};

TEST_P(EveryFormat, GreyHonoursStridesAndOddWidths) {
  for (const cv::Size size : {cv::Size(7, 5), cv::Size(8, 6), cv::Size(641, 3), cv::Size(1, 1)}) {
    TestFrame f = MakeFrame(GetParam(), size.width, size.height);
    const cv::Mat grey = GreyFromImage(f.view);
    ASSERT_EQ(grey.type(), CV_8UC1);
    ASSERT_EQ(grey.size(), size) << PixelFormatName(GetParam());
    cv::Mat diff;
    cv::absdiff(grey, f.expected_grey, diff);
    double worst = 0;
    cv::minMaxLoc(diff, nullptr, &worst);
    EXPECT_LE(worst, IsYuv(GetParam()) || GetParam() == PixelFormat::kGray8 ? 0 : 1)
        << PixelFormatName(GetParam()) << " " << size;
  }
}

TEST_P(EveryFormat, NameRoundTrips) {
  PixelFormat parsed = PixelFormat::kGray8;
  ASSERT_TRUE(PixelFormatFromString(PixelFormatName(GetParam()), &parsed));
  EXPECT_EQ(parsed, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Formats, EveryFormat, ::testing::ValuesIn(kAllFormats),
                         [](const auto& info) { return std::string(PixelFormatName(info.param)); });

TEST(PixelFormat, UnknownNamesAreRejected) {
  PixelFormat f = PixelFormat::kBGR;
  EXPECT_FALSE(PixelFormatFromString("BGR16", &f));
  EXPECT_FALSE(PixelFormatFromString("gray8", &f));
  EXPECT_EQ(f, PixelFormat::kBGR);
}

TEST(GreyFromImage, LumaPlanesAreBorrowedNotCopied) {
  for (PixelFormat format : {PixelFormat::kGray8, PixelFormat::kI420, PixelFormat::kNV12}) {
    TestFrame f = MakeFrame(format, 9, 4);
    const cv::Mat grey = GreyFromImage(f.view);
    EXPECT_EQ(grey.data, f.view.planes[0]) << PixelFormatName(format);
    EXPECT_EQ(static_cast<int>(grey.step[0]), f.view.strides[0]);
  }
}

// GreyFromImage's luma of RGB-like frames against cv::transform with the
// BT.601 weight matrix (what it computed before its own loop), on every
// 8-bit colour in every layout: one 4096 x 4096 image holds all 2^24
// colours once (the padding byte varies too).
TEST(GreyFromImage, RgbLumaIsOpenCVsTransformOnEveryColour) {
  struct Layout {
    PixelFormat format;
    int channels, r, g, b;
  };
  const Layout layouts[] = {
      {PixelFormat::kRGB, 3, 0, 1, 2},  {PixelFormat::kBGR, 3, 2, 1, 0},
      {PixelFormat::kRGBx, 4, 0, 1, 2}, {PixelFormat::kBGRx, 4, 2, 1, 0},
      {PixelFormat::kxRGB, 4, 1, 2, 3}, {PixelFormat::kxBGR, 4, 3, 2, 1},
      {PixelFormat::kRGBA, 4, 0, 1, 2}, {PixelFormat::kBGRA, 4, 2, 1, 0},
  };
  for (const Layout& l : layouts) {
    cv::Mat pixels(4096, 4096, CV_8UC(l.channels));
    for (int row = 0; row < 4096; ++row) {
      uint8_t* p = pixels.ptr<uint8_t>(row);
      for (int col = 0; col < 4096; ++col, p += l.channels) {
        const uint32_t colour = static_cast<uint32_t>(row) * 4096 + col;
        p[l.r] = colour & 0xff;
        p[l.g] = (colour >> 8) & 0xff;
        p[l.b] = (colour >> 16) & 0xff;
        if (l.channels == 4) p[6 - l.r - l.g - l.b] = static_cast<uint8_t>(colour * 7);
      }
    }
    cv::Mat m = cv::Mat::zeros(1, l.channels, CV_32F);
    m.at<float>(0, l.r) = 0.299f;
    m.at<float>(0, l.g) = 0.587f;
    m.at<float>(0, l.b) = 0.114f;
    cv::Mat expected;
    cv::transform(pixels, expected, m);
    ImageView view;
    view.format = l.format;
    view.width = pixels.cols;
    view.height = pixels.rows;
    view.planes[0] = pixels.data;
    view.strides[0] = static_cast<int>(pixels.step[0]);
    const cv::Mat grey = GreyFromImage(view);
    ASSERT_EQ(grey.type(), CV_8UC1);
    EXPECT_EQ(cv::countNonZero(grey != expected), 0) << PixelFormatName(l.format);
    // A width that is no multiple of 8, with padded rows: the pixels after
    // the last whole group of eight too.
    view.width = 4093;
    view.height = 64;
    const cv::Mat part = GreyFromImage(view);
    EXPECT_EQ(cv::countNonZero(part != expected(cv::Rect(0, 0, 4093, 64))), 0)
        << PixelFormatName(l.format) << " odd width";
    // Rows too short for a whole step, or just long enough, each in a
    // buffer of its own (no bytes to read beyond the last pixel).
    for (int width = 1; width <= 26; ++width) {
      const cv::Mat narrow = pixels(cv::Rect(0, 5, width, 3)).clone();
      view.width = width;
      view.height = narrow.rows;
      view.planes[0] = narrow.data;
      view.strides[0] = static_cast<int>(narrow.step[0]);
      EXPECT_EQ(cv::countNonZero(GreyFromImage(view) != expected(cv::Rect(0, 5, width, 3))), 0)
          << PixelFormatName(l.format) << " width " << width;
    }
  }
}

TEST(Planes, YuvLayoutsGiveTheSameNormalisedPlanes) {
  const TestFrame i420 = MakeFrame(PixelFormat::kI420, 9, 6);
  const TestFrame nv12 = MakeFrame(PixelFormat::kNV12, 9, 6);
  const Segmenter::Planes a = Segmenter::PlanesFromImage(i420.view);
  const Segmenter::Planes b = Segmenter::PlanesFromImage(nv12.view);
  ASSERT_EQ(a.cb.size(), cv::Size(5, 3));
  EXPECT_EQ(cv::norm(a.y, b.y, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.cb, b.cb, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.cr, b.cr, cv::NORM_INF), 0);
  // Limited range: Y 16 -> 0, chroma 128 -> 0, steps of 255/219 and 255/224.
  EXPECT_FLOAT_EQ(a.y.at<float>(0, 0), 0.0f);               // Y(0,0) = 16
  EXPECT_FLOAT_EQ(a.y.at<float>(0, 1), 13.0f * 255 / 219);  // Y(1,0) = 29
  EXPECT_FLOAT_EQ(a.cb.at<float>(0, 0), (100.0f - 128) * 255 / 224);
  const TestFrame yuy2 = MakeFrame(PixelFormat::kYUY2, 9, 6);
  const Segmenter::Planes c = Segmenter::PlanesFromImage(yuy2.view);
  ASSERT_EQ(c.cb.size(), cv::Size(5, 6));  // 4:2:2: full height
  EXPECT_FLOAT_EQ(c.cr.at<float>(5, 4), (V(4, 5) - 128.0f) * 255 / 224);
}

TEST(Planes, RgbOrderDoesNotMatter) {
  const Segmenter::Planes ref = Segmenter::PlanesFromImage(MakeFrame(PixelFormat::kRGB, 7, 3).view);
  for (PixelFormat format :
       {PixelFormat::kBGR, PixelFormat::kRGBx, PixelFormat::kBGRx, PixelFormat::kxRGB,
        PixelFormat::kxBGR, PixelFormat::kRGBA, PixelFormat::kBGRA}) {
    const Segmenter::Planes p = Segmenter::PlanesFromImage(MakeFrame(format, 7, 3).view);
    EXPECT_LT(cv::norm(p.y, ref.y, cv::NORM_INF), 1e-3) << PixelFormatName(format);
    EXPECT_LT(cv::norm(p.cb, ref.cb, cv::NORM_INF), 1e-3) << PixelFormatName(format);
    EXPECT_LT(cv::norm(p.cr, ref.cr, cv::NORM_INF), 1e-3) << PixelFormatName(format);
  }
  // A neutral pixel has zero chroma; pure red has Cr = 0.5 * 255.
  cv::Mat px(1, 2, CV_8UC3);
  px.at<cv::Vec3b>(0, 0) = {90, 90, 90};
  px.at<cv::Vec3b>(0, 1) = {0, 0, 255};
  const Segmenter::Planes p = Segmenter::PlanesFromImage(ImageView::FromMat(px));
  EXPECT_NEAR(p.cb.at<float>(0, 0), 0, 1e-4);
  EXPECT_NEAR(p.cr.at<float>(0, 0), 0, 1e-4);
  EXPECT_NEAR(p.y.at<float>(0, 1), 0.299 * 255, 1e-3);
  EXPECT_NEAR(p.cr.at<float>(0, 1), 127.5, 1e-3);
}

// ---- the border flag of the results ------------------------------------

TEST(TouchesBorder, OnlyTheOutermostRowsAndColumnsCount) {
  cv::Mat mask = cv::Mat::zeros(30, 40, CV_8UC1);
  mask(cv::Rect(1, 1, 38, 28)).setTo(255);
  EXPECT_FALSE(TouchesBorder(mask));
  for (const cv::Point p :
       {cv::Point(0, 10), cv::Point(39, 10), cv::Point(10, 0), cv::Point(10, 29)}) {
    cv::Mat m = mask.clone();
    m.at<uint8_t>(p) = 255;
    EXPECT_TRUE(TouchesBorder(m)) << p;
  }
  EXPECT_FALSE(TouchesBorder(cv::Mat()));
}

// ---- the segmenter on constructed frames ---------------------------------

// The grey pipeline opens and closes only around the thresholded pixels;
// the mask must be the whole-frame one exactly: blobs at the corners and
// edges (the image border), specks, pinholes, thin gaps, and even and odd
// kernel sizes.
TEST(Segmenter, GreyMorphologyAroundTheSilhouettesEqualsTheWholeFrame) {
  cv::Mat frame(150, 211, CV_8UC1, cv::Scalar(40));
  cv::circle(frame, {100, 75}, 30, cv::Scalar(210), cv::FILLED);
  cv::circle(frame, {100, 75}, 2, cv::Scalar(40), cv::FILLED);                    // pinhole
  cv::rectangle(frame, cv::Rect(0, 0, 25, 18), cv::Scalar(200), cv::FILLED);      // corner
  cv::rectangle(frame, cv::Rect(190, 60, 21, 40), cv::Scalar(220), cv::FILLED);   // right edge
  cv::rectangle(frame, cv::Rect(140, 120, 30, 4), cv::Scalar(205), cv::FILLED);   // thin bar
  cv::rectangle(frame, cv::Rect(140, 126, 30, 24), cv::Scalar(205), cv::FILLED);  // bottom edge
  frame.at<uint8_t>(10, 120) = 230;                                               // specks
  frame.at<uint8_t>(140, 20) = 230;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 6.0);
  for (int r = 0; r < frame.rows; ++r)
    for (int c = 0; c < frame.cols; ++c)
      frame.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(frame.at<uint8_t>(r, c) + noise(rng));
  int compared = 0;
  for (int blur : {0, 5})
    for (int open : {0, 2, 3, 5, 8, 11})
      for (int close : {0, 3, 4, 7, 12}) {
        SegmentParams params;
        params.blur = blur;
        params.open = open;
        params.close = close;
        Segmenter segmenter(params);
        const SegmentResult r = segmenter.Segment(ImageView::FromMat(frame));
        // The whole-frame pipeline, step by step.
        cv::Mat smooth = frame.clone();
        if (blur > 0)
          cv::GaussianBlur(frame, smooth, cv::Size(blur, blur), 0, 0, cv::BORDER_REPLICATE);
        const double t = IterativeThreshold(Histogram(smooth));
        cv::Mat expected;
        cv::threshold(smooth, expected, std::floor(t), 255, cv::THRESH_BINARY);
        OpenClose(&expected, open, close);
        EXPECT_DOUBLE_EQ(r.threshold, t);
        EXPECT_EQ(cv::countNonZero(r.mask != expected), 0)
            << "blur " << blur << " open " << open << " close " << close;
        EXPECT_EQ(r.area, cv::countNonZero(expected));
        EXPECT_EQ(r.touches_border, TouchesBorder(expected));
        ++compared;
      }
  EXPECT_EQ(compared, 60);
}

TEST(Segmenter, PaperPipelineOnATwoLevelFrame) {
  cv::Mat frame(120, 161, CV_8UC1, cv::Scalar(30));
  cv::Mat disc = cv::Mat::zeros(frame.size(), CV_8UC1);
  cv::circle(disc, {80, 60}, 25, cv::Scalar(255), cv::FILLED);
  frame.setTo(200, disc);
  SegmentParams params;
  params.blur = params.open = params.close = 0;
  Segmenter segmenter(params);
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(frame));
  EXPECT_DOUBLE_EQ(r.threshold, 115.0);  // (30 + 200) / 2
  EXPECT_EQ(cv::norm(r.mask, disc, cv::NORM_INF), 0);
  EXPECT_EQ(r.area, cv::countNonZero(disc));
  EXPECT_EQ(r.bbox, cv::Rect(55, 35, 51, 51));
  EXPECT_FALSE(r.touches_border);

  // Dark object on a bright belt: invert.
  params.invert = true;
  segmenter.set_params(params);
  cv::Mat negative = 255 - frame;
  const SegmentResult inv = segmenter.Segment(ImageView::FromMat(negative));
  EXPECT_EQ(cv::norm(inv.mask, disc, cv::NORM_INF), 0);

  // Otsu and fixed pick their own levels; the mask is the same here.
  params.invert = false;
  params.method = ThresholdMethod::kOtsu;
  segmenter.set_params(params);
  EXPECT_DOUBLE_EQ(segmenter.Segment(ImageView::FromMat(frame)).threshold, 114.5);
  params.method = ThresholdMethod::kFixed;
  params.threshold = 199;
  segmenter.set_params(params);
  const SegmentResult fixed = segmenter.Segment(ImageView::FromMat(frame));
  EXPECT_DOUBLE_EQ(fixed.threshold, 199);
  EXPECT_EQ(fixed.area, cv::countNonZero(disc));
  params.threshold = 200;  // foreground is > T
  segmenter.set_params(params);
  EXPECT_EQ(segmenter.Segment(ImageView::FromMat(frame)).area, 0);
}

// A dark neutral belt with render-like noise, an orange ball with a dark
// underside, a pale low-saturation "egg" and a neutral soft shadow.
struct Scene {
  cv::Mat background, frame, truth;
};

Scene MakeScene(uint32_t seed, bool with_objects = true) {
  Scene s;
  const cv::Size size(321, 241);
  s.background.create(size, CV_8UC3);
  s.frame.create(size, CV_8UC3);
  s.truth = cv::Mat::zeros(size, CV_8UC1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.5);
  cv::Mat shade(size, CV_32FC3);  // the clean frame
  cv::Mat belt(size, CV_32FC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const float level = 36.0f + 6.0f * x / size.width;  // uneven lighting
      belt.at<cv::Vec3f>(y, x) = cv::Vec3f(level + 1, level, level);
    }
  belt.copyTo(shade);
  if (with_objects) {
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        cv::Vec3f& p = shade.at<cv::Vec3f>(y, x);
        // Soft neutral shadow right of and below the ball.
        const double ds = std::hypot(x - 100.0, (y - 130.0) * 1.8);
        if (ds < 60) p *= static_cast<float>(0.05 + 0.95 * std::pow(ds / 60.0, 2));
        // Ball: orange, brightness falling to near black at the bottom.
        const double db = std::hypot(x - 80.0, y - 100.0);
        if (db <= 30) {
          const float light = static_cast<float>(0.08 + 0.92 * (1 - (y - 70.0) / 60.0));
          p = cv::Vec3f(25, 90, 170) * light;
          s.truth.at<uint8_t>(y, x) = 255;
        }
        // Egg: pale beige, low saturation, with a darker lower part.
        const double de = std::hypot((x - 230.0) / 35.0, (y - 110.0) / 25.0);
        if (de <= 1) {
          const float light = static_cast<float>(0.25 + 0.75 * (1 - (y - 85.0) / 50.0));
          p = cv::Vec3f(140, 156, 172) * light;
          s.truth.at<uint8_t>(y, x) = 255;
        }
      }
  }
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      for (int c = 0; c < 3; ++c) {
        s.frame.at<cv::Vec3b>(
            y, x)[c] = cv::saturate_cast<uint8_t>(shade.at<cv::Vec3f>(y, x)[c] + noise(rng));
        s.background.at<cv::Vec3b>(
            y, x)[c] = cv::saturate_cast<uint8_t>(belt.at<cv::Vec3f>(y, x)[c] + noise(rng));
      }
  return s;
}

cv::Mat ShadowMask() {
  cv::Mat m = cv::Mat::zeros(241, 321, CV_8UC1);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      if (std::hypot(x - 100.0, (y - 130.0) * 1.8) < 45 && std::hypot(x - 80.0, y - 100.0) > 33)
        m.at<uint8_t>(y, x) = 255;
  return m;
}

TEST(Segmenter, BackgroundDifferenceKeepsObjectsAndDropsTheShadow) {
  const Scene s = MakeScene(11);
  Segmenter segmenter;
  segmenter.SetBackground(s.background);
  ASSERT_TRUE(segmenter.has_background());
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(s.frame));
  EXPECT_GT(MaskIoU(r.mask, s.truth), 0.97);
  cv::Mat in_shadow;
  cv::bitwise_and(r.mask, ShadowMask(), in_shadow);
  EXPECT_LT(cv::countNonZero(in_shadow), 20);
  // The dark bottom rows of the ball (brightness ~10 % of its top) are in.
  EXPECT_EQ(r.mask.at<uint8_t>(127, 80), 255);
  EXPECT_GT(r.noise_sigma, 0.0);
  EXPECT_LT(r.weak_threshold, r.threshold);

  // The paper's plain grey threshold on the same frame is far off.
  Segmenter paper;
  EXPECT_LT(MaskIoU(paper.Segment(ImageView::FromMat(s.frame)).mask, s.truth), 0.9);
}

TEST(Segmenter, WeakPartsConnectedToStrongOnesJoinIsolatedOnesDoNot) {
  // Noise-free belt: the measured noise floors at 0.5 levels, weak level 2.
  cv::Mat background(150, 200, CV_8UC3, cv::Scalar(40, 40, 40));
  cv::Mat frame = background.clone();
  const cv::Rect bright(40, 50, 50, 50), dark(90, 50, 50, 50), lone(160, 10, 20, 20);
  frame(bright).setTo(cv::Scalar(30, 100, 180));  // orange: far above any threshold
  frame(dark).setTo(cv::Scalar(20, 22, 28));      // darker than the belt, faint colour
  frame(lone).setTo(cv::Scalar(20, 22, 28));      // the same, touching nothing strong
  SegmentParams params;
  params.blur = params.open = params.close = 0;
  Segmenter segmenter(params);
  segmenter.SetBackground(background);
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(frame));
  EXPECT_DOUBLE_EQ(r.weak_threshold, 2.0);
  EXPECT_GT(r.threshold, 10.0);
  EXPECT_EQ(cv::countNonZero(r.mask(lone)), 0);  // not connected: noise-like
  EXPECT_EQ(cv::countNonZero(r.mask(bright)), bright.area());
  // The faint part is kept whole, also along its seam with the bright part
  // (only the few seam pixels next to the outline may go).
  EXPECT_GE(cv::countNonZero(r.mask(dark)), dark.area() - 12);
  EXPECT_EQ(cv::countNonZero(r.mask.col(dark.x).rowRange(60, 90)), 30);
  EXPECT_EQ(r.bbox, bright | dark);
}

TEST(Segmenter, ExposureDriftOfTheWholeBeltIsCompensated) {
  const Scene s = MakeScene(15);
  for (const double gain : {0.9, 1.08}) {
    cv::Mat brighter;
    s.frame.convertTo(brighter, CV_8UC3, gain);
    Segmenter segmenter;
    segmenter.SetBackground(s.background);
    const SegmentResult r = segmenter.Segment(ImageView::FromMat(brighter));
    EXPECT_NEAR(r.belt_gain, gain, 0.02);
    EXPECT_GT(MaskIoU(r.mask, s.truth), 0.97) << "gain " << gain;
  }
}

TEST(Segmenter, GreyFramesCountOnlyBrighteningAgainstTheBelt) {
  const Scene s = MakeScene(16);
  cv::Mat grey, grey_background;
  cv::cvtColor(s.frame, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(s.background, grey_background, cv::COLOR_BGR2GRAY);
  Segmenter segmenter;
  segmenter.SetBackground(grey_background);
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(grey));
  cv::Mat in_shadow;
  cv::bitwise_and(r.mask, ShadowMask(), in_shadow);
  EXPECT_EQ(cv::countNonZero(in_shadow), 0);     // a darkening may be a shadow
  EXPECT_EQ(r.mask.at<uint8_t>(110, 230), 255);  // the egg
  EXPECT_EQ(r.mask.at<uint8_t>(80, 80), 255);    // the lit top of the ball
  EXPECT_EQ(r.mask.at<uint8_t>(127, 80), 0);     // its dark underside is lost

  // invert: a dark object on the belt, found by its darkening.
  cv::Mat dark = grey_background.clone();
  cv::Mat disc = cv::Mat::zeros(dark.size(), CV_8UC1);
  cv::circle(disc, {160, 120}, 30, cv::Scalar(255), cv::FILLED);
  dark.setTo(8, disc);
  SegmentParams params;
  params.invert = true;
  segmenter.set_params(params);
  EXPECT_GT(MaskIoU(segmenter.Segment(ImageView::FromMat(dark)).mask, disc), 0.97);
}

TEST(Segmenter, AnEmptyBeltGivesAnEmptyMask) {
  const Scene s = MakeScene(5, /*with_objects=*/false);
  Segmenter segmenter;
  segmenter.SetBackground(s.background);
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(s.frame));
  EXPECT_EQ(r.area, 0);
  EXPECT_TRUE(r.bbox.empty());
  EXPECT_FALSE(r.touches_border);
}

TEST(Segmenter, YuvFramesUseTheirOwnChromaPlanes) {
  const Scene s = MakeScene(12);
  // Odd size: cvtColor needs even, so crop one column/row of a copy.
  cv::Mat frame = s.frame(cv::Rect(0, 0, 320, 240)).clone();
  cv::Mat background = s.background(cv::Rect(0, 0, 320, 240)).clone();
  cv::Mat truth = s.truth(cv::Rect(0, 0, 320, 240));
  cv::Mat i420;
  cv::cvtColor(frame, i420, cv::COLOR_BGR2YUV_I420);  // BT.601 limited range
  ImageView view;
  view.format = PixelFormat::kI420;
  view.width = 320;
  view.height = 240;
  view.planes = {i420.data, i420.data + 320 * 240, i420.data + 320 * 240 + 160 * 120};
  view.strides = {320, 160, 160};
  Segmenter segmenter;
  segmenter.SetBackground(background);
  const SegmentResult r = segmenter.Segment(view);
  EXPECT_GT(MaskIoU(r.mask, truth), 0.96);
  cv::Mat in_shadow;
  cv::bitwise_and(r.mask, ShadowMask()(cv::Rect(0, 0, 320, 240)), in_shadow);
  EXPECT_LT(cv::countNonZero(in_shadow), 30);
}

TEST(Segmenter, LearnsTheBackgroundFromTheFirstFrames) {
  Segmenter segmenter;
  segmenter.LearnBackground(4);
  EXPECT_TRUE(segmenter.learning());
  for (uint32_t i = 0; i < 4; ++i) {
    const Scene empty = MakeScene(100 + i, false);
    const SegmentResult r = segmenter.Segment(ImageView::FromMat(empty.frame));
    EXPECT_EQ(r.area, 0);
    EXPECT_EQ(r.mask.size(), empty.frame.size());
  }
  EXPECT_FALSE(segmenter.learning());
  EXPECT_TRUE(segmenter.has_background());
  const Scene s = MakeScene(13);
  EXPECT_GT(MaskIoU(segmenter.Segment(ImageView::FromMat(s.frame)).mask, s.truth), 0.97);
  // A learned background is in its frames' colour space: BGRx frames share
  // it, grey frames (no chroma) are refused.
  cv::Mat bgrx, grey;
  cv::cvtColor(s.frame, bgrx, cv::COLOR_BGR2BGRA);
  EXPECT_GT(MaskIoU(segmenter.Segment(ImageView::FromMat(bgrx)).mask, s.truth), 0.97);
  cv::cvtColor(s.frame, grey, cv::COLOR_BGR2GRAY);
  EXPECT_THROW(segmenter.Segment(ImageView::FromMat(grey)), std::invalid_argument);
  segmenter.ClearBackground();
  EXPECT_FALSE(segmenter.has_background());
}

TEST(Segmenter, BadBackgroundsAreReported) {
  Segmenter segmenter;
  try {
    segmenter.LoadBackground("/nonexistent/empty_belt.png");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/empty_belt.png"), std::string::npos);
  }
  EXPECT_FALSE(segmenter.has_background());
  segmenter.SetBackground(cv::Mat(10, 10, CV_8UC3, cv::Scalar(40, 40, 40)));
  cv::Mat frame(12, 10, CV_8UC3, cv::Scalar(40, 40, 40));
  EXPECT_THROW(segmenter.Segment(ImageView::FromMat(frame)), std::invalid_argument);
}

TEST(Segmenter, BorderTouchingSilhouettesAreFlagged) {
  Scene s = MakeScene(14, false);
  cv::Mat truth = cv::Mat::zeros(s.frame.size(), CV_8UC1);
  cv::circle(truth, {0, 120}, 30, cv::Scalar(255), cv::FILLED);
  s.frame.setTo(cv::Scalar(40, 140, 200), truth);
  Segmenter segmenter;
  segmenter.SetBackground(s.background);
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(s.frame));
  EXPECT_TRUE(r.touches_border);
  EXPECT_EQ(r.bbox.x, 0);
  EXPECT_GT(MaskIoU(r.mask, truth), 0.95);
}

// Soft edges: an object whose vertical edges lie at x = 60.3 and 140.7 (pixel
// centres at integers), anti-aliased (each boundary pixel mixes object and
// belt by its coverage), on a belt with 1 grey level of noise. The soft
// mask's one-half crossing along each row, interpolated linearly between
// pixel centres, finds both edges to a tenth of a pixel on average (noise
// alone moves it by about sigma / contrast x the ramp width, ~0.02 px here,
// and the mean over 50 rows less); the hard mask can only put them
// half-way between pixel centres (59.5 or 60.5, 140.5). At 128 the soft mask
// is the hard mask.
TEST(Segmenter, SoftEdgesLocateAnAntiAliasedEdgeBetweenPixels) {
  const double left = 60.3, right = 140.7;
  const cv::Vec3d belt(40, 40, 40), object(40, 120, 200);  // BGR
  auto render = [&](bool with_object, int seed) {
    cv::Mat img(120, 200, CV_8UC3);
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0, 1);
    for (int r = 0; r < img.rows; ++r) {
      for (int c = 0; c < img.cols; ++c) {
        double cover = 0;
        if (with_object && r >= 30 && r < 90)
          cover = std::clamp(std::min(c + 0.5, right) - std::max(c - 0.5, left), 0.0, 1.0);
        const cv::Vec3d v = belt * (1 - cover) + object * cover;
        for (int k = 0; k < 3; ++k)
          img.at<cv::Vec3b>(r, c)[k] = cv::saturate_cast<uint8_t>(v[k] + noise(rng));
      }
    }
    return img;
  };
  SegmentParams params;
  params.soft_edges = true;
  Segmenter segmenter(params);
  segmenter.SetBackground(render(false, 1));
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(render(true, 2)));
  params.soft_edges = false;
  segmenter.set_params(params);
  const cv::Mat hard = segmenter.Segment(ImageView::FromMat(render(true, 2))).mask;
  EXPECT_EQ(cv::countNonZero((r.mask >= 128) != (hard != 0)), 0);
  EXPECT_EQ(r.area, cv::countNonZero(hard));
  // Partial values exist (and only near the outline).
  EXPECT_GT(cv::countNonZero((r.mask > 0) & (r.mask < 255)), 100);

  auto crossing = [](const cv::Mat& m, int row, int from, int to) {
    const uint8_t* p = m.ptr<uint8_t>(row);
    for (int c = from; c != to; c += from < to ? 1 : -1) {
      const int n = c + (from < to ? 1 : -1);
      if ((p[c] >= 128) != (p[n] >= 128))
        return c + (n - c) * (128.0 - p[c]) / (static_cast<double>(p[n]) - p[c]);
    }
    return -1.0;
  };
  double soft_left = 0, soft_right = 0, hard_left = 0, hard_right = 0;
  int rows = 0;
  for (int row = 35; row < 85; ++row, ++rows) {
    soft_left += crossing(r.mask, row, 40, 80);
    soft_right += crossing(r.mask, row, 160, 120);
    hard_left += crossing(hard, row, 40, 80);
    hard_right += crossing(hard, row, 160, 120);
  }
  soft_left /= rows, soft_right /= rows, hard_left /= rows, hard_right /= rows;
  std::printf("edges at %.1f and %.1f: soft %.3f %.3f, hard %.3f %.3f\n", left, right, soft_left,
              soft_right, hard_left, hard_right);
  EXPECT_NEAR(soft_left, left, 0.1);
  EXPECT_NEAR(soft_right, right, 0.1);
  EXPECT_GT(std::abs(hard_right - right), 0.15);
}

// A 1280x720 frame whose change is a small part (the constructed scene,
// pasted into a larger belt): the full-resolution work runs only in the
// changed region, with the noise measured on the belt around it, and gives
// the silhouettes of the scene (IoU as for the scene alone) and nothing else.
TEST(Segmenter, ASmallChangeInALargeFrameIsSegmentedInItsRegion) {
  const Scene s = MakeScene(21);
  const cv::Rect at(700, 400, s.frame.cols, s.frame.rows);
  auto paste = [&](const cv::Mat& small, uint32_t seed) {
    cv::Mat big(720, 1280, CV_8UC3);
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.5);
    for (int y = 0; y < big.rows; ++y)
      for (int x = 0; x < big.cols; ++x)
        for (int k = 0; k < 3; ++k)
          big.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uint8_t>(36 + (k == 0) + noise(rng));
    small.copyTo(big(at));
    return big;
  };
  Segmenter segmenter;
  segmenter.SetBackground(paste(s.background, 1));
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(paste(s.frame, 2)));
  cv::Mat truth = cv::Mat::zeros(720, 1280, CV_8UC1);
  s.truth.copyTo(truth(at));
  EXPECT_GT(MaskIoU(r.mask, truth), 0.97);
  EXPECT_TRUE((r.bbox & at) == r.bbox) << "mask outside the pasted scene";
  Segmenter alone;
  alone.SetBackground(s.background);
  EXPECT_GT(MaskIoU(r.mask(at), alone.Segment(ImageView::FromMat(s.frame)).mask), 0.98);
  // The same empty belt: nothing.
  EXPECT_EQ(segmenter.Segment(ImageView::FromMat(paste(s.background, 3))).area, 0);
}

// Sharp edges of the empty scene (here a bright rail across the frame, its
// edges on the change grid's sample rows) are no change: the work stays
// around the object instead of spreading along the rail, and the mask is
// the object's.
TEST(Segmenter, SharpEdgesOfTheEmptySceneDoNotWidenTheWorkRegion) {
  cv::Mat empty(720, 1280, CV_8UC3, cv::Scalar(40, 42, 44));
  empty.rowRange(100, 300).setTo(cv::Scalar(200, 200, 200));
  cv::Mat frame = empty.clone();
  cv::Mat truth = cv::Mat::zeros(720, 1280, CV_8UC1);
  cv::circle(frame, {640, 500}, 60, cv::Scalar(40, 120, 220), cv::FILLED, cv::LINE_8);
  cv::circle(truth, {640, 500}, 60, cv::Scalar(255), cv::FILLED, cv::LINE_8);
  Segmenter segmenter;
  segmenter.SetBackground(empty);
  const SegmentResult r = segmenter.Segment(ImageView::FromMat(frame));
  EXPECT_GT(MaskIoU(r.mask, truth), 0.97);
  ASSERT_FALSE(r.work_region.empty());
  EXPECT_TRUE((r.work_region & cv::Rect(580, 440, 121, 121)) == cv::Rect(580, 440, 121, 121))
      << "the object outside the work region";
  EXPECT_LT(r.work_region.width, 300) << "work region " << r.work_region;
  EXPECT_LT(r.work_region.height, 300) << "work region " << r.work_region;
  // The empty scene itself: nothing, and no work region.
  const SegmentResult none = segmenter.Segment(ImageView::FromMat(empty));
  EXPECT_EQ(none.area, 0);
  EXPECT_TRUE(none.work_region.empty());
}

}  // namespace
}  // namespace mcv
