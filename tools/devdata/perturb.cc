// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "perturb.h"

#include "core/bounds.h"
#include "devdata.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mcv::devdata {

namespace {

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string Perturbation::Name() const {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : " + ") + s; };
  if (gain != 1) add("gain " + Number(gain));
  if (offset != 0) add("offset " + std::string(offset > 0 ? "+" : "") + Number(offset));
  if (noise_sigma != 0) add("noise " + Number(noise_sigma));
  if (jpeg_quality != 0) add("jpeg " + std::to_string(jpeg_quality));
  return out.empty() ? "clean" : out;
}

cv::Mat Perturb(const cv::Mat& frame, const Perturbation& p) {
  if (frame.depth() != CV_8U) throw std::invalid_argument("Perturb: the frame must be 8-bit");
  if (p.Clean()) return frame.clone();
  cv::Mat f;
  frame.convertTo(f, CV_32F, p.gain, p.offset);
  if (p.noise_sigma > 0) {
    cv::Mat noise(f.size(), f.type());
    cv::RNG rng(p.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, p.noise_sigma);
    f += noise;
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);  // rounds and saturates
  if (p.jpeg_quality > 0) {
    std::vector<uint8_t> bytes;
    if (!cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, p.jpeg_quality}))
      throw std::runtime_error("Perturb: JPEG encoding failed");
    out = cv::imdecode(bytes, frame.channels() == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  }
  return out;
}

double BoundaryShiftPx(const cv::Mat& mask, const cv::Mat& exact) {
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat e = exact != 0;
  cv::findContours(e, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  double length = 0;
  for (const auto& c : contours) length += cv::arcLength(c, true);
  if (length <= 0) return 0;
  return (cv::countNonZero(mask >= 128) - cv::countNonZero(e)) / length;
}

SceneViews LoadSceneViews(const std::string& dir, const std::string& scene_id) {
  const DevScene scene = FindScene(dir, scene_id);
  const std::vector<Camera> cameras = LoadCameras(dir + "/gt_cameras.yml");
  SceneViews out;
  out.id = scene_id;
  for (size_t i = 0; i < scene.images.size(); ++i) {
    const std::string key = CameraKeyOf(scene.images[i]);
    const int index = key.size() > 3 ? std::stoi(key.substr(3)) : -1;
    if (index < 0 || index >= static_cast<int>(cameras.size()))
      throw DevDataError(dir + "/ground_truth.json", scene_id,
                         "image " + scene.images[i] + " names no camera of gt_cameras.yml");
    auto read = [&](const std::string& path, int flags) {
      cv::Mat m = cv::imread(dir + "/" + path, flags);
      if (m.empty()) throw DevDataError(dir + "/" + path, "", "cannot be read");
      return m;
    };
    out.cameras.push_back(cameras[index]);
    out.frames.push_back(read(scene.images[i], cv::IMREAD_COLOR));
    out.backgrounds.push_back(read(BackgroundOf(scene, i), cv::IMREAD_COLOR));
    out.exact.push_back(read(scene.masks[i], cv::IMREAD_GRAYSCALE));
  }
  return out;
}

Box StudyBox(const SceneViews& scene, double margin_mm) {
  std::vector<View> views;
  for (size_t i = 0; i < scene.frames.size(); ++i)
    views.push_back({scene.cameras[i], scene.exact[i]});
  Box b = TightBox(views);
  b.x_l -= margin_mm, b.x_u += margin_mm, b.y_l -= margin_mm, b.y_u += margin_mm;
  b.z_l = std::max(0.0, b.z_l - margin_mm), b.z_u += margin_mm;
  return b;
}

PerturbedResult SegmentAndMeasure(const SceneViews& scene, const Perturbation& p,
                                  const SegmentParams& params, const Box& box,
                                  const EstimatorParams& estimator) {
  PerturbedResult out;
  std::vector<View> views;
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    Perturbation pi = p;
    pi.seed = p.seed * 1000 + i;  // each view its own noise
    const cv::Mat frame = Perturb(scene.frames[i], pi);
    Segmenter segmenter(params);
    segmenter.SetBackground(scene.backgrounds[i]);
    SegmentResult result = segmenter.Segment(ImageView::FromMat(frame));
    const cv::Mat mask = result.mask.clone();
    result.mask = mask;
    out.segment.push_back(result);
    out.frames.push_back(frame);
    out.masks.push_back(mask);
    out.shift_px.push_back(BoundaryShiftPx(mask, scene.exact[i]));
    views.push_back({scene.cameras[i], params.soft_edges ? cv::Mat(mask >= 128) : mask});
  }
  const VolumeEstimate v = EstimateVolume(views, box, estimator);
  out.volume_mm3 = v.volume_mm3;
  out.stderr_mm3 = v.stderr_mm3;
  return out;
}

PairedDifference PairedVolumeDifference(const std::vector<View>& a, const std::vector<View>& b,
                                        const Box& box, const EstimatorParams& estimator) {
  auto inside = [](const std::vector<View>& views, const cv::Vec3d& x) {
    for (const View& v : views)
      if (!InsideSilhouette(v, x)) return false;
    return true;
  };
  const VolumeEstimate ab = EstimateVolume(
      [&](const cv::Vec3d& x) { return inside(a, x) && !inside(b, x); }, box, estimator);
  const VolumeEstimate ba = EstimateVolume(
      [&](const cv::Vec3d& x) { return inside(b, x) && !inside(a, x); }, box, estimator);
  return {ab.volume_mm3 - ba.volume_mm3,
          std::sqrt(ab.stderr_mm3 * ab.stderr_mm3 + ba.stderr_mm3 * ba.stderr_mm3)};
}

}  // namespace mcv::devdata
