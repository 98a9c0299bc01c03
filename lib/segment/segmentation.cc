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
#include <stdexcept>
#include <vector>

namespace mcv {

namespace {

struct FormatName {
  PixelFormat format;
  const char* name;
};

constexpr FormatName kFormatNames[] = {
    {PixelFormat::kGray8, "GRAY8"}, {PixelFormat::kRGB, "RGB"},   {PixelFormat::kBGR, "BGR"},
    {PixelFormat::kRGBx, "RGBx"},   {PixelFormat::kBGRx, "BGRx"}, {PixelFormat::kxRGB, "xRGB"},
    {PixelFormat::kxBGR, "xBGR"},   {PixelFormat::kRGBA, "RGBA"}, {PixelFormat::kBGRA, "BGRA"},
    {PixelFormat::kI420, "I420"},   {PixelFormat::kNV12, "NV12"}, {PixelFormat::kYUY2, "YUY2"},
};

// Byte positions of R, G, B inside one pixel of an RGB-like format, and the
// pixel size in bytes.
struct RgbLayout {
  int channels;
  int r, g, b;
};

RgbLayout RgbLayoutOf(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRGB: return {3, 0, 1, 2};
    case PixelFormat::kBGR: return {3, 2, 1, 0};
    case PixelFormat::kRGBx:
    case PixelFormat::kRGBA: return {4, 0, 1, 2};
    case PixelFormat::kBGRx:
    case PixelFormat::kBGRA: return {4, 2, 1, 0};
    case PixelFormat::kxRGB: return {4, 1, 2, 3};
    case PixelFormat::kxBGR: return {4, 3, 2, 1};
    default: return {0, 0, 0, 0};
  }
}

// Luma/chroma weights of a YCbCr matrix: Y = kr R + (1 - kr - kb) G + kb B,
// Cb = (B - Y) / (2 (1 - kb)), Cr = (R - Y) / (2 (1 - kr)).
struct LumaWeights {
  double kr, kb;
};

LumaWeights WeightsOf(YuvMatrix matrix) {
  return matrix == YuvMatrix::kBT709 ? LumaWeights{0.2126, 0.0722} : LumaWeights{0.299, 0.114};
}

// How a format carries chroma: none, one sample per pixel (RGB), 2x2
// subsampled (I420, NV12), 2x1 subsampled (YUY2).
enum class ChromaLayout { kNone = 0, kFull = 1, k420 = 2, k422 = 3 };

ChromaLayout ChromaLayoutOf(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGray8: return ChromaLayout::kNone;
    case PixelFormat::kI420:
    case PixelFormat::kNV12: return ChromaLayout::k420;
    case PixelFormat::kYUY2: return ChromaLayout::k422;
    default: return ChromaLayout::kFull;
  }
}

cv::Size ChromaSize(ChromaLayout layout, int width, int height) {
  switch (layout) {
    case ChromaLayout::kFull: return {width, height};
    case ChromaLayout::k420: return {(width + 1) / 2, (height + 1) / 2};
    case ChromaLayout::k422: return {(width + 1) / 2, height};
    default: return {0, 0};
  }
}

// Identifies the space of a frame's planes: chroma layout and, for YUV, the
// matrix (planes are always normalised to full range).
int SpaceKey(const ImageView& frame) {
  const int layout = static_cast<int>(ChromaLayoutOf(frame.format));
  const int matrix = IsYuv(frame.format) ? static_cast<int>(frame.yuv_matrix) : 0;
  return layout * 2 + matrix;
}

cv::Mat Wrap(const ImageView& frame, int plane, int rows, int cols, int type) {
  if (!frame.planes[plane]) throw std::invalid_argument("segmentation: frame plane is missing");
  return cv::Mat(rows, cols, type, const_cast<uint8_t*>(frame.planes[plane]),
                 static_cast<size_t>(frame.strides[plane]));
}

void CheckFrame(const ImageView& frame) {
  if (frame.width <= 0 || frame.height <= 0)
    throw std::invalid_argument("segmentation: empty frame");
}

// Full-resolution Y, Cb, Cr (CV_32F, full range, chroma centred on 0) of
// BGR/RGB-like 8-bit pixels, with the given matrix.
void YCbCrFromRgb(const cv::Mat& pixels, const RgbLayout& layout, YuvMatrix matrix,
                  cv::Mat* y, cv::Mat* cb, cv::Mat* cr) {
  const LumaWeights w = WeightsOf(matrix);
  const double kg = 1.0 - w.kr - w.kb;
  cv::Mat m = cv::Mat::zeros(3, layout.channels, CV_32F);
  auto set_row = [&](int row, double r, double g, double b) {
    m.at<float>(row, layout.r) = static_cast<float>(r);
    m.at<float>(row, layout.g) = static_cast<float>(g);
    m.at<float>(row, layout.b) = static_cast<float>(b);
  };
  set_row(0, w.kr, kg, w.kb);
  const double sb = 1.0 / (2.0 * (1.0 - w.kb));
  set_row(1, -w.kr * sb, -kg * sb, (1.0 - w.kb) * sb);
  const double sr = 1.0 / (2.0 * (1.0 - w.kr));
  set_row(2, (1.0 - w.kr) * sr, -kg * sr, -w.kb * sr);
  cv::Mat as_float;
  pixels.convertTo(as_float, CV_MAKETYPE(CV_32F, layout.channels));
  cv::Mat ycc;
  cv::transform(as_float, ycc, m);
  cv::Mat out[3];
  cv::split(ycc, out);
  *y = out[0];
  *cb = out[1];
  *cr = out[2];
}

