// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The one-pass mask scan and the object count on it, against OpenCV's own
// answers on the whole mask: cv::boundingRect, a row-by-row search, and
// cv::connectedComponentsWithStats (8-connected) filtered on the area.
#include "core/mask_extent.h"
#include "core/measure.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <random>
#include <stdexcept>

namespace mcv {
namespace {

// The straightforward extent: every pixel looked at.
void ExpectSameExtent(const cv::Mat& mask, const MaskExtent& e) {
  ASSERT_EQ(e.size, mask.size());
  const cv::Rect r = cv::boundingRect(mask);
  ASSERT_EQ(e.rect, r);
  ASSERT_EQ(e.first.size(), static_cast<size_t>(r.height));
  ASSERT_EQ(e.last.size(), static_cast<size_t>(r.height));
  for (int i = 0; i < r.height; ++i) {
    const uint8_t* row = mask.ptr<uint8_t>(r.y + i);
    int first = -1, last = -1;
    for (int x = 0; x < mask.cols; ++x)
      if (row[x]) {
        if (first < 0) first = x;
        last = x;
      }
    ASSERT_EQ(e.first[i], first) << "row " << r.y + i;
    ASSERT_EQ(e.last[i], last) << "row " << r.y + i;
  }
  EXPECT_EQ(e.TouchesBorder(), TouchesBorder(mask));
}

int CountByOpenCv(const cv::Mat& mask, int min_area) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int objects = 0;
  for (int i = 1; i < n; ++i) objects += stats.at<int>(i, cv::CC_STAT_AREA) >= min_area;
  return objects;
}

// Blobs (filled ellipses), specks, thin diagonal lines (8-connected only
// through corners) and pixels on the border, in a mask of the given size;
// a window of a larger buffer (a frame's stride) when `strided`.
cv::Mat RandomMask(std::mt19937& rng, int rows, int cols, bool strided) {
  cv::Mat buffer(rows + 5, cols + 37, CV_8UC1, cv::Scalar(255));
  cv::Mat mask = strided ? buffer(cv::Rect(19, 2, cols, rows)) : cv::Mat(rows, cols, CV_8UC1);
  mask.setTo(0);
  std::uniform_int_distribution<int> ux(0, cols - 1), uy(0, rows - 1), count(0, 6),
      radius(1, std::max(2, std::min(rows, cols) / 6)), value(1, 255);
  for (int k = count(rng); k > 0; --k)
    cv::ellipse(mask, {ux(rng), uy(rng)}, {radius(rng), radius(rng)}, 37.0 * k, 0, 360,
                cv::Scalar(value(rng)), cv::FILLED, cv::LINE_8);
  for (int k = count(rng) * 4; k > 0; --k) mask.at<uint8_t>(uy(rng), ux(rng)) = 1;
  for (int k = count(rng); k > 0; --k) {
    const cv::Point a(ux(rng), uy(rng));
    for (int s = 0; s < 30; ++s) {
      const cv::Point p = a + cv::Point(s, s % 3 == 0 ? s : -s);
      if (p.inside(cv::Rect(0, 0, cols, rows))) mask.at<uint8_t>(p) = 200;
    }
  }
  if (count(rng) == 0) mask.at<uint8_t>(0, ux(rng)) = 9;
  if (count(rng) == 0) mask.at<uint8_t>(uy(rng), cols - 1) = 9;
  return mask;
}

TEST(MaskExtent, EmptyMasks) {
  const MaskExtent none = ScanMask(cv::Mat());
  EXPECT_TRUE(none.Empty());
  EXPECT_FALSE(none.TouchesBorder());
  const cv::Mat zeros(720, 1280, CV_8UC1, cv::Scalar(0));
  const MaskExtent e = ScanMask(zeros);
  EXPECT_TRUE(e.Empty());
  EXPECT_TRUE(e.first.empty());
  EXPECT_EQ(e.size, zeros.size());
  EXPECT_EQ(CountObjects(zeros, 1), 0);
  EXPECT_EQ(CountObjects(cv::Mat(), 1), 0);
}

TEST(MaskExtent, SinglePixelsEverywhereIncludingTheCorners) {
  // Widths around the scan's 16- and 64-byte steps.
  for (int cols : {1, 15, 16, 17, 63, 64, 65, 130, 1280})
    for (int rows : {1, 3, 720}) {
      for (const cv::Point p : {cv::Point(0, 0), cv::Point(cols - 1, 0), cv::Point(0, rows - 1),
                                cv::Point(cols - 1, rows - 1), cv::Point(cols / 2, rows / 2)}) {
        cv::Mat m(rows, cols, CV_8UC1, cv::Scalar(0));
        m.at<uint8_t>(p) = 1;
        SCOPED_TRACE(testing::Message() << cols << "x" << rows << " at " << p);
        const MaskExtent e = ScanMask(m);
        ExpectSameExtent(m, e);
        EXPECT_EQ(e.rect, cv::Rect(p.x, p.y, 1, 1));
        EXPECT_EQ(CountObjects(m, 1), 1);
        EXPECT_EQ(CountObjects(m, 2), 0);
      }
    }
}

TEST(MaskExtent, RandomMasksMatchTheWholeMaskAnswers) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const int cols = trial < 200 ? std::uniform_int_distribution<int>(1, 300)(rng) : 1280;
    const int rows = trial < 200 ? std::uniform_int_distribution<int>(1, 200)(rng) : 720;
    const cv::Mat mask = RandomMask(rng, rows, cols, trial % 2 == 1);
    SCOPED_TRACE(testing::Message() << "trial " << trial << ", " << cols << "x" << rows);
    MaskExtent e;
    ScanMask(mask, &e);
    ExpectSameExtent(mask, e);
    for (int min_area : {0, 1, 2, 5, 30, 200, 5000})
      EXPECT_EQ(CountObjects(mask, e, min_area), CountByOpenCv(mask, min_area))
          << "min_area " << min_area;
  }
}

TEST(MaskExtent, DiagonalNeighboursAreOneObject) {
  cv::Mat m(8, 8, CV_8UC1, cv::Scalar(0));
  m.at<uint8_t>(2, 2) = m.at<uint8_t>(3, 3) = m.at<uint8_t>(4, 2) = m.at<uint8_t>(5, 1) = 1;
  m.at<uint8_t>(2, 5) = m.at<uint8_t>(1, 6) = 1;  // two columns from (3, 3): apart
  EXPECT_EQ(CountObjects(m, 1), CountByOpenCv(m, 1));
  EXPECT_EQ(CountObjects(m, 1), 2);
  EXPECT_EQ(CountObjects(m, 3), 1);
  // A U whose arms join only at the bottom row: one object, found late.
  cv::Mat u(6, 9, CV_8UC1, cv::Scalar(0));
  u(cv::Rect(1, 0, 1, 6)).setTo(1);
  u(cv::Rect(7, 0, 1, 6)).setTo(1);
  u(cv::Rect(1, 5, 7, 1)).setTo(1);
  EXPECT_EQ(CountObjects(u, 1), 1);
}

TEST(MaskExtent, BadMasksAreNamed) {
  const cv::Mat f(10, 10, CV_32FC1, cv::Scalar(1));
  EXPECT_THROW(ScanMask(f), std::invalid_argument);
  EXPECT_THROW(CountObjects(f, 1), std::invalid_argument);
  const cv::Mat a(10, 10, CV_8UC1, cv::Scalar(1)), b(10, 11, CV_8UC1, cv::Scalar(1));
  EXPECT_THROW(CountObjects(b, ScanMask(a), 1), std::invalid_argument);
}

}  // namespace
}  // namespace mcv
