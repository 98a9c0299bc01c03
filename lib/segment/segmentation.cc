// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "segment/segmentation.h"

#include "core/mask_extent.h"
#include "core/measure.h"
#include "segment/grey_fast.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

namespace mcv {

namespace {

// Identifies the space of a frame's planes: chroma layout and, for YUV, the
// matrix (planes are always normalised to full range).
int SpaceKey(const ImageView& frame) {
  const int layout = static_cast<int>(ChromaLayoutOf(frame.format));
  const int matrix = IsYuv(frame.format) ? static_cast<int>(frame.yuv_matrix) : 0;
  return layout * 2 + matrix;
}

void BlurPlanes(Segmenter::Planes* planes, int blur, ChromaLayout layout) {
  const int k = OddKernel(blur);
  if (k == 0) return;
  cv::GaussianBlur(planes->y, planes->y, cv::Size(k, k), 0, 0, cv::BORDER_REPLICATE);
  if (!planes->has_chroma()) return;
  // Subsampled chroma: the same spatial extent is half as many samples.
  int kx = k, ky = k;
  if (layout == ChromaLayout::k420 || layout == ChromaLayout::k422) kx = OddKernel(k / 2);
  if (layout == ChromaLayout::k420) ky = OddKernel(k / 2);
  if (kx == 0 && ky == 0) return;
  const cv::Size ks(std::max(kx, 1), std::max(ky, 1));
  cv::GaussianBlur(planes->cb, planes->cb, ks, 0, 0, cv::BORDER_REPLICATE);
  cv::GaussianBlur(planes->cr, planes->cr, ks, 0, 0, cv::BORDER_REPLICATE);
}

// Median of frame / reference luma over well-lit reference pixels, sampled
// on a grid: the global gain of the belt (auto exposure, lamp drift). The
// object and its shadow are a minority of the frame and do not move the
// median much. Clamped to [0.5, 2]: beyond that the reference is not this
// scene.
double RobustGain(const cv::Mat& y, const cv::Mat& y_ref, std::vector<float>* buffer) {
  constexpr float kMinRef = 8.0f;  // black walls say nothing about the gain
  std::vector<float>& ratios = *buffer;
  ratios.clear();
  for (int r = 0; r < y.rows; r += 3) {
    const float* a = y.ptr<float>(r);
    const float* b = y_ref.ptr<float>(r);
    for (int c = 0; c < y.cols; c += 3)
      if (b[c] >= kMinRef) ratios.push_back(a[c] / b[c]);
  }
  if (ratios.size() < 16) return 1.0;
  auto mid = ratios.begin() + ratios.size() / 2;
  std::nth_element(ratios.begin(), mid, ratios.end());
  return std::clamp(static_cast<double>(*mid), 0.5, 2.0);
}

// The change search: a sample every kGridStep pixels each way; a change is
// kChangeSigmas times the samples' noise; the region is padded by kRegionPad
// pixels (plus the blur and edge windows) of belt.
constexpr int kGridStep = 8;
constexpr float kChangeSigmas = 5.0f;
constexpr int kRegionPad = 16;

// The per-pixel arithmetic of the background difference, one row at a time,
// four pixels at a time with SSE2 (part of every x86-64 CPU): the same IEEE
// operations in the same order as the scalar expressions, with min/max
// operands ordered so that they select what std::min/std::max/std::clamp
// select (also for -0 and NaN), so every lane equals the scalar result.
// Neither side uses a fused multiply-add (the baseline x86-64 target has
// none). The noise samples recompute the scalar expressions where taken.
#if defined(__SSE2__)
#define MCV_SSE2_ROWS 1
#endif

inline float EvidenceLumaAt(float y, float yb, float gain, float flip) {
  const float d = y - gain * yb;
  return std::max(flip * d, 0.0f);
}

void EvidenceLumaRow(const float* y, const float* yb, float gain, float flip, int n, float* e) {
  int c = 0;
#ifdef MCV_SSE2_ROWS
  const __m128 g = _mm_set1_ps(gain), f = _mm_set1_ps(flip), zero = _mm_setzero_ps();
  for (; c + 4 <= n; c += 4) {
    const __m128 d = _mm_sub_ps(_mm_loadu_ps(y + c), _mm_mul_ps(g, _mm_loadu_ps(yb + c)));
    // std::max(x, 0) = (0 > x) ? 0 : x = _mm_max_ps(0, x).
    _mm_storeu_ps(e + c, _mm_max_ps(zero, _mm_mul_ps(f, d)));
  }
#endif
  for (; c < n; ++c) e[c] = EvidenceLumaAt(y[c], yb[c], gain, flip);
}

struct ChromaResidual {
  float cb, cr;
};

// The frame's chroma less the belt's chroma scaled by the luma ratio.
inline ChromaResidual ChromaResidualAt(float y, float yb, float cb, float cr, float bcb, float bcr,
                                       float gain) {
  const float belt = gain * yb;
  const float ratio = std::clamp(y / std::max(belt, 1.0f), 0.0f, 1.0f) * gain;
  return {cb - ratio * bcb, cr - ratio * bcr};
}

// The length of the residual at every pixel of a row.
// The residual components go to rcb_out and rcr_out (for the noise samples).
void ChromaResidualRow(const float* y, const float* yb, const float* cb, const float* cr,
                       const float* bcb, const float* bcr, float gain, int n, float* out,
                       float* rcb_out, float* rcr_out) {
  int c = 0;
#ifdef MCV_SSE2_ROWS
  const __m128 g = _mm_set1_ps(gain), one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps();
  for (; c + 4 <= n; c += 4) {
    const __m128 belt = _mm_mul_ps(g, _mm_loadu_ps(yb + c));
    // std::max(belt, 1) = (1 > belt) ? 1 : belt; std::clamp(q, 0, 1) =
    // max(0, min(1, q)) with _mm_min_ps(1, q) = (1 < q) ? 1 : q.
    const __m128 q = _mm_div_ps(_mm_loadu_ps(y + c), _mm_max_ps(one, belt));
    const __m128 ratio = _mm_mul_ps(_mm_max_ps(zero, _mm_min_ps(one, q)), g);
    const __m128 rcb = _mm_sub_ps(_mm_loadu_ps(cb + c), _mm_mul_ps(ratio, _mm_loadu_ps(bcb + c)));
    const __m128 rcr = _mm_sub_ps(_mm_loadu_ps(cr + c), _mm_mul_ps(ratio, _mm_loadu_ps(bcr + c)));
    _mm_storeu_ps(rcb_out + c, rcb);
    _mm_storeu_ps(rcr_out + c, rcr);
    _mm_storeu_ps(out + c, _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(rcb, rcb), _mm_mul_ps(rcr, rcr))));
  }
#endif
  for (; c < n; ++c) {
    const ChromaResidual res = ChromaResidualAt(y[c], yb[c], cb[c], cr[c], bcb[c], bcr[c], gain);
    rcb_out[c] = res.cb;
    rcr_out[c] = res.cr;
    out[c] = std::sqrt(res.cb * res.cb + res.cr * res.cr);
  }
}