int OddKernel(int size) {
  if (size <= 1) return 0;
  return size % 2 == 1 ? size : size + 1;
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

// Quarter-level histogram over [-64, 64] (513 bins) for robust noise
// estimates of float differences; values beyond land in the end bins.
// Integer counts: exact, and cheaper per sample than a double add.
using QuarterCounts = std::array<uint32_t, 513>;

inline void AddQuarter(float value, QuarterCounts* hist) {
  // Nearest bin; the offset keeps the argument positive so the cast rounds.
  const float at = std::clamp(value * 4.0f + 256.5f, 0.0f, 512.0f);
  ++(*hist)[static_cast<int>(at)];
}

// Robust std (in levels) of the samples of a quarter-level histogram.
double QuarterSigma(const QuarterCounts& counts) {
  std::array<double, 513> hist;
  for (int i = 0; i < 513; ++i) hist[i] = counts[i];
  return RobustSigmaFromHistogram(hist.data(), 513) / 4.0;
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
inline ChromaResidual ChromaResidualAt(float y, float yb, float cb, float cr, float bcb,
                                       float bcr, float gain) {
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

// Sets the pixels of `mask` outside `keep` to 0 (those inside are about to
// be written).
void ZeroOutside(const cv::Rect& keep, cv::Mat* mask) {
  const int w = mask->cols;
  for (int r = 0; r < mask->rows; ++r) {
    uint8_t* m = mask->ptr<uint8_t>(r);
    if (r < keep.y || r >= keep.y + keep.height) {
      std::memset(m, 0, w);
    } else {
      std::memset(m, 0, keep.x);
      std::memset(m + keep.x + keep.width, 0, w - keep.x - keep.width);
    }
  }
}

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

// Half-coverage edge: an anti-aliased boundary pixel mixes object and belt
// in proportion to its coverage, so its evidence is that fraction of the
// object's. A silhouette pixel is kept when, for one cue, its evidence is at
// least half the largest evidence among its silhouette neighbours (and that
// neighbour level is above the weak level, so noise cannot vote).
// The neighbourhood is as wide as the blur kernel (at least 3x3): blurring
// spreads an edge over that width, so the full object level is found only
// that far inside. (Subsampled chroma spreads its edges further, but a
// wider window there loses dark undersides, where the chroma level keeps
// rising inwards, more than it gains at bright edges: one window for both.)
// What the half-coverage rule and the soft edges both read: within the
// silhouettes' bounding box grown by `margin` windows, the local object level
// of each cue (the largest evidence of a mask pixel within a window) and the
// interior (pixels a whole window inside the outline, whatever their level).
// Row r of the region: the mask, the interior, each cue's evidence (e) and
// local level (l); the chroma pointers are null without chroma.
struct EdgeRow {
  uint8_t* m;
  const uint8_t* inside;
  const float *el, *ll, *ec, *lc;
};

struct EdgeLevels {
  cv::Rect roi;
  cv::Mat m_roi;                     // the mask inside roi (a view, not a copy)
  cv::Mat level_luma, level_chroma;  // level_chroma empty without chroma
  cv::Mat interior;

  EdgeRow Row(int r, const cv::Mat& e_luma, const cv::Mat& e_chroma) {
    const bool chroma = !e_chroma.empty();
    return {m_roi.ptr<uint8_t>(r), interior.ptr<uint8_t>(r),
            e_luma.ptr<float>(roi.y + r) + roi.x, level_luma.ptr<float>(r),
            chroma ? e_chroma.ptr<float>(roi.y + r) + roi.x : nullptr,
            chroma ? level_chroma.ptr<float>(r) : nullptr};
  }
};

// A roi-sized image of `type` in the memory of *store (grown to `full`
// once, then reused: no allocation per frame). A header of its own, not a
// submatrix, so OpenCV's filters see its edge as the image's edge.
cv::Mat Scratch(cv::Mat* store, cv::Size full, cv::Size roi, int type) {
  if (store->type() != type || store->cols < roi.width || store->rows < roi.height)
    store->create(std::max(full.height, roi.height), std::max(full.width, roi.width), type);
  return cv::Mat(roi.height, roi.width, type, store->data, store->step[0]);
}

// `work` holds the images' memory between frames (masked level, the two
// levels, the interior); null: fresh images.
bool MakeEdgeLevels(const cv::Mat& e_luma, const cv::Mat& e_chroma, int window, int margin,
                    cv::Mat* mask, EdgeLevels* out, std::array<cv::Mat, 4>* work) {
  cv::Rect roi = MaskBoundingRect(*mask);
  if (roi.empty()) return false;
  roi -= cv::Point(margin * window, margin * window);
  roi += cv::Size(2 * margin * window, 2 * margin * window);
  roi &= cv::Rect(0, 0, mask->cols, mask->rows);
  out->roi = roi;
  out->m_roi = (*mask)(roi);
  const cv::Size full = mask->size();
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(window, window));
  auto local_level = [&](const cv::Mat& e, cv::Mat* store) {
    cv::Mat masked = Scratch(&(*work)[0], full, roi.size(), CV_32F);
    masked.setTo(0);
    e(roi).copyTo(masked, out->m_roi);
    cv::Mat level = Scratch(store, full, roi.size(), CV_32F);
    cv::dilate(masked, level, kernel);
    return level;
  };
  out->level_luma = local_level(e_luma, &(*work)[1]);
  out->level_chroma = e_chroma.empty() ? cv::Mat() : local_level(e_chroma, &(*work)[2]);
  out->interior = Scratch(&(*work)[3], full, roi.size(), CV_8UC1);
  cv::erode(out->m_roi, out->interior,
            cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * window + 1, 2 * window + 1)),
            cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  return true;
}

void HalfCoverageEdges(const cv::Mat& e_luma, const cv::Mat& e_chroma, double weak, int blur,
                       cv::Mat* mask, std::array<cv::Mat, 4>* work) {
  const int window = std::max(3, OddKernel(blur));
  // Only the silhouettes' surroundings matter: work in their bounding box.
  EdgeLevels lv;
  if (!MakeEdgeLevels(e_luma, e_chroma, window, 1, mask, &lv, work)) return;
  // Partial coverage exists only along the outline: pixels more than a
  // window inside it are kept whatever their level (a dark part next to a
  // bright one is not an edge). The band is a whole window deep because a
  // blurred, upsampled chroma edge can spread that far outwards.
  const float w = static_cast<float>(weak);
  for (int r = 0; r < lv.roi.height; ++r) {
    const EdgeRow row = lv.Row(r, e_luma, e_chroma);
    uint8_t* m = row.m;
    const uint8_t *inside = row.inside;
    const float *el = row.el, *ll = row.ll, *ec = row.ec, *lc = row.lc;
    for (int c = 0; c < lv.roi.width; ++c) {
      if (!m[c] || inside[c]) continue;
      const bool by_luma = ll[c] > w && el[c] >= 0.5f * ll[c];
      const bool by_chroma = ec && lc[c] > w && ec[c] >= 0.5f * lc[c];
      if (!by_luma && !by_chroma) m[c] = 0;
    }
  }
}

// Soft edges: along the outline of the hard mask, the coverage of each
// pixel by the object, read from the anti-aliased edge as its evidence over
// the object's level next to it (the same local level as the half-coverage
// rule, so a pixel is >= 128 exactly when it is in the hard mask). Belt
// pixels within a window of the silhouette get their fraction too (< 128);
// the interior (a window inside the outline) stays 255 and the rest 0.
void SoftEdges(const cv::Mat& e_luma, const cv::Mat& e_chroma, double weak, int blur,
               cv::Mat* mask, std::array<cv::Mat, 4>* work) {
  const int window = std::max(3, OddKernel(blur));
  EdgeLevels lv;
  if (!MakeEdgeLevels(e_luma, e_chroma, window, 2, mask, &lv, work)) return;
  const float w = static_cast<float>(weak);
  for (int r = 0; r < lv.roi.height; ++r) {
    const EdgeRow row = lv.Row(r, e_luma, e_chroma);
    uint8_t* m = row.m;
    const uint8_t *inside = row.inside;
    const float *el = row.el, *ll = row.ll, *ec = row.ec, *lc = row.lc;
    for (int c = 0; c < lv.roi.width; ++c) {
      if (inside[c]) continue;
      float fraction = 0;
      if (ll[c] > w) fraction = el[c] / ll[c];
      if (ec && lc[c] > w) fraction = std::max(fraction, ec[c] / lc[c]);
      const float v = std::clamp(fraction, 0.0f, 1.0f) * 255.0f;
      // Keep the hard verdict: object pixels >= 128, belt pixels <= 127.
      m[c] = m[c] ? static_cast<uint8_t>(std::clamp(v + 0.5f, 128.0f, 255.0f))
                  : static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 127.0f));
    }
  }
}

