// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The passage hull's cost (core/passage.h): one object's passage measured
// from its cropped views, the paper's ball passing the default rig in 10 mm
// steps with exact masks, at 1280x720 and half of it (scale% 100, 50; the
// default rig scaled, 16:9). BM_MeasurePassage is the
// whole measurement at the default precision (alignment, fusion, rigidity
// check); BM_MeasurePassageKnownMotion the same with the displacements
// given (an encoder), i.e. the fusion and the check alone.
#include <benchmark/benchmark.h>

#include "bench_scene.h"
#include "core/bounds.h"
#include "core/passage.h"
#include "render/renderer.h"
#include "render/shapes.h"

#include <map>
#include <vector>

namespace mcv::bench {
namespace {

// The passage of the ball (cached per scale): every set where it is inside
// every view, cropped as the tracker keeps it.
const std::vector<PassageSet>& BallPassage(double scale) {
  static std::map<int, std::vector<PassageSet>> cache;
  const int key = static_cast<int>(scale * 100);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const std::vector<Camera> rig = ScaledRig(scale);
  std::vector<PassageSet> sets;
  uint64_t set = 0;
  for (double x = -200; x <= 200; x += 10, ++set) {
    Scene scene;
    scene.Add(MakeSphere(DefaultRigCentre() + cv::Vec3d(x, 0, 36.8), 36.8));
    std::vector<View> views(rig.size());
    for (size_t i = 0; i < rig.size(); ++i) {
      views[i].camera = rig[i];
      views[i].mask = RenderMask(rig[i], scene);
    }
    PassageSet s;
    try {
      s = MakePassageSet(views, TightBox(views), set, -1, 0, 0);
    } catch (const BoundsError&) {
      continue;
    }
    if (s.views.size() == rig.size()) sets.push_back(std::move(s));
  }
  return cache[key] = std::move(sets);
}

void BM_MeasurePassage(benchmark::State& state) {
  const std::vector<PassageSet>& sets = BallPassage(state.range(0) / 100.0);
  PassageParams params;
  int views = 0;
  for (auto _ : state) {
    const PassageResult r = MeasurePassage(sets, params);
    views = r.views_used;
    benchmark::DoNotOptimize(r.estimate.volume_mm3);
  }
  state.counters["views"] = views;
}

void BM_MeasurePassageKnownMotion(benchmark::State& state) {
  const std::vector<PassageSet>& sets = BallPassage(state.range(0) / 100.0);
  PassageParams params;
  params.known_motion = true;
  params.belt_velocity = cv::Vec3d(10, 0, 0);  // mm per set
  for (auto _ : state) benchmark::DoNotOptimize(MeasurePassage(sets, params).estimate.volume_mm3);
}

BENCHMARK(BM_MeasurePassage)
    ->ArgNames({"scale%"})
    ->Arg(50)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeasurePassageKnownMotion)
    ->ArgNames({"scale%"})
    ->Arg(50)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mcv::bench

BENCHMARK_MAIN();