// ev = std::max(el, ec), and the evidence histogram of the row (levels
// rounded, 255 and above in the last bin).
void EvidenceMaxRow(const float* el, const float* ec, int n, float* ev, LevelCounts* counts) {
  int c = 0;
#ifdef MCV_SSE2_ROWS
  const __m128 top = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f);
  alignas(16) int32_t bins[4];
  for (; c + 4 <= n; c += 4) {
    // std::max(el, ec) = (el < ec) ? ec : el = _mm_max_ps(ec, el); ec may be
    // el itself (no chroma).
    const __m128 v = _mm_max_ps(_mm_loadu_ps(ec + c), _mm_loadu_ps(el + c));
    _mm_storeu_ps(ev + c, v);
    // std::min(v, 255) = (255 < v) ? 255 : v = _mm_min_ps(255, v); the
    // conversion truncates as static_cast<int> does.
    _mm_store_si128(reinterpret_cast<__m128i*>(bins),
                    _mm_cvttps_epi32(_mm_add_ps(_mm_min_ps(top, v), half)));
    ++counts->t[0][bins[0]];
    ++counts->t[1][bins[1]];
    ++counts->t[2][bins[2]];
    ++counts->t[3][bins[3]];
  }
#endif
  for (; c < n; ++c) {
    ev[c] = std::max(el[c], ec[c]);
    ++counts->t[0][static_cast<int>(std::min(ev[c], 255.0f) + 0.5f)];
  }
}

// Calls fn(c) for c = 0, step, 2 step, ... < n whose pixel (c * csx, row)
// lies outside `core` (empty: everywhere), the belt around the change.
template <typename Fn>
void ForBeltSamples(const cv::Rect& core, int row, int csx, int n, int step, Fn fn) {
  if (core.empty() || row < core.y || row >= core.y + core.height) {
    for (int c = 0; c < n; c += step) fn(c);
    return;
  }
  // Inside the core's rows: c * csx in [core.x, core.x + core.width) is out.
  const int lo = (core.x + csx - 1) / csx, hi = (core.x + core.width + csx - 1) / csx;
  int c = 0;
  for (; c < n && c < lo; c += step) fn(c);
  for (c = (hi + step - 1) / step * step; c < n; c += step) fn(c);
}

// Quantisation alone gives a difference of two 8-bit images a std of about
// 0.4 levels; below this the measured noise is not trusted.
constexpr double kMinNoiseSigma = 0.5;
// The smallest spread of the denoised evidence trusted (noise-aware mode).
constexpr double kMinDenoisedSpread = 0.1;

void FillStats(SegmentResult* result) {
  result->area = cv::countNonZero(result->mask);
  result->bbox = result->area > 0 ? MaskBoundingRect(result->mask) : cv::Rect();
  result->touches_border = TouchesBorder(result->mask);
}

void PostProcess(const SegmentParams& params, cv::Mat* mask) {
  OpenClose(mask, params.open, params.close);
  if (params.keep_largest) KeepLargestComponent(mask);
  if (params.fill_holes) FillHoles(mask);
}

double PickThreshold(const SegmentParams& params, const std::array<double, 256>& histogram) {
  switch (params.method) {
    case ThresholdMethod::kOtsu: return OtsuThreshold(histogram);
    case ThresholdMethod::kFixed: return params.threshold;
    default: return IterativeThreshold(histogram);
  }
}

}  // namespace