// The part of a mask whose foreground lies in `box` that opening then
// closing (OpenClose) can read or change: the erosion of the opening reads
// `open` around the foreground, the dilations grow it by `open` and
// `close`, the closing's erosion reads `close` around that. Each reach is
// bounded by the kernel size (more than its half-width, for even sizes
// too), plus one pixel; clipped to the image, whose edge the whole-frame
// passes meet in the same place.
cv::Rect MorphologyRegion(const cv::Rect& box, int open_size, int close_size, cv::Size image) {
  const int pad = std::max(open_size, 0) + 2 * std::max(close_size, 0) + 1;
  cv::Rect region(box.x - pad, box.y - pad, box.width + 2 * pad, box.height + 2 * pad);
  return region & cv::Rect(cv::Point(0, 0), image);
}

// BT.601 luma of RGB-like 8-bit pixels, bit for bit what cv::transform
// with the 1 x channels weight matrix (zero for a padding byte) returns on
// an x86 CPU with AVX2 and FMA, where OpenCV runs its AVX2 build of the
// transform, in which the compiler fused the multiply-adds: for 3 bytes
// per pixel fma(m2, x2, fma(m0, x0, m1 x1)), for 4 bytes the running sum
// from m0 x0 fused with each next byte in order; rounded half to even. The
// unit tests compare the two on all 2^24 colours in every layout. OpenCV's
// generic loop is about twice as slow on 4-byte pixels. Elsewhere (no FMA,
// other CPUs) GreyFromImage keeps calling cv::transform.
#if defined(__x86_64__) || defined(__i386__)
#define MCV_FAST_LUMA 1
// Byte shuffle that puts channel k of four 3-byte pixels (per 128-bit
// lane) into the low byte of four 32-bit lanes, zeros above.
__attribute__((target("avx2"))) inline __m256i SpreadChannel(int k) {
  const char c = static_cast<char>(k);
  return _mm256_setr_epi8(c, -1, -1, -1, c + 3, -1, -1, -1, c + 6, -1, -1, -1, c + 9, -1, -1, -1,
                          c, -1, -1, -1, c + 3, -1, -1, -1, c + 6, -1, -1, -1, c + 9, -1, -1, -1);
}

