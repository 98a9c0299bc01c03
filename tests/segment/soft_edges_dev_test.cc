// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Soft edges and sub-pixel views on the realistic dev renders
// (shared/data/dev): the visual hull through the segmenter's masks, with
// the true cameras, against ground_truth.json's dense visual hull (voxel
// carving of the true pixel-centre masks, z >= 0) and the exact volume, for
// hard masks and for soft-edge masks read through SubpixelView. Prints one
// line per scene; skipped when MCV_DEV_DATA is not set.
#include "core/bounds.h"
#include "core/estimator.h"
#include "core/subpixel.h"
#include "segment/segmentation.h"
#include "devdata.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace mcv {
namespace {

constexpr int kFactor = 4;

Box Union(const Box& a, const Box& b) {
  return Box{std::min(a.x_l, b.x_l), std::max(a.x_u, b.x_u), std::min(a.y_l, b.y_l),
             std::max(a.y_u, b.y_u), std::min(a.z_l, b.z_l), std::max(a.z_u, b.z_u)};
}

TEST(SoftEdgesDev, SubpixelSoftMasksAgainstTheDenseHull) {
  const std::string root = devdata::DirFromEnv();
  if (root.empty()) GTEST_SKIP() << "MCV_DEV_DATA is not set";
  if (cv::imread(root + "/background/cam0_top.png").empty())
    GTEST_SKIP() << "dev renders not found under MCV_DEV_DATA=" << root;
  const std::vector<devdata::DevCamera> cams = devdata::LoadNamedCameras(root + "/gt_cameras.yml");
  ASSERT_EQ(cams.size(), 5u);
  for (const char* scene : {"s01_ball_a", "s04_egg_a"}) {
    const devdata::DevScene truth = devdata::FindScene(root, scene);
    ASSERT_GT(truth.hull_mm3, 0) << scene;
    std::vector<View> exact, hard, soft;
    for (int i = 0; i < 5; ++i) {
      const std::string cam = cams[i].FileName();
      const cv::Mat rgb = cv::imread(root + "/static/" + scene + "/rgb_" + cam + ".png");
      const cv::Mat mask = cv::imread(root + "/static/" + scene + "/mask_" + cam + ".png",
                                      cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(rgb.empty());
      ASSERT_FALSE(mask.empty());
      Segmenter segmenter;
      segmenter.LoadBackground(root + "/background/" + cam + ".png");
      exact.push_back(View{cams[i].camera, mask});
      hard.push_back(View{cams[i].camera, segmenter.Segment(ImageView::FromMat(rgb)).mask});
      SegmentParams params;
      params.soft_edges = true;
      segmenter.set_params(params);
      const cv::Mat soft_mask = segmenter.Segment(ImageView::FromMat(rgb)).mask;
      // The soft mask at 128 is the hard mask.
      EXPECT_EQ(cv::countNonZero((soft_mask >= 128) != (hard.back().mask != 0)), 0) << cam;
      soft.push_back(SubpixelView(View{cams[i].camera, soft_mask}, kFactor));
    }
    // One box holding every hull, so the three are counted on the same points.
    const Box box = Union(Union(TightBox(exact), TightBox(hard)), TightBox(soft));
    EstimatorParams params;
    params.points = 1 << 21;
    params.seed = 4;
    const VolumeEstimate v_exact = EstimateVolume(exact, box, params);
    const VolumeEstimate v_hard = EstimateVolume(hard, box, params);
    const VolumeEstimate v_soft = EstimateVolume(soft, box, params);
    auto rel = [&](const VolumeEstimate& v) { return 100 * (v.volume_mm3 / truth.hull_mm3 - 1); };
    std::printf(
        "%s: dense hull %.0f mm^3 (exact %.0f); true masks %+.3f %%, hard masks %+.3f %%, "
        "soft masks x%d %+.3f %% (SE %.3f %%); vs exact: hard %+.2f %%, soft %+.2f %%\n",
        scene, truth.hull_mm3, truth.exact_mm3, rel(v_exact), rel(v_hard), kFactor, rel(v_soft),
        100 * v_soft.stderr_mm3 / truth.hull_mm3, 100 * (v_hard.volume_mm3 / truth.exact_mm3 - 1),
        100 * (v_soft.volume_mm3 / truth.exact_mm3 - 1));
    // The true masks reproduce the dense hull within the estimator's error
    // (3 SE, plus the hull's own stated numerical error, 1e-5 relative);
    // both kinds of segmented masks are within issue 4's 2 % of it.
    EXPECT_LT(std::abs(v_exact.volume_mm3 - truth.hull_mm3),
              3 * v_exact.stderr_mm3 + 1e-5 * truth.hull_mm3)
        << scene;
    EXPECT_LT(std::abs(rel(v_hard)), 2.0) << scene;
    EXPECT_LT(std::abs(rel(v_soft)), 2.0) << scene;
  }
}

}  // namespace
}  // namespace mcv