Segmenter::Segmenter(const SegmentParams& params) : params_(params) {}

void Segmenter::SetBackground(const cv::Mat& background_bgr) {
  if (background_bgr.empty() ||
      (background_bgr.type() != CV_8UC1 && background_bgr.type() != CV_8UC3))
    throw std::invalid_argument("Segmenter::SetBackground: expected an 8-bit grey or BGR image");
  background_image_ = background_bgr.clone();
  learned_ = Planes();
  learn_remaining_ = 0;
  cached_key_ = -1;
}

void Segmenter::LoadBackground(const std::string& path) {
  // Say why a missing or unreadable file fails (and keep OpenCV's own
  // warning off the console), before trying to decode it.
  std::ifstream probe(path, std::ios::binary);
  if (!probe)
    throw std::runtime_error("cannot open background image '" + path +
                             "': " + std::strerror(errno));
  probe.close();
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty())
    throw std::runtime_error("cannot decode background image '" + path +
                             "' (not an image OpenCV can read)");
  SetBackground(image);
}

void Segmenter::LearnBackground(int frames) {
  learn_sum_ = Planes();
  learn_total_ = 0;
  learn_remaining_ = std::max(frames, 0);
  if (learn_remaining_ > 0) {
    background_image_.release();
    learned_ = Planes();
    cached_key_ = -1;
  }
}

void Segmenter::ClearBackground() {
  background_image_.release();
  learned_ = Planes();
  learn_sum_ = Planes();
  learn_total_ = 0;
  learn_remaining_ = 0;
  cached_key_ = -1;
}

Segmenter::Planes Segmenter::PlanesFromImage(const ImageView& frame) {
  Planes p;
  YCbCrPlanesInto(frame, &p);
  return p;
}

// The reference's luma and chroma at FindChange's grid samples (cell
// centres every kGridStep pixels; chroma from its own, possibly subsampled,
// planes), three floats per sample.
void Segmenter::SampleReference(const Planes& p, int chroma_layout) {
  const ChromaLayout layout = static_cast<ChromaLayout>(chroma_layout);
  const int gw = p.y.cols / kGridStep, gh = p.y.rows / kGridStep;
  if (gw < 8 || gh < 8) {
    grid_bg_.release();
    return;
  }
  const bool chroma = layout != ChromaLayout::kNone && p.has_chroma();
  const int csx = layout == ChromaLayout::kFull ? 1 : 2;
  const int csy = layout == ChromaLayout::k420 ? 2 : 1;
  grid_bg_.create(gh, 3 * gw, CV_32F);
  for (int j = 0; j < gh; ++j) {
    const int r = j * kGridStep + kGridStep / 2;
    float* gb = grid_bg_.ptr<float>(j);
    for (int i = 0; i < gw; ++i) {
      const int c = i * kGridStep + kGridStep / 2;
      gb[3 * i] = p.y.ptr<float>(r)[c];
      gb[3 * i + 1] = chroma ? p.cb.ptr<float>(r / csy)[c / csx] : 0.0f;
      gb[3 * i + 2] = chroma ? p.cr.ptr<float>(r / csy)[c / csx] : 0.0f;
    }
  }
}

const Segmenter::Planes& Segmenter::BackgroundFor(const ImageView& frame) {
  const int key = SpaceKey(frame);
  const int blur = OddKernel(params_.blur);
  if (cached_key_ == key && cached_blur_ == blur && cached_.valid()) return cached_;
  const ChromaLayout layout = ChromaLayoutOf(frame.format);
  Planes p;
  if (learned_.valid()) {
    if (learned_key_ != key)
      throw std::invalid_argument(std::string("segmentation: the background was learned from "
                                              "frames of another layout than ") +
                                  PixelFormatName(frame.format));
    p.y = learned_.y.clone();
    if (learned_.has_chroma()) {
      p.cb = learned_.cb.clone();
      p.cr = learned_.cr.clone();
    }
  } else {
    const cv::Mat& image = background_image_;
    if (layout == ChromaLayout::kNone) {
      cv::Mat grey = image;
      if (image.channels() == 3) grey = GreyFromImage(ImageView::FromMat(image));
      grey.convertTo(p.y, CV_32F);
    } else if (image.channels() == 1) {
      // A grey reference: assume a neutral belt.
      image.convertTo(p.y, CV_32F);
      const cv::Size cs = ChromaSize(layout, image.cols, image.rows);
      p.cb = cv::Mat::zeros(cs, CV_32F);
      p.cr = cv::Mat::zeros(cs, CV_32F);
    } else {
      const YuvMatrix matrix = IsYuv(frame.format) ? frame.yuv_matrix : YuvMatrix::kBT601;
      YCbCrFromRgb(image, RgbLayoutOf(PixelFormat::kBGR), matrix, &p.y, &p.cb, &p.cr);
      const cv::Size cs = ChromaSize(layout, image.cols, image.rows);
      if (cs != p.cb.size()) {
        cv::resize(p.cb, p.cb, cs, 0, 0, cv::INTER_AREA);
        cv::resize(p.cr, p.cr, cs, 0, 0, cv::INTER_AREA);
      }
    }
  }
  // FindChange compares raw frame samples with these, so they are taken
  // before the blur: against the blurred reference every sharp edge of the
  // empty scene (the belt's sides, a wall) would differ by more than the
  // noise and stretch the changed region across the frame.
  SampleReference(p, static_cast<int>(layout));
  BlurPlanes(&p, blur, layout);
  if (p.has_chroma() && p.cb.size() != p.y.size())
    cv::resize(p.y, cached_y_small_, p.cb.size(), 0, 0, cv::INTER_AREA);
  cached_ = p;
  cached_key_ = key;
  cached_blur_ = blur;
  return cached_;
}