template <int kChannels>
__attribute__((target("avx2,fma"))) void FusedLumaRows(const ImageView& frame,
                                                       const RgbLayout& layout, cv::Mat* grey) {
  float m[kChannels] = {};
  m[layout.r] = 0.299f;
  m[layout.g] = 0.587f;
  m[layout.b] = 0.114f;
  for (int r = 0; r < frame.height; ++r) {
    const uint8_t* src = frame.planes[0] + static_cast<size_t>(r) * frame.strides[0];
    uint8_t* out = grey->ptr<uint8_t>(r);
    int c = 0;
    if constexpr (kChannels == 4) {
      // Eight pixels at a time, the same operations per lane: bytes to
      // float, m0 x0 then fused multiply-adds in byte order, rounding to
      // nearest even (the default rounding mode, as cvRound), saturation.
      const __m256 w0 = _mm256_set1_ps(m[0]), w1 = _mm256_set1_ps(m[1]);
      const __m256 w2 = _mm256_set1_ps(m[2]), w3 = _mm256_set1_ps(m[3]);
      const __m256i low = _mm256_set1_epi32(0xff);
      for (; c + 8 <= frame.width; c += 8, src += 32) {
        const __m256i px = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(src));
        const __m256 x0 = _mm256_cvtepi32_ps(_mm256_and_si256(px, low));
        const __m256 x1 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(px, 8), low));
        const __m256 x2 = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(px, 16), low));
        const __m256 x3 = _mm256_cvtepi32_ps(_mm256_srli_epi32(px, 24));
        __m256 sum = _mm256_mul_ps(w0, x0);
        sum = _mm256_fmadd_ps(w1, x1, sum);
        sum = _mm256_fmadd_ps(w2, x2, sum);
        sum = _mm256_fmadd_ps(w3, x3, sum);
        const __m256i v = _mm256_cvtps_epi32(sum);
        const __m128i v16 =
            _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + c), _mm_packus_epi16(v16, v16));
      }
    } else {
      // Eight 3-byte pixels at a time: four from each 128-bit load (the
      // second 12 bytes on), each channel spread to 32-bit lanes by one
      // byte shuffle; then fma(m2, x2, fma(m0, x0, m1 x1)) as below. The
      // second load reads 28 bytes from the row's start, so it stops ten
      // pixels before the end.
      const __m256 w0 = _mm256_set1_ps(m[0]), w1 = _mm256_set1_ps(m[1]);
      const __m256 w2 = _mm256_set1_ps(m[2]);
      const __m256i s0 = SpreadChannel(0), s1 = SpreadChannel(1), s2 = SpreadChannel(2);
      for (; c + 10 <= frame.width; c += 8, src += 24) {
        const __m256i px = _mm256_inserti128_si256(
            _mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(src))),
            _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 12)), 1);
        const __m256 x0 = _mm256_cvtepi32_ps(_mm256_shuffle_epi8(px, s0));
        const __m256 x1 = _mm256_cvtepi32_ps(_mm256_shuffle_epi8(px, s1));
        const __m256 x2 = _mm256_cvtepi32_ps(_mm256_shuffle_epi8(px, s2));
        const __m256 sum = _mm256_fmadd_ps(w2, x2, _mm256_fmadd_ps(w0, x0, _mm256_mul_ps(w1, x1)));
        const __m256i v = _mm256_cvtps_epi32(sum);
        const __m128i v16 =
            _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + c), _mm_packus_epi16(v16, v16));
      }
    }
    for (; c < frame.width; ++c, src += kChannels) {
      float s;
      if constexpr (kChannels == 3) {
        s = __builtin_fmaf(m[2], static_cast<float>(src[2]),
                           __builtin_fmaf(m[0], static_cast<float>(src[0]),
                                          m[1] * static_cast<float>(src[1])));
      } else {
        s = m[0] * static_cast<float>(src[0]);
        s = __builtin_fmaf(m[1], static_cast<float>(src[1]), s);
        s = __builtin_fmaf(m[2], static_cast<float>(src[2]), s);
        s = __builtin_fmaf(m[3], static_cast<float>(src[3]), s);
      }
      out[c] = cv::saturate_cast<uint8_t>(s);
    }
  }
}
#endif

