// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Unit tests of the mask operations (core/mask.h), each on a small mask
// drawn by hand with its answer worked out by hand.
#include "core/mask.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace mcv {
namespace {

TEST(OpenClose, OpeningRemovesSpecksClosingFillsPinholes) {
  cv::Mat mask = cv::Mat::zeros(60, 60, CV_8UC1);
  mask(cv::Rect(10, 10, 30, 30)).setTo(255);
  mask.at<uint8_t>(25, 25) = 0;             // pinhole in the object
  mask(cv::Rect(50, 50, 2, 2)).setTo(255);  // speck on the belt
  OpenClose(&mask, 5, 5);
  EXPECT_EQ(mask.at<uint8_t>(25, 25), 255);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(48, 48, 6, 6))), 0);
  EXPECT_EQ(mask.at<uint8_t>(20, 20), 255);
  // Off means off.
  cv::Mat same = cv::Mat::zeros(20, 20, CV_8UC1);
  same.at<uint8_t>(5, 5) = 255;
  OpenClose(&same, 0, 0);
  EXPECT_EQ(cv::countNonZero(same), 1);
}

TEST(KeepLargestComponent, KeepsOnlyTheBiggestBlob) {
  cv::Mat mask = cv::Mat::zeros(50, 50, CV_8UC1);
  mask(cv::Rect(2, 2, 10, 10)).setTo(255);    // 100 px
  mask(cv::Rect(20, 20, 20, 15)).setTo(255);  // 300 px
  mask(cv::Rect(45, 2, 3, 3)).setTo(255);     // 9 px
  KeepLargestComponent(&mask);
  EXPECT_EQ(cv::countNonZero(mask), 300);
  EXPECT_EQ(mask.at<uint8_t>(25, 25), 255);
  EXPECT_EQ(mask.at<uint8_t>(5, 5), 0);
}

TEST(FillHoles, FillsEnclosedBackgroundOnly) {
  cv::Mat mask = cv::Mat::zeros(40, 40, CV_8UC1);
  cv::rectangle(mask, cv::Rect(5, 5, 20, 20), cv::Scalar(255), 2);  // ring: 16x16 hole
  // A notch open to the image border is not a hole.
  mask(cv::Rect(30, 0, 10, 10)).setTo(255);
  mask(cv::Rect(33, 0, 3, 6)).setTo(0);
  const int before = cv::countNonZero(mask);
  FillHoles(&mask);
  EXPECT_EQ(cv::countNonZero(mask), before + 16 * 16);
  EXPECT_EQ(mask.at<uint8_t>(15, 15), 255);
  EXPECT_EQ(mask.at<uint8_t>(2, 34), 0);
}

TEST(MaskIoU, ByHand) {
  cv::Mat a = cv::Mat::zeros(10, 10, CV_8UC1), b = a.clone();
  a(cv::Rect(0, 0, 4, 5)).setTo(255);  // 20
  b(cv::Rect(2, 0, 4, 5)).setTo(1);    // 20, overlap 10
  EXPECT_DOUBLE_EQ(MaskIoU(a, b), 10.0 / 30.0);
  EXPECT_DOUBLE_EQ(MaskIoU(cv::Mat::zeros(3, 3, CV_8UC1), cv::Mat::zeros(3, 3, CV_8UC1)), 1.0);
}

TEST(MaskIoU, MasksOfDifferentSizesAreRejected) {
  EXPECT_THROW(MaskIoU(cv::Mat::zeros(3, 3, CV_8UC1), cv::Mat::zeros(3, 4, CV_8UC1)),
               std::invalid_argument);
}

TEST(MorphologyRegion, GrowsTheBoxByWhatTheFourPassesReachClippedToTheImage) {
  // open 3 + 2 x close 5 + 1 = 14 px on every side.
  EXPECT_EQ(MorphologyRegion({30, 40, 5, 6}, 3, 5, {100, 100}), cv::Rect(16, 26, 33, 34));
  EXPECT_EQ(MorphologyRegion({10, 10, 5, 5}, 3, 5, {100, 100}), cv::Rect(0, 0, 29, 29));
  EXPECT_EQ(MorphologyRegion({90, 2, 5, 5}, 3, 5, {100, 100}), cv::Rect(76, 0, 24, 21));
  // Both off: one pixel.
  EXPECT_EQ(MorphologyRegion({30, 40, 5, 6}, 0, 0, {100, 100}), cv::Rect(29, 39, 7, 8));
}

TEST(MorphologyRegion, OpeningAndClosingItAloneGivesTheWholeMask) {
  cv::Mat mask = cv::Mat::zeros(60, 80, CV_8UC1);
  cv::circle(mask, {20, 25}, 9, cv::Scalar(255), cv::FILLED);
  mask.at<uint8_t>(25, 20) = 0;             // a pinhole
  mask(cv::Rect(31, 20, 2, 2)).setTo(255);  // a speck close by
  cv::Mat whole = mask.clone();
  OpenClose(&whole, 5, 7);
  cv::Mat roi = mask(MorphologyRegion({11, 16, 22, 19}, 5, 7, mask.size()));
  OpenClose(&roi, 5, 7);
  EXPECT_EQ(cv::countNonZero(mask != whole), 0);
}

TEST(ClearOfBorder, TheForegroundMustKeepTheMarginOnEverySide) {
  cv::Mat mask = cv::Mat::zeros(20, 30, CV_8UC1);
  EXPECT_FALSE(ClearOfBorder(mask, 0));     // nothing in view
  mask(cv::Rect(4, 4, 22, 12)).setTo(255);  // 4 px from every side
  EXPECT_TRUE(ClearOfBorder(mask, 0));
  EXPECT_TRUE(ClearOfBorder(mask, 4));
  EXPECT_FALSE(ClearOfBorder(mask, 5));
  mask.at<uint8_t>(10, 27) = 255;  // 2 px from the right side
  EXPECT_TRUE(ClearOfBorder(mask, 2));
  EXPECT_FALSE(ClearOfBorder(mask, 3));
}

TEST(ZeroOutside, ClearsAllButTheRectangle) {
  cv::Mat mask(6, 7, CV_8UC1, cv::Scalar(255));
  ZeroOutside(cv::Rect(2, 1, 3, 4), &mask);
  EXPECT_EQ(cv::countNonZero(mask), 12);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(2, 1, 3, 4))), 12);
  // At the image's edges, and an empty rectangle.
  cv::Mat edge(4, 5, CV_8UC1, cv::Scalar(7));
  ZeroOutside(cv::Rect(0, 0, 5, 2), &edge);
  EXPECT_EQ(cv::countNonZero(edge(cv::Rect(0, 0, 5, 2)) == 7), 10);
  EXPECT_EQ(cv::countNonZero(edge), 10);
  ZeroOutside(cv::Rect(0, 0, 0, 0), &edge);
  EXPECT_EQ(cv::countNonZero(edge), 0);
}

}  // namespace
}  // namespace mcv