SegmentResult Segmenter::Segment(const ImageView& frame) {
  CheckFrame(frame);
  cv::Mat mask(frame.height, frame.width, CV_8UC1);
  return SegmentInto(frame, &mask);
}

SegmentResult Segmenter::Segment(const ImageView& frame, cv::Mat* mask_out) {
  CheckFrame(frame);
  if (!mask_out) throw std::invalid_argument("Segmenter::Segment: mask_out is null");
  if (mask_out->type() != CV_8UC1)
    throw std::invalid_argument("Segmenter::Segment: mask_out must be CV_8UC1");
  if (mask_out->cols != frame.width || mask_out->rows != frame.height)
    throw std::invalid_argument("Segmenter::Segment: mask_out is " +
                                std::to_string(mask_out->cols) + "x" +
                                std::to_string(mask_out->rows) + " but the frame is " +
                                std::to_string(frame.width) + "x" + std::to_string(frame.height));
  // A header of its own onto the caller's pixels: were mask_out a submatrix,
  // OpenCV's filters would read the caller's pixels around it at the image
  // edge instead of treating it as the whole image (as a fresh mask is).
  cv::Mat out(mask_out->rows, mask_out->cols, CV_8UC1, mask_out->data, mask_out->step[0]);
  return SegmentInto(frame, &out);
}

SegmentResult Segmenter::SegmentInto(const ImageView& frame, cv::Mat* out) {
  if (learn_remaining_ > 0) {
    Planes p = PlanesFromImage(frame);
    if (learn_total_ == 0) {
      learn_sum_ = p;
      learn_sum_.y = p.y.clone();
      if (p.has_chroma()) {
        learn_sum_.cb = p.cb.clone();
        learn_sum_.cr = p.cr.clone();
      }
      learned_key_ = SpaceKey(frame);
    } else {
      if (SpaceKey(frame) != learned_key_ || p.y.size() != learn_sum_.y.size())
        throw std::invalid_argument(
            "segmentation: frame format or size changed while learning "
            "the background");
      learn_sum_.y += p.y;
      if (p.has_chroma()) {
        learn_sum_.cb += p.cb;
        learn_sum_.cr += p.cr;
      }
    }
    ++learn_total_;
    --learn_remaining_;
    if (learn_remaining_ == 0) {
      const double scale = 1.0 / learn_total_;
      learned_.y = learn_sum_.y * scale;
      if (learn_sum_.has_chroma()) {
        learned_.cb = learn_sum_.cb * scale;
        learned_.cr = learn_sum_.cr * scale;
      }
      learn_sum_ = Planes();
      cached_key_ = -1;
    }
    SegmentResult result;
    out->setTo(0);
    result.mask = *out;
    return result;
  }
  return has_background() ? SegmentDifference(frame, out) : SegmentGrey(frame, out);
}

SegmentResult Segmenter::SegmentGrey(const ImageView& frame, cv::Mat* out) {
  cv::Mat grey = GreyFromImage(frame);
  const int k = OddKernel(params_.blur);
  // The default 5x5 blur on the calling thread with the histogram counted
  // in its output pass (bit for bit OpenCV's, tests/segment); other sizes
  // through OpenCV.
  std::array<double, 256> histogram;
  cv::Mat smooth;
  if (k == 5) {
    GaussianBlur5WithHistogram(grey, &smooth_, &histogram, &blur_rows_);
    smooth = smooth_;
  } else {
    if (k > 0) cv::GaussianBlur(grey, smooth, cv::Size(k, k), 0, 0, cv::BORDER_REPLICATE);
    else smooth = grey;
    histogram = Histogram(smooth);
  }
  SegmentResult result;
  result.threshold = PickThreshold(params_, histogram);
  // Foreground is > T (or <= T inverted); grey levels are integers.
  const double level = std::floor(result.threshold);
  ThresholdInto(smooth, static_cast<int>(std::clamp(level, -1.0, 255.0)), params_.invert, out);
  result.mask = *out;
  // Opening and closing only around the silhouettes: in the bounding box of
  // the thresholded pixels grown by what the four passes can reach, every
  // pass sees exactly the pixels (all belt beyond the box) it sees on the
  // whole frame, so the mask is the same (a unit test compares the two).
  const cv::Rect box = MaskBoundingRect(result.mask);
  if (box.empty()) {
    FillStats(&result);
    return result;
  }
  cv::Mat roi = result.mask(MorphologyRegion(box, params_.open, params_.close, result.mask.size()));
  OpenClose(&roi, params_.open, params_.close);
  if (params_.keep_largest) KeepLargestComponent(&result.mask);
  if (params_.fill_holes) FillHoles(&result.mask);
  FillStats(&result);
  return result;
}