bool FastLuma(const ImageView& frame, const RgbLayout& layout, cv::Mat* grey) {
#ifdef MCV_FAST_LUMA
  static const bool supported =
      cv::checkHardwareSupport(CV_CPU_AVX2) && cv::checkHardwareSupport(CV_CPU_FMA3);
  if (!supported) return false;
  grey->create(frame.height, frame.width, CV_8UC1);
  if (layout.channels == 3) FusedLumaRows<3>(frame, layout, grey);
  else FusedLumaRows<4>(frame, layout, grey);
  return true;
#else
  (void)frame, (void)layout, (void)grey;
  return false;
#endif
}

// PlanesInto's rows four (luma: sixteen) samples at a time with SSE2, the
// scalar expressions' operations in their order (bytes to float exactly,
// no fused multiply-add); each returns how many samples it did (0 without
// SSE2), the caller's scalar loop does the rest.
int LumaRowSse2(const uint8_t* src, int n, float ys, float yo, float* y) {
  int c = 0;
#ifdef MCV_SSE2_ROWS
  const __m128 s = _mm_set1_ps(ys), o = _mm_set1_ps(yo);
  const __m128i zero = _mm_setzero_si128();
  for (; c + 16 <= n; c += 16) {
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + c));
    const __m128i lo = _mm_unpacklo_epi8(b, zero), hi = _mm_unpackhi_epi8(b, zero);
    const __m128i q[4] = {_mm_unpacklo_epi16(lo, zero), _mm_unpackhi_epi16(lo, zero),
                          _mm_unpacklo_epi16(hi, zero), _mm_unpackhi_epi16(hi, zero)};
    for (int k = 0; k < 4; ++k)
      _mm_storeu_ps(y + c + 4 * k, _mm_add_ps(_mm_mul_ps(_mm_cvtepi32_ps(q[k]), s), o));
  }
#else
  (void)src, (void)n, (void)ys, (void)yo, (void)y;
#endif
  return c;
}

// (v - 128) * cscale, for the first n samples rounded down to a multiple of 4.
int ChromaRowSse2(const uint8_t* src, int n, float cscale, float* out) {
  int c = 0;
#ifdef MCV_SSE2_ROWS
  const __m128 s = _mm_set1_ps(cscale), mid = _mm_set1_ps(128.0f);
  const __m128i zero = _mm_setzero_si128();
  for (; c + 4 <= n; c += 4) {
    int32_t word;
    std::memcpy(&word, src + c, 4);
    const __m128i v = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(word), zero), zero);
    _mm_storeu_ps(out + c, _mm_mul_ps(_mm_sub_ps(_mm_cvtepi32_ps(v), mid), s));
  }
#else
  (void)src, (void)n, (void)cscale, (void)out;
#endif
  return c;
}

// Y, Cb, Cr of 4-byte RGB-like pixels: Y = (kr R + kg G) + kb B,
// Cb = (B - Y) sb, Cr = (R - Y) sr.
int RgbxRowSse2(const uint8_t* src, int n, const RgbLayout& l, float kr, float kg, float kb,
                float sb, float sr, float* y, float* u, float* v) {
  int c = 0;
#ifdef MCV_SSE2_ROWS
  const __m128 wr = _mm_set1_ps(kr), wg = _mm_set1_ps(kg), wb = _mm_set1_ps(kb);
  const __m128 mb = _mm_set1_ps(sb), mr = _mm_set1_ps(sr);
  const __m128i low = _mm_set1_epi32(0xff);
  auto channel = [&](__m128i px, int k) {
    return _mm_cvtepi32_ps(_mm_and_si128(_mm_srl_epi32(px, _mm_cvtsi32_si128(8 * k)), low));
  };
  for (; c + 4 <= n; c += 4) {
    const __m128i px = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 4 * c));
    const __m128 R = channel(px, l.r), G = channel(px, l.g), B = channel(px, l.b);
    const __m128 Y = _mm_add_ps(_mm_add_ps(_mm_mul_ps(wr, R), _mm_mul_ps(wg, G)), _mm_mul_ps(wb, B));
    _mm_storeu_ps(y + c, Y);
    _mm_storeu_ps(u + c, _mm_mul_ps(_mm_sub_ps(B, Y), mb));
    _mm_storeu_ps(v + c, _mm_mul_ps(_mm_sub_ps(R, Y), mr));
  }
#else
  (void)src, (void)n, (void)l, (void)kr, (void)kg, (void)kb, (void)sb, (void)sr;
  (void)y, (void)u, (void)v;
#endif
  return c;
}

}  // namespace

bool PixelFormatFromString(const std::string& name, PixelFormat* format) {
  for (const FormatName& f : kFormatNames) {
    if (name == f.name) {
      *format = f.format;
      return true;
    }
  }
  return false;
}

const char* PixelFormatName(PixelFormat format) {
  for (const FormatName& f : kFormatNames)
    if (f.format == format) return f.name;
  return "unknown";
}

bool IsYuv(PixelFormat format) {
  return format == PixelFormat::kI420 || format == PixelFormat::kNV12 ||
         format == PixelFormat::kYUY2;
}

