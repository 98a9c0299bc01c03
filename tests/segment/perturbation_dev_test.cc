// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Sensor perturbations of the dev renders (tools/devdata/perturb.h) through
// the real segmentation and the estimator: the volume against the clean
// frames', with the same box and points (a paired comparison), as
// mcv-perturb-eval measures it (docs/SEGMENTATION.md). Skipped when
// MCV_DEV_DATA is not set.
#include "core/estimator.h"
#include "devdata.h"
#include "perturb.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace mcv {
namespace {

using devdata::Perturbation;

TEST(Perturb, NoiseGainOffsetAndJpeg) {
  const cv::Mat flat(200, 300, CV_8UC3, cv::Scalar(100, 100, 100));
  Perturbation p;
  p.noise_sigma = 4;
  p.seed = 7;
  const cv::Mat a = devdata::Perturb(flat, p), b = devdata::Perturb(flat, p);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << "the same seed gives the same noise";
  cv::Scalar mean, sd;
  cv::meanStdDev(a.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 4.0, 0.08);  // 180,000 samples: the std within 2 %
  EXPECT_NEAR(mean[0], 100.0, 0.05);
  p.seed = 8;
  EXPECT_GT(cv::norm(a, devdata::Perturb(flat, p), cv::NORM_INF), 0);
  Perturbation g;
  g.gain = 1.08;
  g.offset = -8;
  EXPECT_EQ(devdata::Perturb(flat, g).at<cv::Vec3b>(10, 10), cv::Vec3b(100, 100, 100));
  EXPECT_EQ(g.Name(), "gain 1.08 + offset -8");
  Perturbation j;
  j.jpeg_quality = 75;
  cv::Mat edge = flat.clone();
  edge.colRange(150, 300).setTo(cv::Scalar(30, 60, 200));
  const cv::Mat jpeg = devdata::Perturb(edge, j);
  ASSERT_EQ(jpeg.size(), edge.size());
  EXPECT_GT(cv::norm(jpeg, edge, cv::NORM_INF), 0) << "JPEG changes the sharp edge";
  EXPECT_LT(cv::norm(jpeg, edge, cv::NORM_L1) / edge.total(), 6.0);
}

class PerturbationDev : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = devdata::DirFromEnv();
    if (root_.empty()) GTEST_SKIP() << "MCV_DEV_DATA is not set";
    if (cv::imread(root_ + "/background/cam0_top.png").empty())
      GTEST_SKIP() << "dev renders not found under MCV_DEV_DATA=" << root_;
    est_.points = 1 << 20;
    est_.seed = 4;
  }
  // The change (%) of the volume with `p` against the clean frames, both
  // segmented with `params`, on the same box and points; also prints it.
  double Change(const devdata::SceneViews& scene, const Perturbation& p,
                const SegmentParams& params, double* clean_mm3 = nullptr) {
    const Box box = devdata::StudyBox(scene);
    const double clean = devdata::SegmentAndMeasure(scene, {}, params, box, est_).volume_mm3;
    const double v = devdata::SegmentAndMeasure(scene, p, params, box, est_).volume_mm3;
    if (clean_mm3) *clean_mm3 = clean;
    const double change = 100 * (v / clean - 1);
    std::printf("%s, %s%s: %+.3f %%\n", scene.id.c_str(), p.Name().c_str(),
                params.noise_aware ? ", noise-aware" : "", change);
    return change;
  }
  std::string root_;
  EstimatorParams est_;
};

// On clean frames the noise-aware mode changes nothing: every mask is the
// default's, pixel for pixel (their noise is at the 8-bit floor).
TEST_F(PerturbationDev, NoiseAwareLeavesCleanFramesAlone) {
  for (const char* id : {"s01_ball_a", "s04_egg_a"}) {
    const devdata::SceneViews scene = devdata::LoadSceneViews(root_, id);
    SegmentParams aware;
    aware.noise_aware = true;
    const Box box = devdata::StudyBox(scene);
    const devdata::PerturbedResult a = devdata::SegmentAndMeasure(scene, {}, aware, box, est_);
    const devdata::PerturbedResult d = devdata::SegmentAndMeasure(scene, {}, SegmentParams(), box,
                                                                  est_);
    for (size_t i = 0; i < a.masks.size(); ++i)
      EXPECT_EQ(cv::countNonZero(a.masks[i] != d.masks[i]), 0) << id << " view " << i;
    EXPECT_EQ(a.volume_mm3, d.volume_mm3) << id;
  }
}

// Sensor noise of sigma 4 grey levels on the five frames (references
// clean). The paired standard error of each change is 0.015-0.04 % (the
// points where the two hulls differ; mcv-perturb-eval prints it), and the
// noise is seeded, so these bounds are regression limits, not luck:
//   - default: the egg loses 3.5 % (dark underside next to its shadow),
//     the ball 0.05 %;
//   - noise-aware: the egg -0.55 %, the ball -0.05 %. The bound, 0.8 %, is
//     that plus about 7 standard errors; issue 17 asks for 0.5 %, which this
//     does not reach yet.
TEST_F(PerturbationDev, NoiseAwareKeepsTheDarkUndersideUnderNoise) {
  Perturbation noise;
  noise.noise_sigma = 4;
  noise.seed = 1;
  SegmentParams aware;
  aware.noise_aware = true;
  const devdata::SceneViews egg = devdata::LoadSceneViews(root_, "s04_egg_a");
  const double egg_default = Change(egg, noise, SegmentParams());
  const double egg_aware = Change(egg, noise, aware);
  EXPECT_LT(egg_default, -2.0) << "the loss this mode is for";
  EXPECT_LT(std::abs(egg_aware), 0.8);
  EXPECT_LT(std::abs(egg_aware), std::abs(egg_default) / 4);
  const devdata::SceneViews ball = devdata::LoadSceneViews(root_, "s01_ball_a");
  EXPECT_LT(std::abs(Change(ball, noise, aware)), 0.3);
}

// Exposure drift of +-8 % (the belt's gain is measured and compensated):
// within issue 17's 0.3 % in both modes (measured at most 0.26 %, egg at
// 0.92, paired standard error 0.02 %).
TEST_F(PerturbationDev, GainOfEightPercentWithinThreeTenthsOfAPercent) {
  for (const char* id : {"s01_ball_a", "s04_egg_a"}) {
    const devdata::SceneViews scene = devdata::LoadSceneViews(root_, id);
    for (double gain : {0.92, 1.08})
      for (bool aware : {false, true}) {
        Perturbation p;
        p.gain = gain;
        SegmentParams params;
        params.noise_aware = aware;
        EXPECT_LT(std::abs(Change(scene, p, params)), 0.3) << id << " gain " << gain;
      }
  }
}

}  // namespace
}  // namespace mcv