SegmentResult Segmenter::SegmentDifference(const ImageView& frame, cv::Mat* out) {
  const Planes& bg = BackgroundFor(frame);
  if (bg.y.cols != frame.width || bg.y.rows != frame.height)
    throw std::invalid_argument("segmentation: the background is " + std::to_string(bg.y.cols) +
                                "x" + std::to_string(bg.y.rows) + " but the frame is " +
                                std::to_string(frame.width) + "x" + std::to_string(frame.height));
  const ChromaLayout layout = ChromaLayoutOf(frame.format);
  const cv::Rect whole(0, 0, frame.width, frame.height);
  cv::Rect core, crop = whole;
  float gain = 1.0f;
  const ChangeResult change = FindChange(frame, &gain, &core);
  if (change == ChangeResult::kNone) {
    SegmentResult result;
    out->setTo(0);
    result.mask = *out;
    result.belt_gain = gain;
    return result;
  }
  if (change == ChangeResult::kRegion) {
    // The full-resolution work in the changed region, padded so the blur,
    // the edge windows and the morphology see belt around it, and a ring
    // of belt beyond the change for the noise measurement; aligned to the
    // chroma subsampling.
    const int pad = kRegionPad + 2 * std::max(3, OddKernel(params_.blur)) +
                    std::max(params_.open, params_.close);
    crop = core;
    crop -= cv::Point(pad, pad);
    crop += cv::Size(2 * pad, 2 * pad);
    crop.x &= ~1;
    crop.y &= ~1;
    crop.width = (crop.width + 1) & ~1;
    crop.height = (crop.height + 1) & ~1;
    crop &= whole;
    // Too much of the frame changed (or too little belt is left around it
    // to measure the noise): the whole frame, as without the region.
    if (crop.area() > whole.area() / 2) crop = whole;
  }
  if (crop == whole) core = cv::Rect();
  else core -= crop.tl();
  return SegmentRegion(frame, bg, static_cast<int>(layout), crop, core,
                       change == ChangeResult::kWhole ? -1.0f : gain, out);
}

