// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Google Benchmark of the Monte Carlo kernel (core/kernel.h) against the
// straightforward loop, on five exact 1280x720 silhouettes of the paper's
// ball from the default rig; and of the other steps of one measurement.
// Never a test: run build/benches/mcv-bench-kernel (docs/PERFORMANCE.md).
#include "bench_scene.h"
#include "core/bounds.h"
#include "core/cpu.h"
#include "core/estimator.h"
#include "core/kernel.h"
#include "core/mask_extent.h"
#include "core/measure.h"
#include "render/renderer.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include <random>

namespace mcv::bench {
namespace {

void PerPoint(benchmark::State& state, double points_per_iteration) {
  const double total = points_per_iteration * double(state.iterations());
  state.counters["points/s"] = benchmark::Counter(total, benchmark::Counter::kIsRate);
  state.counters["ns/point"] = benchmark::Counter(
      total * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

const Box& BallBox(double scale = 1.0) {
  static std::map<double, Box> boxes;
  auto it = boxes.find(scale);
  if (it == boxes.end()) it = boxes.emplace(scale, TightBox(BallViews(scale))).first;
  return it->second;
}

// The baseline: the straightforward scalar loop of the paper's algorithm 1 as
// one would first write it. std::mt19937_64 through uniform_real_distribution
// (the same points as SamplerKind::kRandom, replicate 0), a float 3x4
// projection with a division per view, a byte mask lookup, early exit.
struct Baseline {
  struct FloatView {
    float P[3][4];
    const uint8_t* mask;
    size_t step;
    int cols, rows;
  };
  std::vector<FloatView> views;
  Box box;

  Baseline(const std::vector<View>& vs, const Box& b) : box(b) {
    for (const View& v : vs) {
      FloatView f;
      const cv::Matx33d KR = v.camera.K * v.camera.R;
      const cv::Vec3d Kt = v.camera.K * v.camera.t;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) f.P[r][c] = static_cast<float>(KR(r, c));
        f.P[r][3] = static_cast<float>(Kt[r]);
      }
      f.mask = v.mask.ptr<uint8_t>();
      f.step = v.mask.step[0];
      f.cols = v.mask.cols;
      f.rows = v.mask.rows;
      views.push_back(f);
    }
  }

  uint64_t Count(uint64_t seed, uint64_t n) const {
    std::mt19937_64 rng(MixSeed(seed ^ MixSeed(0)));
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    uint64_t hits = 0;
    for (uint64_t i = 0; i < n; ++i) {
      const double u0 = uniform(rng), u1 = uniform(rng), u2 = uniform(rng);
      const cv::Vec3d xd = box.At(u0, u1, u2);
      const float x = static_cast<float>(xd[0]), y = static_cast<float>(xd[1]),
                  z = static_cast<float>(xd[2]);
      bool inside = true;
      for (const FloatView& v : views) {
        const float w = v.P[2][0] * x + v.P[2][1] * y + v.P[2][2] * z + v.P[2][3];
        if (w <= 0) {
          inside = false;
          break;
        }
        const float u = (v.P[0][0] * x + v.P[0][1] * y + v.P[0][2] * z + v.P[0][3]) / w;
        const float vv = (v.P[1][0] * x + v.P[1][1] * y + v.P[1][2] * z + v.P[1][3]) / w;
        const int col = static_cast<int>(std::floor(u + 0.5f));
        const int row = static_cast<int>(std::floor(vv + 0.5f));
        if (col < 0 || row < 0 || col >= v.cols || row >= v.rows ||
            !v.mask[static_cast<size_t>(row) * v.step + col]) {
          inside = false;
          break;
        }
      }
      hits += inside;
    }
    return hits;
  }
};

void BM_Baseline(benchmark::State& state) {
  const double scale = state.range(1) / 100.0;
  const Baseline base(BallViews(scale), BallBox(scale));
  const uint64_t n = state.range(0);
  uint64_t hits = 0;
  for (auto _ : state) {
    hits = base.Count(1, n);
    benchmark::DoNotOptimize(hits);
  }
  state.counters["hits"] = double(hits);
  PerPoint(state, double(n));
}

EstimatorParams Params(SamplerKind kind, uint64_t n, int threads) {
  EstimatorParams p;
  p.points = n;
  p.sampler = kind;
  p.seed = 1;
  p.threads = static_cast<uint32_t>(threads);
  return p;
}

// One estimator on the ball scene: range(0) the sampler kind, range(1) the
// points, `threads` the threads; its hits and the time per point.
template <class Estimator>
void EstimateBall(benchmark::State& state, int threads, Estimator estimate) {
  const SamplerKind kind = static_cast<SamplerKind>(state.range(0));
  const EstimatorParams p = Params(kind, state.range(1), threads);
  VolumeEstimate e;
  for (auto _ : state) {
    e = estimate(BallViews(), BallBox(), p);
    benchmark::DoNotOptimize(e);
  }
  state.counters["hits"] = double(e.hits);
  PerPoint(state, double(e.points));
}

// The straightforward estimator (double projection, virtual sampler per
// point): what EstimateVolume did before the kernel.
void BM_Reference(benchmark::State& state) {
  EstimateBall(state, 1,
               [](const std::vector<View>& views, const Box& box, const EstimatorParams& p) {
                 return EstimateVolumeReference(views, box, p);
               });
}

// EstimateVolume through the kernel: Prepare (bit masks, projections) and
// the count, as every frame set does.
void BM_Kernel(benchmark::State& state) {
  EstimateBall(state, static_cast<int>(state.range(2)),
               [](const std::vector<View>& views, const Box& box, const EstimatorParams& p) {
                 return EstimateVolume(views, box, p);
               });
}

// One core against two on the same measurement, as a ratio in one run:
// every iteration times the count with threads = 1 and then threads = 2
// (wall clock, sobol, Prepare included), so load that drifts during the
// run weighs on both alike. Reports both times, the speed-up, whether the
// two gave the same hits, and the load average when it ran (a second core
// busy with other work caps the speed-up, whatever the kernel does).
void BM_KernelThreads(benchmark::State& state) {
  const uint64_t n = state.range(0);
  double wall[2] = {0, 0}, own[2] = {0, 0}, proc[2] = {0, 0};
  auto clock_s = [](clockid_t id) {
    timespec ts;
    clock_gettime(id, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  };
  bool same = true;
  for (auto _ : state) {
    uint64_t hits[2];
    for (int t = 0; t < 2; ++t) {
      const auto start = std::chrono::steady_clock::now();
      const double own0 = clock_s(CLOCK_THREAD_CPUTIME_ID),
                   proc0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
      const VolumeEstimate e = EstimateVolume(BallViews(), BallBox(),
                                              Params(SamplerKind::kSobol, n, t + 1));
      wall[t] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      own[t] += clock_s(CLOCK_THREAD_CPUTIME_ID) - own0;
      proc[t] += clock_s(CLOCK_PROCESS_CPUTIME_ID) - proc0;
      hits[t] = e.hits;
    }
    same = same && hits[0] == hits[1];
  }
  const double it = double(state.iterations());
  state.counters["ms_1thread"] = 1e3 * wall[0] / it;
  state.counters["ms_2threads"] = 1e3 * wall[1] / it;
  state.counters["speedup"] = wall[0] / wall[1];
  // CPU of the calling thread (halves when the work splits) and of the
  // whole process (stays: the same work), per measurement.
  state.counters["cpu_ms_caller_1"] = 1e3 * own[0] / it;
  state.counters["cpu_ms_caller_2"] = 1e3 * own[1] / it;
  state.counters["cpu_ms_process_1"] = 1e3 * proc[0] / it;
  state.counters["cpu_ms_process_2"] = 1e3 * proc[1] / it;
  state.counters["same_hits"] = same ? 1 : 0;
  double load = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1;
    std::fclose(f);
  }
  state.counters["loadavg1"] = load;
}

// The kernel on one instruction set, without Prepare in the loop.
void BM_KernelIsa(benchmark::State& state) {
  // isa: 0 scalar, 1 AVX2, 2 AVX-512
  const KernelIsa isa = state.range(0) == 2   ? KernelIsa::kAvx512
                        : state.range(0) == 1 ? KernelIsa::kAvx2
                                              : KernelIsa::kScalar;
  if ((isa == KernelIsa::kAvx2 && !KernelHasAvx2()) ||
      (isa == KernelIsa::kAvx512 && !KernelHasAvx512())) {
    state.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  HitKernel kernel;
  KernelOptions opt;
  opt.threads = 1;
  {
    // The kernel keeps the path it takes at Prepare; the sampler takes its own.
    const ScopedCpuPathLimit limit(isa);
    kernel.Prepare(BallViews(), BallBox(), opt);
  }
  const uint64_t per_rep = 8192;
  const uint32_t reps = 13;  // N = 1e5 as the estimator draws it
  std::vector<uint64_t> hits(reps);
  for (auto _ : state) {
    kernel.CountReplicates(SamplerKind::kSobol, 1, reps, per_rep, hits.data());
    benchmark::DoNotOptimize(hits.data());
  }
  const KernelStats st = kernel.stats();
  state.counters["exact/point"] = double(st.exact_tests) / double(st.points);
  PerPoint(state, double(per_rep) * reps);
}

// Prepare alone: the per-set setup (window, bit masks, view order).
void BM_KernelPrepare(benchmark::State& state) {
  HitKernel kernel;
  for (auto _ : state) kernel.Prepare(BallViews(), BallBox());
}

// Cost against the image size (scale 0.5 .. 2 of 1280x720): sobol N = 1e5.
void BM_KernelImageSize(benchmark::State& state) {
  const double scale = state.range(0) / 100.0;
  const EstimatorParams p = Params(SamplerKind::kSobol, 100000, 1);
  VolumeEstimate e;
  for (auto _ : state) {
    e = EstimateVolume(BallViews(scale), BallBox(scale), p);
    benchmark::DoNotOptimize(e);
  }
  state.counters["hits"] = double(e.hits);
  PerPoint(state, double(e.points));
}

// Cost against the number of views (the first k of the rig, their own box).
void BM_KernelViews(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const std::vector<View> views(BallViews().begin(), BallViews().begin() + k);
  const Box box = TightBox(views);
  const EstimatorParams p = Params(SamplerKind::kSobol, 100000, 1);
  VolumeEstimate e;
  for (auto _ : state) {
    e = EstimateVolume(views, box, p);
    benchmark::DoNotOptimize(e);
  }
  state.counters["hit_fraction"] = e.hit_fraction();
  PerPoint(state, double(e.points));
}

// The sampler alone (points per second through the virtual Next).
void BM_Sampler(benchmark::State& state) {
  const SamplerKind kind = static_cast<SamplerKind>(state.range(0));
  std::unique_ptr<Sampler> s = MakeSampler(kind);
  const int n = 65536;
  double u[3], acc = 0;
  for (auto _ : state) {
    s->Reset(1, 0);
    for (int i = 0; i < n; ++i) {
      s->Next(u);
      acc += u[0];
    }
    benchmark::DoNotOptimize(acc);
  }
  PerPoint(state, n);
}

// The sampler's batch generator (Fill), 1024 points a call as the kernel
// draws them.
// SobolSampler::FillPlanar, 1024 points a call, the path the kernel draws
// through; path: 0 scalar, 1 AVX2, 2 AVX-512 (where the CPU has them).
void BM_SamplerFillPlanar(benchmark::State& state) {
  const ScopedCpuPathLimit limit(state.range(0) == 2   ? CpuPath::kAvx512
                                 : state.range(0) == 1 ? CpuPath::kAvx2
                                                       : CpuPath::kScalar);
  SobolSampler s;
  if ((state.range(0) == 2 && !s.FillUsesAvx512()) || (state.range(0) == 1 && !s.FillUsesAvx2())) {
    state.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  const int n = 65536, block = 1024;
  std::vector<double> x(block), y(block), z(block);
  double acc = 0;
  for (auto _ : state) {
    s.Reset(1, 0);
    for (int i = 0; i < n; i += block) {
      s.FillPlanar(x.data(), y.data(), z.data(), block);
      acc += x[0] + y[block - 1] + z[block / 2];
    }
    benchmark::DoNotOptimize(acc);
  }
  PerPoint(state, n);
}

void BM_SamplerFill(benchmark::State& state) {
  const SamplerKind kind = static_cast<SamplerKind>(state.range(0));
  std::unique_ptr<Sampler> s = MakeSampler(kind);
  const int n = 65536, block = 1024;
  std::vector<double> u(3 * block);
  double acc = 0;
  for (auto _ : state) {
    s->Reset(1, 0);
    for (int i = 0; i < n; i += block) {
      s->Fill(u.data(), block);
      acc += u[0];
    }
    benchmark::DoNotOptimize(acc);
  }
  PerPoint(state, n);
}

// The opt-in stratified estimator (classification of 32768 cells on the
// masks, then N points in the boundary cells), sobol, one thread.
void BM_Stratified(benchmark::State& state) {
  const EstimatorParams p = Params(SamplerKind::kSobol, state.range(0), 1);
  VolumeEstimate e;
  for (auto _ : state) {
    e = EstimateVolumeStratified(BallViews(), BallBox(), p);
    benchmark::DoNotOptimize(e);
  }
  PerPoint(state, double(e.points));
}

void BM_TightBox(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(TightBox(BallViews()));
}

// The box the straightforward way, contours of the whole frame and
// solveLP:1 cv::solveLP (what TightBox did before it worked on the masks'
// extents) or solveLP:0 the dual simplex TightBox uses now.
void BM_TightBoxWholeFrame(benchmark::State& state) {
  const bool opencv_lp = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(TightBoxWholeFrame(BallViews(), opencv_lp));
}

// The one pass over a 1280x720 mask that the per-set work starts from.
void BM_ScanMask(benchmark::State& state) {
  MaskExtent extent;
  for (auto _ : state) {
    ScanMask(BallViews()[0].mask, &extent);
    benchmark::DoNotOptimize(extent.rect);
  }
}

// Objects in the top view (8-connected components of >= 200 px): on the
// mask's extent, and by cv::connectedComponentsWithStats of the whole mask
// (what the aggregator did per set).
void BM_CountObjects(benchmark::State& state) {
  int n = 0;
  for (auto _ : state) benchmark::DoNotOptimize(n = CountObjects(BallViews()[0].mask, 200));
  state.counters["objects"] = n;
}

void BM_CountObjectsConnectedComponents(benchmark::State& state) {
  int n = 0;
  for (auto _ : state) {
    cv::Mat labels, stats, centroids;
    const int labels_n = cv::connectedComponentsWithStats(BallViews()[0].mask, labels, stats,
                                                          centroids, 8, CV_32S);
    n = 0;
    for (int i = 1; i < labels_n; ++i) n += stats.at<int>(i, cv::CC_STAT_AREA) >= 200;
    benchmark::DoNotOptimize(n);
  }
  state.counters["objects"] = n;
}

void BM_PaperBox(benchmark::State& state) {
  const int top = FindTopView(BallViews());
  for (auto _ : state) benchmark::DoNotOptimize(PaperBox(BallViews(), top));
}

// One whole measurement from five masks (checks, tight box, N = 1e5 sobol).
void BM_Measure(benchmark::State& state) {
  MeasureParams mp;
  mp.estimator.points = state.range(0);
  mp.estimator.threads = 1;
  const std::vector<std::string> names = {"top", "east", "north", "west", "south"};
  for (auto _ : state) benchmark::DoNotOptimize(Measure(BallViews(), names, mp));
}

void BM_RenderMask(benchmark::State& state) {
  Scene scene;
  scene.Add(std::shared_ptr<const Shape>(PaperBall()));
  const Camera cam = DefaultRig()[0];
  for (auto _ : state) benchmark::DoNotOptimize(RenderMask(cam, scene));
  state.counters["ns/pixel"] = benchmark::Counter(
      double(cam.width) * cam.height * state.iterations() * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_RenderBGR(benchmark::State& state) {
  Scene scene;
  scene.style = state.range(0) ? SceneStyle::kRealistic : SceneStyle::kSimple;
  scene.Add(std::shared_ptr<const Shape>(PaperBall()));
  const Camera cam = DefaultRig()[0];
  for (auto _ : state) benchmark::DoNotOptimize(RenderBGR(cam, scene));
}

constexpr int kRandom = static_cast<int>(SamplerKind::kRandom);
constexpr int kSobol = static_cast<int>(SamplerKind::kSobol);

BENCHMARK(BM_Baseline)
    ->ArgNames({"N", "scale%"})
    ->Args({10000, 100})
    ->Args({100000, 100})
    ->Args({1000000, 100})
    ->Args({100000, 50})
    ->Args({100000, 150})
    ->Args({100000, 200})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Reference)
    ->ArgNames({"sampler", "N"})
    ->ArgsProduct({{kRandom, kSobol}, {10000, 100000, 1000000}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel)
    ->ArgNames({"sampler", "N", "threads"})
    ->ArgsProduct({{kRandom, kSobol}, {10000, 100000, 1000000}, {1}})
    ->Args({kSobol, 100000, 2})
    ->Args({kSobol, 1000000, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KernelThreads)
    ->ArgNames({"N"})
    ->Arg(1000000)
    ->Arg(4000000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KernelIsa)->ArgNames({"isa"})->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KernelPrepare)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KernelImageSize)
    ->ArgNames({"scale%"})
    ->Arg(50)
    ->Arg(100)
    ->Arg(150)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KernelViews)->ArgNames({"views"})->DenseRange(2, 5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Sampler)
    ->ArgNames({"sampler"})
    ->Arg(kRandom)
    ->Arg(kSobol)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SamplerFillPlanar)
    ->ArgNames({"path"})
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SamplerFill)
    ->ArgNames({"sampler"})
    ->Arg(kRandom)
    ->Arg(kSobol)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Stratified)->ArgNames({"N"})->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TightBox)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TightBoxWholeFrame)
    ->ArgNames({"solveLP"})
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ScanMask)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CountObjects)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CountObjectsConnectedComponents)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PaperBox)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Measure)->ArgNames({"N"})->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RenderMask)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderBGR)->ArgNames({"realistic"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mcv::bench

BENCHMARK_MAIN();
