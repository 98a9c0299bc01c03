// The fast paths of lib/segment against straightforward references over many
// random inputs, and the segmenter's caller-provided output mask.
#include "segment/hysteresis.h"
#include "segment/segmentation.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <random>
#include <stdexcept>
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
cv::Mat RandomEvidence(std::mt19937* rng, cv::Size size) {
  cv::Mat e(size, CV_32F);
  std::normal_distribution<float> noise(0.0f, 1.5f);
  for (int r = 0; r < size.height; ++r)
    for (int c = 0; c < size.width; ++c) e.at<float>(r, c) = std::abs(noise(*rng));
  std::uniform_int_distribution<int> count(0, 6);
  const int blobs = count(*rng);
  for (int k = 0; k < blobs; ++k) {
    std::uniform_int_distribution<int> x(-5, size.width + 5), y(-5, size.height + 5), rad(1, 12);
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
    std::uniform_int_distribution<int> side(1, 90);
    const cv::Size size(side(rng), side(rng));
    const cv::Mat e = RandomEvidence(&rng, size);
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
        p.frame.at<cv::Vec3b>(y, x)[k] =
            cv::saturate_cast<uint8_t>((in ? object[k] : belt[k]) + noise(rng));
      }
    }
  return p;
}

// Segments through both entry points (a fresh segmenter each, so both see
// the same history) and compares masks and statistics; the output lies in a
// wider buffer whose padding must stay untouched.
void ExpectSameThroughBothEntryPoints(const SegmentParams& params, const Pair& p,
                                      bool background, PixelFormat format) {
  cv::Mat image = p.frame;
  if (format == PixelFormat::kBGRx) cv::cvtColor(p.frame, image, cv::COLOR_BGR2BGRA);
  if (format == PixelFormat::kGray8) cv::cvtColor(p.frame, image, cv::COLOR_BGR2GRAY);
  const ImageView view = ImageView::FromMat(image);
  Segmenter a(params), b(params);
  if (background) {
    a.SetBackground(p.background);
    b.SetBackground(p.background);
  }
  cv::Mat buffer(image.rows, image.cols + 37, CV_8UC1, cv::Scalar(99));
  cv::Mat out = buffer(cv::Rect(5, 0, image.cols, image.rows));
  for (int frame = 0; frame < 2; ++frame) {  // the second reuses the working images
    const SegmentResult ra = a.Segment(view);
    buffer.setTo(99);
    const SegmentResult rb = b.Segment(view, &out);
    EXPECT_EQ(rb.mask.data, out.data) << "result.mask is not a header onto mask_out";
    EXPECT_EQ(rb.mask.step[0], buffer.step[0]);
    EXPECT_EQ(cv::countNonZero(ra.mask != out), 0);
    EXPECT_EQ(cv::countNonZero(buffer.colRange(0, 5) != 99), 0);
    EXPECT_EQ(cv::countNonZero(buffer.colRange(5 + image.cols, buffer.cols) != 99), 0);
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
  for (PixelFormat format : {PixelFormat::kBGR, PixelFormat::kBGRx, PixelFormat::kGray8}) {
    SCOPED_TRACE(PixelFormatName(format));
    SegmentParams params;
    ExpectSameThroughBothEntryPoints(params, small, true, format);
    ExpectSameThroughBothEntryPoints(params, large, true, format);
    ExpectSameThroughBothEntryPoints(params, empty, true, format);
    ExpectSameThroughBothEntryPoints(params, small, false, format);
    params.soft_edges = true;
    params.keep_largest = params.fill_holes = true;
    ExpectSameThroughBothEntryPoints(params, small, true, format);
    ExpectSameThroughBothEntryPoints(params, large, true, format);
    ExpectSameThroughBothEntryPoints(params, large, false, format);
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