// Which part of the frame differs from the reference, on a grid every
// kGridStep pixels: a sample changed when its luma (after the belt's gain)
// or a chroma component differs by more than kChangeSigmas times the
// samples' own robust spread, and counts when another changed sample is
// among its 8 neighbours (a lone one is noise). Shadows count too: this only
// bounds the work; the segmentation proper decides what is object.
Segmenter::ChangeResult Segmenter::FindChange(const ImageView& frame, float* gain, cv::Rect* core) {
  const int w = frame.width, h = frame.height;
  const int gw = w / kGridStep, gh = h / kGridStep;
  if (gw < 8 || gh < 8) return ChangeResult::kWhole;
  const ChromaLayout layout = ChromaLayoutOf(frame.format);
  const bool chroma = layout != ChromaLayout::kNone;
  grid_.create(gh, 3 * gw, CV_32F);  // per sample: luma frame, luma reference, chroma distance
  ratios_.clear();
  const bool full = frame.yuv_full_range;
  const float ys = full ? 1.0f : 255.0f / 219.0f, yo = full ? 0.0f : -16.0f * ys;
  const float cscale = full ? 1.0f : 255.0f / 224.0f;
  const RgbLayout l = RgbLayoutOf(frame.format);
  const LumaWeights wt = WeightsOf(YuvMatrix::kBT601);
  const float kr = static_cast<float>(wt.kr), kb = static_cast<float>(wt.kb), kg = 1 - kr - kb;
  const float sb = 1.0f / (2.0f * (1.0f - kb)), sr = 1.0f / (2.0f * (1.0f - kr));
  // The unblurred reference at the samples, taken with the reference
  // (BackgroundFor); a reference of another size gives none.
  if (grid_bg_.rows != gh || grid_bg_.cols != 3 * gw) return ChangeResult::kWhole;
  QuarterCounts hist_y{}, hist_c{};
  for (int j = 0; j < gh; ++j) {
    const int r = j * kGridStep + kGridStep / 2;
    float* g = grid_.ptr<float>(j);
    const float* gb = grid_bg_.ptr<float>(j);
    for (int i = 0; i < gw; ++i) {
      const int c = i * kGridStep + kGridStep / 2;
      float Y = 0, Cb = 0, Cr = 0;
      const uint8_t* row0 = frame.planes[0] + static_cast<size_t>(r) * frame.strides[0];
      switch (frame.format) {
        case PixelFormat::kGray8: Y = row0[c]; break;
        case PixelFormat::kI420: {
          Y = row0[c] * ys + yo;
          const int cr_ = r / 2, cc = c / 2;
          Cb = (frame.planes[1][static_cast<size_t>(cr_) * frame.strides[1] + cc] - 128.0f) *
               cscale;
          Cr = (frame.planes[2][static_cast<size_t>(cr_) * frame.strides[2] + cc] - 128.0f) *
               cscale;
          break;
        }
        case PixelFormat::kNV12: {
          Y = row0[c] * ys + yo;
          const uint8_t* uv = frame.planes[1] + static_cast<size_t>(r / 2) * frame.strides[1];
          Cb = (uv[2 * (c / 2)] - 128.0f) * cscale;
          Cr = (uv[2 * (c / 2) + 1] - 128.0f) * cscale;
          break;
        }
        case PixelFormat::kYUY2: {
          Y = row0[2 * c] * ys + yo;
          Cb = (row0[4 * (c / 2) + 1] - 128.0f) * cscale;
          Cr = (row0[4 * (c / 2) + 3] - 128.0f) * cscale;
          break;
        }
        default: {
          const uint8_t* px = row0 + l.channels * c;
          const float R = px[l.r], G = px[l.g], B = px[l.b];
          Y = kr * R + kg * G + kb * B;
          Cb = (B - Y) * sb;
          Cr = (R - Y) * sr;
          break;
        }
      }
      const float yb = gb[3 * i];
      g[3 * i] = Y;
      g[3 * i + 1] = yb;
      if (yb >= 8.0f && (i + j) % 2 == 0) ratios_.push_back(Y / yb);
      if (chroma) {
        const float dcb = Cb - gb[3 * i + 1], dcr = Cr - gb[3 * i + 2];
        g[3 * i + 2] = std::max(std::abs(dcb), std::abs(dcr));
        AddQuarter(dcb, &hist_c);
      } else {
        g[3 * i + 2] = 0;
      }
    }
  }
  if (ratios_.size() >= 16) {
    auto mid = ratios_.begin() + ratios_.size() / 2;
    std::nth_element(ratios_.begin(), mid, ratios_.end());
    *gain = std::clamp(*mid, 0.5f, 2.0f);
  }
  for (int j = 0; j < gh; ++j) {
    const float* g = grid_.ptr<float>(j);
    for (int i = 0; i < gw; ++i) AddQuarter(g[3 * i] - *gain * g[3 * i + 1], &hist_y);
  }
  const float sigma_y = static_cast<float>(std::max(QuarterSigma(hist_y), kMinNoiseSigma));
  const float sigma_c = static_cast<float>(std::max(QuarterSigma(hist_c), kMinNoiseSigma));
  changed_.create(gh, gw, CV_8UC1);
  for (int j = 0; j < gh; ++j) {
    const float* g = grid_.ptr<float>(j);
    uint8_t* o = changed_.ptr<uint8_t>(j);
    for (int i = 0; i < gw; ++i)
      o[i] = std::abs(g[3 * i] - *gain * g[3 * i + 1]) > kChangeSigmas * sigma_y ||
             g[3 * i + 2] > kChangeSigmas * sigma_c;
  }
  int x0 = gw, y0 = gh, x1 = -1, y1 = -1;
  for (int j = 0; j < gh; ++j) {
    const uint8_t* o = changed_.ptr<uint8_t>(j);
    for (int i = 0; i < gw; ++i) {
      if (!o[i]) continue;
      bool neighbour = false;
      for (int dj = -1; dj <= 1 && !neighbour; ++dj) {
        const int jj = j + dj;
        if (jj < 0 || jj >= gh) continue;
        const uint8_t* on = changed_.ptr<uint8_t>(jj);
        for (int di = -1; di <= 1 && !neighbour; ++di) {
          const int ii = i + di;
          if ((di || dj) && ii >= 0 && ii < gw && on[ii]) neighbour = true;
        }
      }
      if (!neighbour) continue;
      x0 = std::min(x0, i), x1 = std::max(x1, i), y0 = std::min(y0, j), y1 = std::max(y1, j);
    }
  }
  if (x1 < 0) return ChangeResult::kNone;
  // Samples are cell centres: the change reaches up to a cell beyond them.
  *core = cv::Rect(x0 * kGridStep - kGridStep / 2, y0 * kGridStep - kGridStep / 2,
                   (x1 - x0 + 2) * kGridStep, (y1 - y0 + 2) * kGridStep) &
          cv::Rect(0, 0, w, h);
  return ChangeResult::kRegion;
}

// Noise-aware mode: the weak decision also on a denoised evidence. With
// the frame's noise (measured_sigma, the luma difference's robust std after
// the blur) above what the clean 8-bit images give (kMinNoiseSigma), the
// evidence is smoothed further, by the Gaussian that brings its noise back
// to that level (the noise of white noise smoothed in 2-D falls as 1 / the
// total smoothing scale). A pixel is then a candidate when its own evidence
// is above `weak`, or the denoised one is above the belt's: its median plus
// noise_factor times its spread above the median (q84 - q50), both on the
// belt samples around the change. A weak but extended part (a dark
// underside) stands out of the denoised noise where single pixels do not.
// Writes decision_ (the evidence, with such pixels raised just above
// `weak`, and kept below `strong`, so they never seed); false when the
// noise needs no smoothing.
bool Segmenter::NoiseAwareDecision(const cv::Rect& core, double measured_sigma, double weak,
                                   double strong) {
  if (!(measured_sigma > kMinNoiseSigma)) return false;
  const int k = OddKernel(params_.blur);
  const double blur_sigma = k > 0 ? 0.3 * ((k - 1) * 0.5 - 1) + 0.8 : 0.5;
  const double total = blur_sigma * measured_sigma / kMinNoiseSigma;
  const double extra = std::sqrt(total * total - blur_sigma * blur_sigma);
  // Evidence above `weak` is a candidate by itself; clamped there, a bright
  // part cannot spread its evidence across the outline into the belt.
  cv::min(evidence_, weak, smooth_evidence_);
  cv::GaussianBlur(smooth_evidence_, smooth_evidence_, cv::Size(), extra, extra,
                   cv::BORDER_REPLICATE);
  samples_.clear();
  for (int r = 0; r < smooth_evidence_.rows; r += 2) {
    const float* e = smooth_evidence_.ptr<float>(r);
    ForBeltSamples(core, r, 1, smooth_evidence_.cols, 2, [&](int c) { samples_.push_back(e[c]); });
  }
  if (samples_.size() < 64) return false;
  auto quantile = [&](double q) {
    auto at = samples_.begin() + static_cast<std::ptrdiff_t>(q * (samples_.size() - 1));
    std::nth_element(samples_.begin(), at, samples_.end());
    return static_cast<double>(*at);
  };
  const double median = quantile(0.5), upper = quantile(0.8413);
  const float level = static_cast<float>(median + params_.noise_factor *
                                                      std::max(upper - median, kMinDenoisedSpread));
  const float raised = std::nextafter(static_cast<float>(weak), std::numeric_limits<float>::max());
  const float ceiling = std::min(raised, static_cast<float>(strong));
  evidence_.copyTo(decision_);
  for (int r = 0; r < decision_.rows; ++r) {
    const float* se = smooth_evidence_.ptr<float>(r);
    float* d = decision_.ptr<float>(r);
    for (int c = 0; c < decision_.cols; ++c)
      if (se[c] > level && d[c] <= weak && d[c] > level) d[c] = ceiling;
  }
  return true;
}

