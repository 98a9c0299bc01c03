// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Measure (core/measure.h) on small random views: 0 to 5 cameras derived
// from the default rig at a small image size and perturbed by the input
// (pose, focal length, principal point, lens distortion; only cameras that
// pass ValidateCamera are used), each with a mask that is the rendered
// silhouette of a random ball or ellipsoid, random blocks, a corrupted
// render, or empty or full (soft masks: blurred renders or raw bytes), and
// random parameters: method (Monte Carlo, adaptive, carving, stratified),
// bounds (paper, tight), sampler, soft masks and sub-pixel factor. The
// counts are kept as small as the element's properties allow at their low
// end (points <= 4096, voxels <= 8192, cells <= 1024, max-points <= 16384),
// so one input runs in milliseconds.
//
// Rules checked on every record: volume and standard error finite and not
// negative, hits <= points, the volume within the box's (times the
// adjustment), fewer than two views give volume 0, and the variant that is
// given the masks' extents gives the same record.
#include "core/calibration.h"
#include "core/mask_extent.h"
#include "core/measure.h"
#include "fuzz_input.h"
#include "fuzz_target.h"
#include "render/renderer.h"
#include "render/shapes.h"

#include <opencv2/core.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace {

using mcv::fuzz::FuzzInput;

mcv::Camera SmallCamera(FuzzInput* in, const mcv::Camera& rig_camera) {
  mcv::Camera c = rig_camera;
  const int w = in->Int(8, 72), h = in->Int(6, 56);
  const double sx = double(w) / rig_camera.width, sy = double(h) / rig_camera.height;
  c.width = w;
  c.height = h;
  c.K(0, 0) *= sx * in->Real(0.5, 2.0);
  c.K(1, 1) *= sy * in->Real(0.5, 2.0);
  c.K(0, 2) = (rig_camera.K(0, 2) + 0.5) * sx - 0.5 + in->Real(-4, 4);
  c.K(1, 2) = (rig_camera.K(1, 2) + 0.5) * sy - 0.5 + in->Real(-4, 4);
  if (in->Int(0, 3) == 0) c.K(0, 1) = in->Real(-2, 2);
  // A small turn and shift of the camera.
  const cv::Vec3d rvec{in->Real(-0.15, 0.15), in->Real(-0.15, 0.15), in->Real(-0.15, 0.15)};
  cv::Matx33d turn;
  cv::Rodrigues(rvec, turn);
  c.R = turn * c.R;
  const cv::Vec3d shift{in->Real(-30, 30), in->Real(-30, 30), in->Real(-30, 30)};
  c.t = turn * c.t + shift;
  static const int kLengths[] = {0, 4, 5, 8, 12, 14};
  const int n = kLengths[in->Int(0, 5)];
  c.distortion.assign(n, 0.0);
  const double scale = in->Int(0, 3) == 0 ? 1.0 : 0.05;
  for (double& d : c.distortion) d = in->Real(-scale, scale);
  return c;
}

cv::Mat MakeMask(FuzzInput* in, const mcv::Camera& camera, const mcv::Scene& scene, bool soft) {
  const cv::Size size(camera.width, camera.height);
  const int mode = in->Int(0, 5);
  cv::Mat mask;
  if (mode <= 2) {
    mask = mcv::RenderMask(camera, scene);
    if (mode == 1) {  // a block cleared or set
      const int x = in->Int(0, size.width - 1), y = in->Int(0, size.height - 1);
      const cv::Rect block{x, y, in->Int(1, size.width - x), in->Int(1, size.height - y)};
      mask(block).setTo(in->Bool() ? 255 : 0);
    }
    if (soft && in->Bool()) cv::GaussianBlur(mask, mask, cv::Size(3, 3), 0.8);
  } else if (mode == 3) {  // random blocks, or raw coverage when soft
    const int cells_x = in->Int(1, 12), cells_y = in->Int(1, 12);
    cv::Mat small(cells_y, cells_x, CV_8UC1);
    for (int i = 0; i < cells_x * cells_y; ++i) {
      const uint8_t b = in->Byte();
      small.data[i] = soft ? b : (b & 1 ? 255 : 0);
    }
    cv::resize(small, mask, size, 0, 0, cv::INTER_NEAREST);
  } else if (mode == 4) {
    mask = cv::Mat::zeros(size, CV_8UC1);
  } else {
    mask = cv::Mat(size, CV_8UC1, cv::Scalar(soft ? in->Byte() : 255));
  }
  return mask;
}

