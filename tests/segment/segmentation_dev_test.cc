// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Silhouettes of the realistic dev renders (shared/data/dev) against their
// exact masks: intersection over union >= 0.97 on every view of both scenes,
// from BGR frames and from I420 frames (chroma from the U/V planes).
// Prints one line per view; skipped when MCV_DEV_DATA is not set.
#include "segment/segmentation.h"
#include "devdata.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <algorithm>
#include <string>

namespace mcv {
namespace {

constexpr const char* kScenes[] = {"s01_ball_a", "s04_egg_a"};
constexpr const char* kCameras[] = {"cam0_top", "cam1_east", "cam2_north", "cam3_west",
                                    "cam4_south"};
constexpr double kMinIoU = 0.97;

struct View {
  cv::Mat rgb, truth;
  std::string background;
};

bool LoadView(const std::string& scene, const std::string& camera, View* view) {
  const std::string root = devdata::DirFromEnv();
  view->rgb = cv::imread(root + "/static/" + scene + "/rgb_" + camera + ".png", cv::IMREAD_COLOR);
  view->truth = cv::imread(root + "/static/" + scene + "/mask_" + camera + ".png",
                           cv::IMREAD_GRAYSCALE);
  view->background = root + "/background/" + camera + ".png";
  return !view->rgb.empty() && !view->truth.empty();
}

class DevRenders : public ::testing::Test {
 protected:
  void SetUp() override {
    if (devdata::DirFromEnv().empty())
      GTEST_SKIP() << "MCV_DEV_DATA is not set: no dev renders to check";
    View probe;
    if (!LoadView(kScenes[0], kCameras[0], &probe))
      GTEST_SKIP() << "dev renders not found under MCV_DEV_DATA=" << devdata::DirFromEnv();
  }
};

TEST_F(DevRenders, EveryViewFromBgrFramesReachesTheIoU) {
  for (const char* scene : kScenes) {
    for (const char* camera : kCameras) {
      View v;
      ASSERT_TRUE(LoadView(scene, camera, &v)) << scene << " " << camera;
      Segmenter segmenter;
      segmenter.LoadBackground(v.background);
      const SegmentResult r = segmenter.Segment(ImageView::FromMat(v.rgb));
      const double iou = MaskIoU(r.mask, v.truth);
      std::printf("BGR  %-10s %-10s IoU %.4f  area %6d (true %6d)  threshold %.1f weak %.2f\n",
                  scene, camera, iou, r.area, cv::countNonZero(v.truth), r.threshold,
                  r.weak_threshold);
      EXPECT_GE(iou, kMinIoU) << scene << " " << camera;
      EXPECT_FALSE(r.touches_border) << scene << " " << camera;
    }
  }
}

TEST_F(DevRenders, EveryViewFromI420FramesReachesTheIoU) {
  for (const char* scene : kScenes) {
    for (const char* camera : kCameras) {
      View v;
      ASSERT_TRUE(LoadView(scene, camera, &v)) << scene << " " << camera;
      const int w = v.rgb.cols, h = v.rgb.rows;
      cv::Mat i420;
      cv::cvtColor(v.rgb, i420, cv::COLOR_BGR2YUV_I420);  // BT.601, limited range
      ImageView view;
      view.format = PixelFormat::kI420;
      view.width = w;
      view.height = h;
      view.planes = {i420.data, i420.data + w * h, i420.data + w * h + (w / 2) * (h / 2)};
      view.strides = {w, w / 2, w / 2};
      Segmenter segmenter;
      segmenter.LoadBackground(v.background);  // an RGB image, converted to the frames' YUV
      const SegmentResult r = segmenter.Segment(view);
      const double iou = MaskIoU(r.mask, v.truth);
      std::printf("I420 %-10s %-10s IoU %.4f  area %6d (true %6d)\n", scene, camera, iou, r.area,
                  cv::countNonZero(v.truth));
      EXPECT_GE(iou, kMinIoU) << scene << " " << camera;
    }
  }
}

// GRAY8 frames have no chroma: only a brightening counts, so shadows never
// enter the mask (precision stays high) but dark undersides are lost (the
// IoU is printed, not required).
TEST_F(DevRenders, GreyFramesNeverTakeShadowsForTheObject) {
  for (const char* scene : kScenes) {
    for (const char* camera : kCameras) {
      View v;
      ASSERT_TRUE(LoadView(scene, camera, &v)) << scene << " " << camera;
      cv::Mat grey;
      cv::cvtColor(v.rgb, grey, cv::COLOR_BGR2GRAY);
      Segmenter segmenter;
      segmenter.LoadBackground(v.background);
      const SegmentResult r = segmenter.Segment(ImageView::FromMat(grey));
      cv::Mat inside;
      cv::bitwise_and(r.mask, v.truth, inside);
      const double precision = static_cast<double>(cv::countNonZero(inside)) / std::max(1, r.area);
      std::printf("GRAY8 %-10s %-10s IoU %.4f  precision %.4f\n", scene, camera,
                  MaskIoU(r.mask, v.truth), precision);
      EXPECT_GE(precision, 0.99) << scene << " " << camera;
      EXPECT_GT(r.area, cv::countNonZero(v.truth) / 2) << scene << " " << camera;
    }
  }
}

// The paper's single global threshold puts the belt into the side views:
// documents why the background difference exists (and guards the claim).
TEST_F(DevRenders, PaperGlobalThresholdFailsOnSideViews) {
  View v;
  ASSERT_TRUE(LoadView("s01_ball_a", "cam1_east", &v));
  Segmenter paper;
  const SegmentResult r = paper.Segment(ImageView::FromMat(v.rgb));
  EXPECT_LT(MaskIoU(r.mask, v.truth), 0.5);
  EXPECT_GT(r.area, 5 * cv::countNonZero(v.truth));
}

}  // namespace
}  // namespace mcv
