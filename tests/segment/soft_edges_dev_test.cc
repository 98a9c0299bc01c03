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

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace mcv {
namespace {

constexpr const char* kCameras[] = {"cam0_top", "cam1_east", "cam2_north", "cam3_west",
                                    "cam4_south"};
constexpr int kFactor = 4;

std::string DevData() {
  const char* dir = std::getenv("MCV_DEV_DATA");
  return dir ? dir : "";
}

// gt_cameras.yml: cam0..cam4 maps with image_width/height, camera_matrix,
// distortion_coefficients, R (world to camera), t (mm).
std::vector<Camera> TrueCameras(const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::READ);
  std::vector<Camera> cams;
  for (int i = 0; i < 5; ++i) {
    const cv::FileNode n = fs["cam" + std::to_string(i)];
    Camera c;
    c.width = static_cast<int>(n["image_width"]);
    c.height = static_cast<int>(n["image_height"]);
    cv::Mat K, d, R, t;
    n["camera_matrix"] >> K;
    n["distortion_coefficients"] >> d;
    n["R"] >> R;
    n["t"] >> t;
    c.K = cv::Matx33d(K);
    c.distortion.assign(d.begin<double>(), d.end<double>());
    c.R = cv::Matx33d(R);
    c.t = cv::Vec3d(t.reshape(1, 3));
    cams.push_back(c);
  }
  return cams;
}

struct SceneTruth {
  double exact_mm3 = 0, hull_mm3 = 0;
};

SceneTruth Truth(const std::string& id) {
  cv::FileStorage fs(DevData() + "/ground_truth.json", cv::FileStorage::READ);
  SceneTruth t;
  for (const cv::FileNode& s : fs["static_scenes"]) {
    if (static_cast<std::string>(s["id"]) != id) continue;
    t.exact_mm3 = static_cast<double>(s["volume_mm3"]);
    t.hull_mm3 = static_cast<double>(s["visual_hull"]["volume_mm3"]);
  }
  return t;
}

Box Union(const Box& a, const Box& b) {
  return Box{std::min(a.x_l, b.x_l), std::max(a.x_u, b.x_u), std::min(a.y_l, b.y_l),
             std::max(a.y_u, b.y_u), std::min(a.z_l, b.z_l), std::max(a.z_u, b.z_u)};
}

TEST(SoftEdgesDev, SubpixelSoftMasksAgainstTheDenseHull) {
  if (DevData().empty()) GTEST_SKIP() << "MCV_DEV_DATA is not set";
  const std::string root = DevData();
  if (cv::imread(root + "/background/cam0_top.png").empty())
    GTEST_SKIP() << "dev renders not found under MCV_DEV_DATA=" << root;
  const std::vector<Camera> cams = TrueCameras(root + "/gt_cameras.yml");
  for (const char* scene : {"s01_ball_a", "s04_egg_a"}) {
    const SceneTruth truth = Truth(scene);
    ASSERT_GT(truth.hull_mm3, 0) << scene;
    std::vector<View> exact, hard, soft;
    for (int i = 0; i < 5; ++i) {
      const std::string cam = kCameras[i];
      const cv::Mat rgb = cv::imread(root + "/static/" + scene + "/rgb_" + cam + ".png");
      const cv::Mat mask = cv::imread(root + "/static/" + scene + "/mask_" + cam + ".png",
                                      cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(rgb.empty());
      ASSERT_FALSE(mask.empty());
      Segmenter segmenter;
      segmenter.LoadBackground(root + "/background/" + cam + ".png");
      exact.push_back(View{cams[i], mask});
      hard.push_back(View{cams[i], segmenter.Segment(ImageView::FromMat(rgb)).mask});
      SegmentParams params;
      params.soft_edges = true;
      segmenter.set_params(params);
      const cv::Mat soft_mask = segmenter.Segment(ImageView::FromMat(rgb)).mask;
      // The soft mask at 128 is the hard mask.
      EXPECT_EQ(cv::countNonZero((soft_mask >= 128) != (hard.back().mask != 0)), 0) << cam;
      soft.push_back(SubpixelView(View{cams[i], soft_mask}, kFactor));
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
    std::printf("%s: dense hull %.0f mm^3 (exact %.0f); true masks %+.3f %%, hard masks %+.3f %%, "
                "soft masks x%d %+.3f %% (SE %.3f %%); vs exact: hard %+.2f %%, soft %+.2f %%\n",
                scene, truth.hull_mm3, truth.exact_mm3, rel(v_exact), rel(v_hard), kFactor,
                rel(v_soft), 100 * v_soft.stderr_mm3 / truth.hull_mm3,
                100 * (v_hard.volume_mm3 / truth.exact_mm3 - 1),
                100 * (v_soft.volume_mm3 / truth.exact_mm3 - 1));
    // The true masks reproduce the dense hull within the estimator's error
    // (3 SE, plus the hull's own stated numerical error, 1e-5 relative);
    // both kinds of segmented masks are within issue 4's 2 % of it.
    EXPECT_LT(std::abs(v_exact.volume_mm3 - truth.hull_mm3),
              3 * v_exact.stderr_mm3 + 1e-5 * truth.hull_mm3) << scene;
    EXPECT_LT(std::abs(rel(v_hard)), 2.0) << scene;
    EXPECT_LT(std::abs(rel(v_soft)), 2.0) << scene;
  }
}

}  // namespace
}  // namespace mcv