void CheckRecord(const mcv::MeasurementRecord& r, size_t views, double adjustment) {
  const mcv::VolumeEstimate& e = r.estimate;
  MCV_FUZZ_CHECK(std::isfinite(e.volume_mm3) && e.volume_mm3 >= 0, "volume %g", e.volume_mm3);
  MCV_FUZZ_CHECK(std::isfinite(e.stderr_mm3) && e.stderr_mm3 >= 0, "stderr %g", e.stderr_mm3);
  MCV_FUZZ_CHECK(std::isfinite(e.raw_volume_mm3) && e.raw_volume_mm3 >= 0, "raw volume %g",
                 e.raw_volume_mm3);
  MCV_FUZZ_CHECK(e.hits <= e.points, "%llu hits of %llu points", (unsigned long long)e.hits,
                 (unsigned long long)e.points);
  MCV_FUZZ_CHECK(e.raw_volume_mm3 <= e.box.VolumeMm3() * (1 + 1e-9) + 1e-9,
                 "raw volume %g beyond the box's %g", e.raw_volume_mm3, e.box.VolumeMm3());
  MCV_FUZZ_CHECK(
      std::abs(e.volume_mm3 - e.raw_volume_mm3 * adjustment) <= 1e-9 * (1 + e.volume_mm3),
      "volume %g is not raw %g x adjustment %g", e.volume_mm3, e.raw_volume_mm3, adjustment);
  if (views < 2) MCV_FUZZ_CHECK(e.volume_mm3 == 0 && !r.complete, "a volume from %zu views", views);
  if (r.complete) MCV_FUZZ_CHECK(e.volume_mm3 > 0, "complete with volume 0");
  const std::string json = r.ToJson();
  MCV_FUZZ_CHECK(json.find('\n') == std::string::npos, "a record of more than one line");
}

}  // namespace

MCV_FUZZ_OPENCV_ONE_THREAD()

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzInput in(data, size);
  static const std::vector<mcv::Camera> rig = mcv::DefaultRig();

  mcv::MeasureParams params;
  params.method = static_cast<mcv::MethodKind>(in.Int(0, 2));
  params.bounds = in.Bool() ? mcv::BoundsKind::kPaper : mcv::BoundsKind::kTight;
  params.estimator.sampler = in.Bool() ? mcv::SamplerKind::kSobol : mcv::SamplerKind::kRandom;
  params.estimator.points = in.Int(1, 4096);
  params.estimator.replicates = in.Int(1, 16);
  params.estimator.seed = in.Byte();
  params.estimator.threads = 1;
  params.estimator.adjustment = in.Int(0, 3) == 0 ? in.Real(0.5, 1.5) : 1.0;
  params.voxels = in.Int(1, 8192);
  params.cells = in.Int(1, 1024);
  if (in.Int(0, 3) == 0) {
    params.target_rel_error = in.Real(0.001, 0.5);
    params.max_points = in.Int(1, 16384);
  }
  params.density_g_cm3 = in.Int(0, 3) == 0 ? in.Real(0, 3) : 0;
  params.soft_masks = in.Bool();
  params.subpixel = in.Int(1, 16);

  // The object the rendered masks see: a ball or an ellipsoid near the rig
  // centre.
  mcv::Scene scene;
  const cv::Vec3d offset{in.Real(-60, 60), in.Real(-60, 60), in.Real(0, 60)};
  const cv::Vec3d centre = mcv::DefaultRigCentre() + offset;
  if (in.Bool()) {
    scene.Add(mcv::MakeSphere(centre, in.Real(1, 80)));
  } else {
    const double yaw = in.Real(0, 360), roll = in.Real(0, 90), pitch = in.Real(0, 90);
    const cv::Vec3d semi_axes{in.Real(1, 80), in.Real(1, 80), in.Real(1, 80)};
    scene.Add(mcv::MakeEllipsoid(mcv::Pose::FromYawRollPitch(yaw, roll, pitch, centre), semi_axes));
  }

  const int count = in.Int(0, 5);
  std::vector<mcv::View> views;
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) {
    const int index = in.Int(0, static_cast<int>(rig.size()) - 1);
    mcv::Camera camera = SmallCamera(&in, rig[index]);
    try {
      mcv::ValidateCamera(camera, "fuzz");
    } catch (const mcv::CalibrationError&) {
      continue;  // not a camera the loader would give
    }
    mcv::View view{camera, MakeMask(&in, camera, scene, params.soft_masks)};
    views.push_back(view);
    names.push_back(mcv::DefaultRigCameraName(index));
  }
  params.top_view = in.Int(-1, static_cast<int>(views.size()) - 1);

  try {
    const mcv::MeasurementRecord r = mcv::Measure(views, names, params);
    CheckRecord(r, views.size(), params.estimator.adjustment);
    if (FuzzVerbose()) std::fprintf(stderr, "%s\n", r.ToJson().c_str());
    if (in.Bool()) {
      std::vector<mcv::MaskExtent> extents;
      for (const mcv::View& v : views) extents.push_back(mcv::ScanMask(v.mask));
      const mcv::MeasurementRecord again = mcv::Measure(views, names, params, extents);
      MCV_FUZZ_CHECK(again.ToJson() == r.ToJson(), "with extents:\n%s\nwithout:\n%s",
                     again.ToJson().c_str(), r.ToJson().c_str());
    }
  } catch (const std::exception& e) {
    MCV_FUZZ_CHECK(false, "Measure threw: %s", e.what());
  }
  return 0;
}
