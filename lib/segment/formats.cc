// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "segment/formats.h"

#include <opencv2/imgproc.hpp>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include <cstring>
#include <stdexcept>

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

cv::Mat Wrap(const ImageView& frame, int plane, int rows, int cols, int type) {
  if (!frame.planes[plane]) throw std::invalid_argument("segmentation: frame plane is missing");
  return cv::Mat(rows, cols, type, const_cast<uint8_t*>(frame.planes[plane]),
                 static_cast<size_t>(frame.strides[plane]));
}

// SSE2 is part of every x86-64 CPU: the rows below (and GreyFromImage's
// YUY2 rows) use it where the compiler targets it.
#if defined(__SSE2__)
#define MCV_SSE2_ROWS 1
#endif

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
  return _mm256_setr_epi8(c, -1, -1, -1, c + 3, -1, -1, -1, c + 6, -1, -1, -1, c + 9, -1, -1, -1, c,
                          -1, -1, -1, c + 3, -1, -1, -1, c + 6, -1, -1, -1, c + 9, -1, -1, -1);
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
        const __m128i v16 = _mm_packs_epi32(_mm256_castsi256_si128(v),
                                            _mm256_extracti128_si256(v, 1));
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
        const __m128i v16 = _mm_packs_epi32(_mm256_castsi256_si128(v),
                                            _mm256_extracti128_si256(v, 1));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + c), _mm_packus_epi16(v16, v16));
      }
    }
    for (; c < frame.width; ++c, src += kChannels) {
      float s;
      if constexpr (kChannels == 3) {
        s = __builtin_fmaf(
            m[2], static_cast<float>(src[2]),
            __builtin_fmaf(m[0], static_cast<float>(src[0]), m[1] * static_cast<float>(src[1])));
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
  static const bool supported = cv::checkHardwareSupport(CV_CPU_AVX2) &&
                                cv::checkHardwareSupport(CV_CPU_FMA3);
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

// YCbCrPlanesInto's rows four (luma: sixteen) samples at a time with SSE2,
// the scalar expressions' operations in their order (bytes to float
// exactly, no fused multiply-add); each returns how many samples it did (0 without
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
    const __m128 Y = _mm_add_ps(_mm_add_ps(_mm_mul_ps(wr, R), _mm_mul_ps(wg, G)),
                                _mm_mul_ps(wb, B));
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

void CheckFrame(const ImageView& frame) {
  if (frame.width <= 0 || frame.height <= 0)
    throw std::invalid_argument("segmentation: empty frame");
}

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

LumaWeights WeightsOf(YuvMatrix matrix) {
  return matrix == YuvMatrix::kBT709 ? LumaWeights{0.2126, 0.0722} : LumaWeights{0.299, 0.114};
}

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

void YCbCrFromRgb(const cv::Mat& pixels, const RgbLayout& layout, YuvMatrix matrix, cv::Mat* y,
                  cv::Mat* cb, cv::Mat* cr) {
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
    default:
      throw std::invalid_argument("ImageView::FromMat: expected CV_8UC1, CV_8UC3 or CV_8UC4");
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
    case PixelFormat::kNV12: return Wrap(frame, 0, h, w, CV_8UC1);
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

// Fills (reusing) the normalised planes of a frame: one pass over the
// samples, no intermediate images.
void YCbCrPlanesInto(const ImageView& frame, YCbCrPlanes* p) {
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
    case PixelFormat::kGray8: Wrap(frame, 0, h, w, CV_8UC1).convertTo(p->y, CV_32F); return;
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

}  // namespace mcv