// The background difference inside `crop` (frame coordinates); noise is
// measured in the crop outside `core` (crop coordinates; empty = all of it).
// gain < 0: measure the belt's gain here too.
SegmentResult Segmenter::SegmentRegion(const ImageView& full_frame, const Planes& full_bg,
                                       int chroma_layout, const cv::Rect& crop,
                                       const cv::Rect& core, float measured_gain, cv::Mat* out) {
  const ChromaLayout layout = static_cast<ChromaLayout>(chroma_layout);
  const int csx = layout == ChromaLayout::kFull ? 1 : 2;
  const int csy = layout == ChromaLayout::k420 ? 2 : 1;
  ImageView frame = full_frame;
  frame.width = crop.width;
  frame.height = crop.height;
  const int bpp = frame.format == PixelFormat::kGray8 || IsYuv(frame.format)
                      ? (frame.format == PixelFormat::kYUY2 ? 2 : 1)
                      : RgbLayoutOf(frame.format).channels;
  frame.planes[0] = full_frame.planes[0] + static_cast<size_t>(crop.y) * full_frame.strides[0] +
                    static_cast<size_t>(crop.x) * bpp;
  if (frame.format == PixelFormat::kI420) {
    for (int k = 1; k < 3; ++k)
      frame.planes[k] = full_frame.planes[k] +
                        static_cast<size_t>(crop.y / 2) * full_frame.strides[k] + crop.x / 2;
  } else if (frame.format == PixelFormat::kNV12) {
    frame.planes[1] = full_frame.planes[1] +
                      static_cast<size_t>(crop.y / 2) * full_frame.strides[1] + crop.x;
  }
  Planes bg;
  bg.y = full_bg.y(crop);
  cv::Rect ccrop(crop.x / csx, crop.y / csy, 0, 0);
  if (full_bg.has_chroma()) {
    const cv::Size cs = ChromaSize(layout, crop.width, crop.height);
    ccrop.width = cs.width;
    ccrop.height = cs.height;
    ccrop &= cv::Rect(0, 0, full_bg.cb.cols, full_bg.cb.rows);
    bg.cb = full_bg.cb(ccrop);
    bg.cr = full_bg.cr(ccrop);
  }
  YCbCrPlanesInto(frame, &work_);
  BlurPlanes(&work_, params_.blur, layout);
  const Planes& p = work_;
  const bool chroma = p.has_chroma();
  const cv::Size size = p.y.size();

  // Exposure and lighting drift scale the whole belt: measure that gain
  // where the belt is, and compare against the belt as it looks now.
  const float gain = measured_gain >= 0 ? measured_gain
                                        : static_cast<float>(RobustGain(p.y, bg.y, &ratios_));

  // Luma evidence: brightening (a shadow never brightens the belt). Without
  // chroma a darkening cannot be told from a shadow, so it never counts:
  // grey frames see only objects brighter than the belt, or with `invert`
  // only darker ones (shadows then count too).
  const float flip = !chroma && params_.invert ? -1.0f : 1.0f;
  QuarterCounts luma_hist{};
  e_luma_.create(size, CV_32F);
  for (int r = 0; r < size.height; ++r) {
    const float* y = p.y.ptr<float>(r);
    const float* yb = bg.y.ptr<float>(r);
    float* e = e_luma_.ptr<float>(r);
    EvidenceLumaRow(y, yb, gain, flip, size.width, e);
    // The noise samples: every other pixel of every other row, on the belt
    // (the same difference, recomputed only where sampled).
    if (r % 2 == 0)
      ForBeltSamples(core, r, 1, size.width, 2,
                     [&](int c) { AddQuarter(y[c] - gain * yb[c], &luma_hist); });
  }
  const double sigma_luma = std::max(QuarterSigma(luma_hist), kMinNoiseSigma);

  // Chroma evidence: what is left of the frame's chroma after removing the
  // belt's chroma scaled by the luma ratio (a shadow multiplies the belt's
  // RGB by a factor <= 1, which scales its centred chroma by the same
  // factor), at the chroma planes' own resolution; subsampled chroma is
  // compared there and only the small distance image is upsampled.
  if (chroma) {
    const cv::Size cs = p.cb.size();
    const cv::Mat* y_at_chroma = &p.y;
    const cv::Mat* yb_at_chroma = &bg.y;
    cv::Mat yb_small;
    if (cs != size) {
      cv::resize(p.y, y_small_, cs, 0, 0, cv::INTER_AREA);
      y_at_chroma = &y_small_;
      yb_small = cached_y_small_(ccrop);
      yb_at_chroma = &yb_small;
    }
    cv::Mat& distance = cs != size ? chroma_small_ : e_chroma_;
    distance.create(cs, CV_32F);
    QuarterCounts chroma_hist{};
    const int step = cs.area() > 200000 ? 2 : 1;
    for (int r = 0; r < cs.height; ++r) {
      const float* y = y_at_chroma->ptr<float>(r);
      const float* yb = yb_at_chroma->ptr<float>(r);
      const float* cb = p.cb.ptr<float>(r);
      const float* cr = p.cr.ptr<float>(r);
      const float* bcb = bg.cb.ptr<float>(r);
      const float* bcr = bg.cr.ptr<float>(r);
      residual_.resize(2 * static_cast<size_t>(cs.width));
      float* rcb = residual_.data();
      float* rcr = rcb + cs.width;
      ChromaResidualRow(y, yb, cb, cr, bcb, bcr, gain, cs.width, distance.ptr<float>(r), rcb, rcr);
      if (r % step == 0)
        ForBeltSamples(core, r * csy, csx, cs.width, step, [&](int c) {
          AddQuarter(rcb[c], &chroma_hist);
          AddQuarter(rcr[c], &chroma_hist);
        });
    }
    const double sigma_chroma = std::max(QuarterSigma(chroma_hist), kMinNoiseSigma);
    if (cs != size) cv::resize(chroma_small_, e_chroma_, size, 0, 0, cv::INTER_LINEAR);
    // In noise-equivalent luma levels, so one weak level serves both cues.
    e_chroma_ *= sigma_luma / sigma_chroma;
  } else {
    e_chroma_.release();
  }

  evidence_.create(size, CV_32F);
  // Integer counts (exact, as the double ones were), accumulated without a
  // floating-point add per pixel.
  LevelCounts evidence_counts;
  for (int r = 0; r < size.height; ++r) {
    const float* el = e_luma_.ptr<float>(r);
    const float* ec = chroma ? e_chroma_.ptr<float>(r) : nullptr;
    // Without chroma the evidence is the luma's: max(el, el) = el.
    EvidenceMaxRow(el, ec ? ec : el, size.width, evidence_.ptr<float>(r), &evidence_counts);
  }
  const std::array<double, 256> evidence_hist = evidence_counts.Histogram();

  SegmentResult result;
  result.noise_sigma = sigma_luma;
  result.belt_gain = gain;
  result.work_region = crop;
  double strong, weak;
  if (params_.method == ThresholdMethod::kFixed) {
    strong = weak = params_.threshold;
  } else {
    // Seeds must stand clearly out of the noise even when the automatic
    // threshold has only noise to split (an empty belt): twice the weak level.
    weak = params_.noise_factor * sigma_luma;
    strong = std::max(PickThreshold(params_, evidence_hist), 2.0 * weak);
  }
  result.threshold = strong;
  result.weak_threshold = weak;

  const bool region = crop.size() != full_bg.y.size();
  // The whole frame is worked on in the output itself; a region in a
  // buffer of its own (kept), then copied into the output.
  cv::Mat mask = region ? region_mask_ : *out;
  const cv::Mat* decision = &evidence_;
  if (params_.noise_aware && params_.method != ThresholdMethod::kFixed &&
      NoiseAwareDecision(core, QuarterSigma(luma_hist), weak, strong))
    decision = &decision_;
  Hysteresis(*decision, static_cast<float>(weak), static_cast<float>(strong), &hysteresis_, &mask);
  if (region) region_mask_ = mask;
  HalfCoverageEdges(e_luma_, e_chroma_, weak, params_.blur, &mask, &edge_work_);
  PostProcess(params_, &mask);
  if (region) {
    // keep_largest and fill_holes worked on the region: the belt outside it
    // has no object (nothing changed there) and reaches the image border
    // around it, unless the region touches the border itself.
    result.mask = *out;
    ZeroOutside(crop, &result.mask);
    mask.copyTo(result.mask(crop));
    // Statistics from the region (the rest is empty).
    result.area = cv::countNonZero(mask);
    result.bbox = result.area > 0 ? MaskBoundingRect(mask) + crop.tl() : cv::Rect();
    result.touches_border = TouchesBorder(result.mask);
  } else {
    result.mask = mask;
    FillStats(&result);
  }
  if (params_.soft_edges) {
    cv::Mat m = region ? result.mask(crop) : result.mask;
    SoftEdges(e_luma_, e_chroma_, weak, params_.blur, &m, &edge_work_);
  }
  return result;
}

}  // namespace mcv
