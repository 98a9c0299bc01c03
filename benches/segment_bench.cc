// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Google Benchmark of silhouette segmentation (segment/segmentation.h): one
// 1280x720 frame of the paper's ball from the default rig's top camera, in
// each raw layout a camera or decoder delivers, through mcv::Segmenter.
// Never a test: run build/benches/mcv-bench-segment (docs/PERFORMANCE.md).
#include "bench_scene.h"
#include "core/cpu.h"
#include "core/subpixel.h"
#include "segment/grey_fast.h"
#include "segment/hysteresis.h"
#include "segment/segmentation.h"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include <map>

namespace mcv::bench {
namespace {

// A frame in one layout, with the buffers it points into.
struct Frame {
  std::vector<cv::Mat> planes;
  ImageView view;
};

Frame MakeFrame(const cv::Mat& bgr, PixelFormat format, double scale = 1.0) {
  cv::Mat src = bgr;
  if (scale != 1.0) cv::resize(bgr, src, cv::Size(), scale, scale, cv::INTER_LINEAR);
  const int w = src.cols, h = src.rows;
  Frame f;
  f.view.format = format;
  f.view.width = w;
  f.view.height = h;
  auto packed = [&](int code) {
    cv::Mat m;
    if (code < 0) m = src.clone();
    else cv::cvtColor(src, m, code);
    f.planes = {m};
    f.view.planes = {m.data, nullptr, nullptr};
    f.view.strides = {static_cast<int>(m.step[0]), 0, 0};
  };
  cv::Mat i420;
  if (IsYuv(format)) cv::cvtColor(src, i420, cv::COLOR_BGR2YUV_I420);  // w, h even here
  const uint8_t* Y = i420.data;
  const uint8_t* U = Y + w * h;
  const uint8_t* V = U + (w / 2) * (h / 2);
  switch (format) {
    case PixelFormat::kRGB: packed(cv::COLOR_BGR2RGB); break;
    case PixelFormat::kBGR: packed(-1); break;
    case PixelFormat::kBGRx: packed(cv::COLOR_BGR2BGRA); break;
    case PixelFormat::kGray8: packed(cv::COLOR_BGR2GRAY); break;
    case PixelFormat::kI420:
      f.planes = {i420};
      f.view.planes = {Y, U, V};
      f.view.strides = {w, w / 2, w / 2};
      break;
    case PixelFormat::kNV12: {
      cv::Mat y = cv::Mat(h, w, CV_8UC1, const_cast<uint8_t*>(Y)).clone();
      cv::Mat uv(h / 2, w, CV_8UC1);
      for (int r = 0; r < h / 2; ++r)
        for (int c = 0; c < w / 2; ++c) {
          uv.at<uint8_t>(r, 2 * c) = U[r * (w / 2) + c];
          uv.at<uint8_t>(r, 2 * c + 1) = V[r * (w / 2) + c];
        }
      f.planes = {y, uv};
      f.view.planes = {y.data, uv.data, nullptr};
      f.view.strides = {w, w, 0};
      break;
    }
    case PixelFormat::kYUY2: {
      cv::Mat m(h, 2 * w, CV_8UC1);
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w / 2; ++c) {
          uint8_t* p = m.ptr<uint8_t>(r) + 4 * c;
          p[0] = Y[r * w + 2 * c];
          p[1] = U[(r / 2) * (w / 2) + c];
          p[2] = Y[r * w + 2 * c + 1];
          p[3] = V[(r / 2) * (w / 2) + c];
        }
      f.planes = {m};
      f.view.planes = {m.data, nullptr, nullptr};
      f.view.strides = {2 * w, 0, 0};
      break;
    }
    default:
      packed(cv::COLOR_BGR2BGRA);
      f.view.format = PixelFormat::kBGRx;
      break;
  }
  return f;
}

const PixelFormat kFormats[] = {PixelFormat::kRGB,  PixelFormat::kBGRx, PixelFormat::kI420,
                                PixelFormat::kNV12, PixelFormat::kYUY2, PixelFormat::kGray8};

// range(0): format index; range(1): 0 = the paper's grey threshold (simple
// scene), 1 = difference against the empty belt (realistic scene).
void BM_Segment(benchmark::State& state) {
  const PixelFormat format = kFormats[state.range(0)];
  const bool background = state.range(1) != 0;
  const double scale = state.range(2) / 100.0;
  const Frame frame = MakeFrame(BallFrameBGR(0), format, scale);
  Segmenter seg;
  if (background) {
    cv::Mat belt = BeltFrameBGR(0);
    if (scale != 1.0) cv::resize(belt, belt, cv::Size(), scale, scale, cv::INTER_LINEAR);
    seg.SetBackground(belt);
  }
  SegmentResult r = seg.Segment(frame.view);  // warm: the working images
  for (auto _ : state) {
    r = seg.Segment(frame.view);
    benchmark::DoNotOptimize(r.area);
  }
  state.SetLabel(PixelFormatName(format));
  state.counters["area"] = r.area;
  state.counters["ms/frame"] = benchmark::Counter(
      state.iterations() * 1e-3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The same through Segment(frame, mask_out), the mask written into a
// caller's image with a padded stride (as into a GStreamer output buffer):
// the element's path, without the copy of the returned mask.
void BM_SegmentInto(benchmark::State& state) {
  const PixelFormat format = kFormats[state.range(0)];
  const bool background = state.range(1) != 0;
  const Frame frame = MakeFrame(BallFrameBGR(0), format);
  Segmenter seg;
  if (background) seg.SetBackground(BeltFrameBGR(0));
  cv::Mat buffer(frame.view.height, frame.view.width + 64, CV_8UC1);
  cv::Mat out = buffer.colRange(0, frame.view.width);
  SegmentResult r = seg.Segment(frame.view, &out);
  for (auto _ : state) {
    r = seg.Segment(frame.view, &out);
    benchmark::DoNotOptimize(r.area);
  }
  state.SetLabel(PixelFormatName(format));
  state.counters["area"] = r.area;
}

// The parts: grey extraction alone.
void BM_GreyFromImage(benchmark::State& state) {
  const PixelFormat format = kFormats[state.range(0)];
  const Frame frame = MakeFrame(BallFrameBGR(0), format);
  for (auto _ : state) benchmark::DoNotOptimize(GreyFromImage(frame.view));
  state.SetLabel(PixelFormatName(format));
}

// The grey path's blur with its histogram on the ball frame's luma (camera
// noise included); range(0): 1 = AVX2 where the CPU has it, 0 = SSE2.
void BM_GaussianBlur5(benchmark::State& state) {
  const Frame frame = MakeFrame(BallFrameBGR(0), PixelFormat::kGray8);
  const cv::Mat grey = GreyFromImage(frame.view);
  cv::Mat smooth;
  std::array<double, 256> hist;
  std::vector<uint16_t> rows;
  const ScopedCpuPathLimit limit(state.range(0) != 0 ? CpuPathLimit() : CpuPath::kScalar);
  for (auto _ : state) {
    GaussianBlur5WithHistogram(grey, &smooth, &hist, &rows);
    benchmark::DoNotOptimize(hist.data());
  }
}

void BM_OpenClose(benchmark::State& state) {
  Segmenter seg;
  const Frame frame = MakeFrame(BallFrameBGR(0), PixelFormat::kGray8);
  const cv::Mat mask = seg.Segment(frame.view).mask;
  cv::Mat work;
  for (auto _ : state) {
    mask.copyTo(work);
    OpenClose(&work, 5, 5);
  }
}

// The background difference's hysteresis alone, on evidence like its own:
// the ball frame's luma brightening over the empty belt's, in the work
// region and at the two levels the segmenter picks for that frame (BGRx).
void BM_Hysteresis(benchmark::State& state) {
  Segmenter seg;
  seg.SetBackground(BeltFrameBGR(0));
  const Frame frame = MakeFrame(BallFrameBGR(0), PixelFormat::kBGRx);
  const SegmentResult r = seg.Segment(frame.view);
  cv::Mat ball, belt;
  cv::cvtColor(BallFrameBGR(0), ball, cv::COLOR_BGR2GRAY);
  cv::cvtColor(BeltFrameBGR(0), belt, cv::COLOR_BGR2GRAY);
  cv::Mat evidence;
  cv::subtract(ball(r.work_region), belt(r.work_region), evidence, cv::noArray(), CV_32F);
  evidence = cv::max(evidence, 0.0);
  HysteresisBuffers buffers;
  cv::Mat out;
  for (auto _ : state) {
    Hysteresis(evidence, static_cast<float>(r.weak_threshold), static_cast<float>(r.threshold),
               &buffers, &out);
    benchmark::DoNotOptimize(out.data);
  }
  state.counters["region_px"] = static_cast<double>(r.work_region.area());
  state.counters["mask_px"] = cv::countNonZero(out);
}

// Soft edges on top of the background difference (BGRx), and the sub-pixel
// view mcvolume would build from such a mask: range(0) = factor.
void BM_SegmentSoftEdges(benchmark::State& state) {
  const Frame frame = MakeFrame(BallFrameBGR(0), PixelFormat::kBGRx);
  SegmentParams params;
  params.soft_edges = true;
  Segmenter seg(params);
  seg.SetBackground(BeltFrameBGR(0));
  SegmentResult r = seg.Segment(frame.view);
  for (auto _ : state) {
    r = seg.Segment(frame.view);
    benchmark::DoNotOptimize(r.area);
  }
}

void BM_SubpixelView(benchmark::State& state) {
  SegmentParams params;
  params.soft_edges = true;
  Segmenter seg(params);
  seg.SetBackground(BeltFrameBGR(0));
  const View soft{ScaledRig(1.0)[0],
                  seg.Segment(MakeFrame(BallFrameBGR(0), PixelFormat::kBGRx).view).mask};
  const int factor = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const View fine = SubpixelView(soft, factor);
    benchmark::DoNotOptimize(fine.mask.data);
  }
  state.SetLabel("factor " + std::to_string(factor));
}

BENCHMARK(BM_SegmentSoftEdges)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SubpixelView)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Segment)
    ->ArgNames({"format", "background", "scale%"})
    ->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1}, {100}})
    ->Args({1, 1, 50})
    ->Args({1, 1, 150})
    ->Args({1, 1, 200})
    ->Args({2, 1, 50})
    ->Args({2, 1, 150})
    ->Args({2, 1, 200})
    ->Unit(benchmark::kMillisecond);
// The same frames with the CPU column counting every thread of the process:
// work OpenCV hands to its worker threads (and their spinning) shows here,
// not in BM_Segment's thread time.
BENCHMARK(BM_Segment)
    ->Name("BM_SegmentProcessCPU")
    ->ArgNames({"format", "background", "scale%"})
    ->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1}, {100}})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SegmentInto)
    ->ArgNames({"format", "background"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GreyFromImage)->ArgNames({"format"})->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GaussianBlur5)->ArgNames({"avx2"})->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenClose)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hysteresis)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mcv::bench

BENCHMARK_MAIN();
