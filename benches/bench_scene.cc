// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "bench_scene.h"

#include "render/renderer.h"

#include <map>
#include <memory>
#include <mutex>

namespace mcv::bench {

namespace {

Scene BallScene(SceneStyle style) {
  Scene scene;
  scene.style = style;
  scene.Add(std::shared_ptr<const Shape>(PaperBall()));
  return scene;
}

std::mutex mutex;

}  // namespace

std::vector<Camera> ScaledRig(double scale) {
  std::vector<Camera> rig = DefaultRig();
  for (Camera& c : rig) {
    c.width = static_cast<int>(std::lround(c.width * scale));
    c.height = static_cast<int>(std::lround(c.height * scale));
    // Pixel centres at integers: (c + 0.5) scales, then back.
    c.K(0, 0) *= scale;
    c.K(1, 1) *= scale;
    c.K(0, 2) = (c.K(0, 2) + 0.5) * scale - 0.5;
    c.K(1, 2) = (c.K(1, 2) + 0.5) * scale - 0.5;
  }
  return rig;
}

const std::vector<View>& BallViews(double scale) {
  static std::map<double, std::vector<View>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(scale);
  if (it != cache.end()) return it->second;
  const Scene scene = BallScene(SceneStyle::kSimple);
  std::vector<View> views;
  for (const Camera& c : ScaledRig(scale)) views.push_back({c, RenderMask(c, scene)});
  return cache.emplace(scale, std::move(views)).first->second;
}

namespace {

const cv::Mat& Frame(int cam, bool ball) {
  static std::map<int, cv::Mat> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const int key = cam * 2 + (ball ? 1 : 0);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  RenderOptions opt;
  opt.noise_sigma = 1.5;
  opt.seed = 7;
  const Scene scene = BallScene(SceneStyle::kRealistic);
  const Camera camera = DefaultRig()[cam];
  cv::Mat img = ball ? RenderBGR(camera, scene, opt) : RenderBackground(camera, scene, opt);
  return cache.emplace(key, img).first->second;
}

}  // namespace

const cv::Mat& BallFrameBGR(int cam) { return Frame(cam, true); }
const cv::Mat& BeltFrameBGR(int cam) { return Frame(cam, false); }

}  // namespace mcv::bench