ImageView ImageView::FromMat(const cv::Mat& image) {
  ImageView view;
  switch (image.type()) {
    case CV_8UC1: view.format = PixelFormat::kGray8; break;
    case CV_8UC3: view.format = PixelFormat::kBGR; break;
    case CV_8UC4: view.format = PixelFormat::kBGRx; break;
    default: throw std::invalid_argument("ImageView::FromMat: expected CV_8UC1, CV_8UC3 or CV_8UC4");
  }
  view.width = image.cols;
  view.height = image.rows;
  view.planes[0] = image.data;
  view.strides[0] = static_cast<int>(image.step[0]);
  return view;
}

cv::Mat GreyFromImage(const ImageView& frame) {
  CheckFrame(frame);
  const int w = frame.width, h = frame.height;
  switch (frame.format) {
    case PixelFormat::kGray8:
    case PixelFormat::kI420:
    case PixelFormat::kNV12:
      return Wrap(frame, 0, h, w, CV_8UC1);
    case PixelFormat::kYUY2: {
      // Y0 U Y1 V: every pixel is a (Y, chroma) byte pair; Y is channel 0.
      if (!frame.planes[0]) throw std::invalid_argument("segmentation: frame plane is missing");
      cv::Mat grey(h, w, CV_8UC1);
      for (int r = 0; r < h; ++r) {
        const uint8_t* src = frame.planes[0] + static_cast<size_t>(r) * frame.strides[0];
        uint8_t* out = grey.ptr<uint8_t>(r);
        int c = 0;
#ifdef MCV_SSE2_ROWS
        // Sixteen pixels (32 bytes) at a time: the low byte of each pair.
        const __m128i low = _mm_set1_epi16(0xff);
        for (; c + 16 <= w; c += 16) {
          const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 2 * c));
          const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + 2 * c + 16));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(out + c),
                           _mm_packus_epi16(_mm_and_si128(a, low), _mm_and_si128(b, low)));
        }
#endif
        for (; c < w; ++c) out[c] = src[2 * c];
      }
      return grey;
    }
    default: {
      const RgbLayout layout = RgbLayoutOf(frame.format);
      const cv::Mat pixels = Wrap(frame, 0, h, w, CV_8UC(layout.channels));
      cv::Mat fast;
      if (FastLuma(frame, layout, &fast)) return fast;
      cv::Mat m = cv::Mat::zeros(1, layout.channels, CV_32F);
      m.at<float>(0, layout.r) = 0.299f;
      m.at<float>(0, layout.g) = 0.587f;
      m.at<float>(0, layout.b) = 0.114f;
      cv::Mat grey;
      cv::transform(pixels, grey, m);  // 8-bit in, 8-bit out, rounded
      return grey;
    }
  }
}

std::array<double, 256> Histogram(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("Histogram: expected CV_8UC1");
  LevelCounts counts;
  for (int r = 0; r < grey.rows; ++r) counts.Add(grey.ptr<uint8_t>(r), grey.cols);
  return counts.Histogram();
}

double IterativeThreshold(const std::array<double, 256>& histogram, double epsilon) {
  double total = 0, moment = 0;
  for (int i = 0; i < 256; ++i) {
    total += histogram[i];
    moment += i * histogram[i];
  }
  if (total <= 0) return 0;
  double t = moment / total;
  double mean_low = t, mean_high = t;
  for (int iteration = 0; iteration < 1000; ++iteration) {
    double n_low = 0, m_low = 0;
    for (int i = 0; i < 256 && i <= t; ++i) {
      n_low += histogram[i];
      m_low += i * histogram[i];
    }
    const double n_high = total - n_low, m_high = moment - m_low;
    if (n_low > 0) mean_low = m_low / n_low;
    if (n_high > 0) mean_high = m_high / n_high;
    const double next = 0.5 * (mean_low + mean_high);
    const bool converged = std::abs(next - t) < epsilon;
    t = next;
    if (converged) break;
  }
  return t;
}

double OtsuThreshold(const std::array<double, 256>& histogram) {
  double total = 0, moment = 0;
  for (int i = 0; i < 256; ++i) {
    total += histogram[i];
    moment += i * histogram[i];
  }
  if (total <= 0) return 0;
  // Between-class variance (scaled by total^2) for the split {<= t}, {> t}.
  std::array<double, 256> between{};
  double n_low = 0, m_low = 0, best = -1;
  for (int t = 0; t < 256; ++t) {
    n_low += histogram[t];
    m_low += t * histogram[t];
    const double n_high = total - n_low;
    if (n_low <= 0 || n_high <= 0) {
      between[t] = -1;
      continue;
    }
    const double d = m_low * total - moment * n_low;  // = n_low*n_high*(mu_low - mu)*total/...
    between[t] = d * d / (n_low * n_high);
    best = std::max(best, between[t]);
  }
  if (best < 0) {
    // One level only: everything at or below it is background.
    for (int t = 0; t < 256; ++t)
      if (histogram[t] > 0) return t;
    return 0;
  }
  const double tolerance = best * 1e-12;
  int first = -1, last = -1;
  for (int t = 0; t < 256; ++t) {
    if (between[t] >= best - tolerance) {
      if (first < 0) first = t;
      last = t;
    }
  }
  return 0.5 * (first + last);
}

double RobustSigmaFromHistogram(const double* histogram, int bins) {
  double total = 0;
  for (int i = 0; i < bins; ++i) total += histogram[i];
  if (total <= 0) return 0;
  // Value below which a fraction q of the samples lie, bin i spread
  // uniformly over [i - 0.5, i + 0.5].
  auto quantile = [&](double q) {
    const double target = q * total;
    double cumulative = 0;
    for (int i = 0; i < bins; ++i) {
      if (histogram[i] > 0 && cumulative + histogram[i] >= target)
        return i - 0.5 + (target - cumulative) / histogram[i];
      cumulative += histogram[i];
    }
    return bins - 0.5;
  };
  return (quantile(0.75) - quantile(0.25)) / 1.349;
}

void OpenClose(cv::Mat* mask, int open_size, int close_size) {
  if (open_size > 1) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(open_size, open_size));
    cv::morphologyEx(*mask, *mask, cv::MORPH_OPEN, k);
  }
  if (close_size > 1) {
    // Closing near the image border must not invent foreground there:
    // dilation pads with background, erosion with foreground (OpenCV's
    // default), which keeps border-touching silhouettes as they are.
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(close_size, close_size));
    cv::morphologyEx(*mask, *mask, cv::MORPH_CLOSE, k);
  }
}

void KeepLargestComponent(cv::Mat* mask) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(*mask, labels, stats, centroids, 8, CV_32S);
  if (n <= 2) return;  // background only, or a single component
  int best = 1;
  for (int i = 2; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  cv::compare(labels, best, *mask, cv::CMP_EQ);
}

void FillHoles(cv::Mat* mask) {
  // Flood the background from a one-pixel frame around the image: whatever
  // background it cannot reach is a hole.
  cv::Mat padded;
  cv::copyMakeBorder(*mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::floodFill(padded, cv::Point(0, 0), cv::Scalar(128), nullptr, cv::Scalar(0), cv::Scalar(0), 4);
  const cv::Mat inner = padded(cv::Rect(1, 1, mask->cols, mask->rows));
  cv::Mat reached;
  cv::compare(inner, 128, reached, cv::CMP_EQ);
  cv::bitwise_not(reached, *mask);
}

double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size()) throw std::invalid_argument("MaskIoU: masks differ in size");
  cv::Mat fa = a != 0, fb = b != 0, both, either;
  cv::bitwise_and(fa, fb, both);
  cv::bitwise_or(fa, fb, either);
  const int u = cv::countNonZero(either);
  return u == 0 ? 1.0 : static_cast<double>(cv::countNonZero(both)) / u;
}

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
  PlanesInto(frame, &p);
  return p;
}

// Fills (reusing) the normalised planes of a frame: one pass over the
// samples, no intermediate images.
void Segmenter::PlanesInto(const ImageView& frame, Planes* p) {
  CheckFrame(frame);
  const int w = frame.width, h = frame.height;
  const ChromaLayout layout = ChromaLayoutOf(frame.format);
  const cv::Size cs = ChromaSize(layout, w, h);
  p->y.create(h, w, CV_32F);
  if (layout == ChromaLayout::kNone) {
    p->cb.release();
    p->cr.release();
  } else {
    p->cb.create(cs, CV_32F);
    p->cr.create(cs, CV_32F);
  }
  const bool full = frame.yuv_full_range;
  const float ys = full ? 1.0f : 255.0f / 219.0f, yo = full ? 0.0f : -16.0f * ys;
  const float cscale = full ? 1.0f : 255.0f / 224.0f;
  auto luma = [&](uint8_t v) { return v * ys + yo; };
  auto chroma = [&](uint8_t v) { return (v - 128.0f) * cscale; };
  switch (frame.format) {
    case PixelFormat::kGray8:
      Wrap(frame, 0, h, w, CV_8UC1).convertTo(p->y, CV_32F);
      return;
    case PixelFormat::kI420:
    case PixelFormat::kNV12:
    case PixelFormat::kYUY2: {
      const bool yuy2 = frame.format == PixelFormat::kYUY2;
      for (int r = 0; r < h; ++r) {
        const uint8_t* src = frame.planes[0] + static_cast<size_t>(r) * frame.strides[0];
        float* y = p->y.ptr<float>(r);
        int c = 0;
        if (!yuy2) c = LumaRowSse2(src, w, ys, yo, y);
        for (; c < w; ++c) y[c] = luma(src[yuy2 ? 2 * c : c]);
      }
      for (int r = 0; r < cs.height; ++r) {
        float* u = p->cb.ptr<float>(r);
        float* v = p->cr.ptr<float>(r);
        if (frame.format == PixelFormat::kI420) {
          if (!frame.planes[1] || !frame.planes[2])
            throw std::invalid_argument("segmentation: I420 frame without chroma planes");
          const uint8_t* su = frame.planes[1] + static_cast<size_t>(r) * frame.strides[1];
          const uint8_t* sv = frame.planes[2] + static_cast<size_t>(r) * frame.strides[2];
          int c = ChromaRowSse2(su, cs.width, cscale, u);
          ChromaRowSse2(sv, c, cscale, v);
          for (; c < cs.width; ++c) {
            u[c] = chroma(su[c]);
            v[c] = chroma(sv[c]);
          }
        } else if (frame.format == PixelFormat::kNV12) {
          if (!frame.planes[1])
            throw std::invalid_argument("segmentation: NV12 frame without a UV plane");
          const uint8_t* suv = frame.planes[1] + static_cast<size_t>(r) * frame.strides[1];
          for (int c = 0; c < cs.width; ++c) {
            u[c] = chroma(suv[2 * c]);
            v[c] = chroma(suv[2 * c + 1]);
          }
        } else {  // YUY2 macropixels Y0 U Y1 V
          const uint8_t* src = frame.planes[0] + static_cast<size_t>(r) * frame.strides[0];
          for (int c = 0; c < cs.width; ++c) {
            u[c] = chroma(src[4 * c + 1]);
            v[c] = chroma(src[4 * c + 3]);
          }
        }
      }
      return;
    }
    default: {
      if (!frame.planes[0]) throw std::invalid_argument("segmentation: frame plane is missing");
      const RgbLayout l = RgbLayoutOf(frame.format);
      const LumaWeights wt = WeightsOf(YuvMatrix::kBT601);
      const float kr = static_cast<float>(wt.kr), kb = static_cast<float>(wt.kb);
      const float kg = 1.0f - kr - kb;
      const float sb = 1.0f / (2.0f * (1.0f - kb)), sr = 1.0f / (2.0f * (1.0f - kr));
      for (int r = 0; r < h; ++r) {
        const uint8_t* src = frame.planes[0] + static_cast<size_t>(r) * frame.strides[0];
        float* y = p->y.ptr<float>(r);
        float* u = p->cb.ptr<float>(r);
        float* v = p->cr.ptr<float>(r);
        int c = l.channels == 4 ? RgbxRowSse2(src, w, l, kr, kg, kb, sb, sr, y, u, v) : 0;
        src += static_cast<size_t>(c) * l.channels;
        for (; c < w; ++c, src += l.channels) {
          const float R = src[l.r], G = src[l.g], B = src[l.b];
          const float Y = kr * R + kg * G + kb * B;
          y[c] = Y;
          u[c] = (B - Y) * sb;
          v[c] = (R - Y) * sr;
        }
      }
      return;
    }
  }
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
                                std::to_string(frame.width) + "x" +
                                std::to_string(frame.height));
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
        throw std::invalid_argument("segmentation: frame format or size changed while learning "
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
    if (k > 0)
      cv::GaussianBlur(grey, smooth, cv::Size(k, k), 0, 0, cv::BORDER_REPLICATE);
    else
      smooth = grey;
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
  cv::Mat roi = result.mask(MorphologyRegion(box, params_.open, params_.close,
                                             result.mask.size()));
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
                                std::to_string(frame.width) + "x" +
                                std::to_string(frame.height));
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
Segmenter::ChangeResult Segmenter::FindChange(const ImageView& frame, float* gain,
                                              cv::Rect* core) {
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
          Cb = (frame.planes[1][static_cast<size_t>(cr_) * frame.strides[1] + cc] - 128.0f) * cscale;
          Cr = (frame.planes[2][static_cast<size_t>(cr_) * frame.strides[2] + cc] - 128.0f) * cscale;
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
  const float sigma_y = static_cast<float>(
      std::max(QuarterSigma(hist_y), kMinNoiseSigma));
  const float sigma_c = static_cast<float>(
      std::max(QuarterSigma(hist_c), kMinNoiseSigma));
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

// The background difference inside `crop` (frame coordinates); noise is
// measured in the crop outside `core` (crop coordinates; empty = all of it).
// gain < 0: measure the belt's gain here too.
SegmentResult Segmenter::SegmentRegion(const ImageView& full_frame, const Planes& full_bg,
                                       int chroma_layout, const cv::Rect& crop,
                                       const cv::Rect& core, float measured_gain,
                                       cv::Mat* out) {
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
      frame.planes[k] = full_frame.planes[k] + static_cast<size_t>(crop.y / 2) * full_frame.strides[k] +
                        crop.x / 2;
  } else if (frame.format == PixelFormat::kNV12) {
    frame.planes[1] = full_frame.planes[1] + static_cast<size_t>(crop.y / 2) * full_frame.strides[1] +
                      crop.x;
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
  PlanesInto(frame, &work_);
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
  const double sigma_luma =
      std::max(QuarterSigma(luma_hist), kMinNoiseSigma);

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
      ChromaResidualRow(y, yb, cb, cr, bcb, bcr, gain, cs.width, distance.ptr<float>(r), rcb,
                        rcr);
      if (r % step == 0)
        ForBeltSamples(core, r * csy, csx, cs.width, step, [&](int c) {
          AddQuarter(rcb[c], &chroma_hist);
          AddQuarter(rcr[c], &chroma_hist);
        });
    }
    const double sigma_chroma =
        std::max(QuarterSigma(chroma_hist), kMinNoiseSigma);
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
  Hysteresis(evidence_, static_cast<float>(weak), static_cast<float>(strong), &hysteresis_,
             &mask);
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
