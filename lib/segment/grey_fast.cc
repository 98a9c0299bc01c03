// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "segment/grey_fast.h"

#include "core/cpu.h"

#include <algorithm>
#include <stdexcept>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace mcv {

namespace {

#if MCV_CPU_X86
// The same row sums, sixteen at a time (the padded row has the four
// replicated pixels, so every load stays inside it).
__attribute__((target("avx2"))) int HorizontalRowAvx2(const uint8_t* padded, int w, uint16_t* out) {
  int c = 0;
  for (; c + 16 <= w; c += 16) {
    const __m256i p0 = _mm256_cvtepu8_epi16(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(padded + c)));
    const __m256i p1 = _mm256_cvtepu8_epi16(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(padded + c + 1)));
    const __m256i p2 = _mm256_cvtepu8_epi16(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(padded + c + 2)));
    const __m256i p3 = _mm256_cvtepu8_epi16(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(padded + c + 3)));
    const __m256i p4 = _mm256_cvtepu8_epi16(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(padded + c + 4)));
    const __m256i outer = _mm256_add_epi16(p0, p4);
    const __m256i inner = _mm256_slli_epi16(_mm256_add_epi16(p1, p3), 2);
    const __m256i centre = _mm256_add_epi16(_mm256_slli_epi16(p2, 2), _mm256_slli_epi16(p2, 1));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + c),
                        _mm256_add_epi16(_mm256_add_epi16(outer, inner), centre));
  }
  return c;
}

// Level counts for a stretch of 32-pixel vectors whose levels all lie in a
// window of eight, base .. base + 7 (the belt, the smooth inside of a
// silhouette): byte counters per level in registers, one compare and one
// subtract per level and vector, in place of 32 table increments. The last
// level's count is the rest of the window's pixels. Vectors with a wider
// spread (edges, texture, noise) are counted in the tables.
struct WindowCountsAvx2 {
  __m256i acc[7];
  int base = -1;    // no window yet
  int vectors = 0;  // counted in the window since the last flush (< 256)
};

__attribute__((target("avx2"))) inline void FlushWindow(WindowCountsAvx2* w, LevelCounts* counts) {
  if (w->vectors == 0) return;
  const __m256i zero = _mm256_setzero_si256();
  uint64_t rest = 32u * static_cast<uint64_t>(w->vectors);
  for (int k = 0; k < 7; ++k) {
    const __m256i s = _mm256_sad_epu8(w->acc[k], zero);  // four 64-bit sums
    const __m128i h = _mm_add_epi64(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
    const uint64_t n = static_cast<uint64_t>(_mm_cvtsi128_si64(h)) +
                       static_cast<uint64_t>(_mm_extract_epi64(h, 1));
    counts->t[k][w->base + k] += static_cast<uint32_t>(n);
    rest -= n;
    w->acc[k] = zero;
  }
  counts->t[7][w->base + 7] += static_cast<uint32_t>(rest);
  w->vectors = 0;
}

// Counts a vector whose levels less the window's base, `d`, are all 0 .. 7.
__attribute__((target("avx2"))) inline void AddToWindow(__m256i d, WindowCountsAvx2* w,
                                                        LevelCounts* counts) {
  for (int k = 0; k < 7; ++k)
    w->acc[k] = _mm256_sub_epi8(w->acc[k],
                                _mm256_cmpeq_epi8(d, _mm256_set1_epi8(static_cast<char>(k))));
  if (++w->vectors == 255) FlushWindow(w, counts);
}

// Counts the levels of one vector `v` (also stored at `bytes`).
__attribute__((target("avx2"))) inline void CountVector(__m256i v, const uint8_t* bytes,
                                                        WindowCountsAvx2* w, LevelCounts* counts) {
  const __m256i outside = _mm256_set1_epi8(static_cast<char>(0xf8));
  if (w->base >= 0) {
    // v - base wraps below the window, so one test covers both sides.
    const __m256i d = _mm256_sub_epi8(v, _mm256_set1_epi8(static_cast<char>(w->base)));
    if (_mm256_testz_si256(d, outside)) {
      AddToWindow(d, w, counts);
      return;
    }
  }
  // Outside the window: move it here if this vector spans at most eight
  // levels (centred on them), else count the vector in the tables.
  __m128i lo = _mm_min_epu8(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  __m128i hi = _mm_max_epu8(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 8));
  hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 8));
  lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 4));
  hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 4));
  lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 2));
  hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 2));
  lo = _mm_min_epu8(lo, _mm_srli_si128(lo, 1));
  hi = _mm_max_epu8(hi, _mm_srli_si128(hi, 1));
  const int vmin = _mm_cvtsi128_si32(lo) & 0xff, vmax = _mm_cvtsi128_si32(hi) & 0xff;
  if (vmax - vmin > 7) {
    counts->Add(bytes, 32);
    return;
  }
  FlushWindow(w, counts);
  if (w->base < 0)
    for (__m256i& a : w->acc) a = _mm256_setzero_si256();
  w->base = std::clamp(vmin - (7 - (vmax - vmin)) / 2, 0, 248);
  AddToWindow(_mm256_sub_epi8(v, _mm256_set1_epi8(static_cast<char>(w->base))), w, counts);
}

// The vertical (1 4 6 4 1) of five rows of sums, rounded, 32 pixels at a
// time, and their levels counted; returns how many pixels it did.
__attribute__((target("avx2"))) int VerticalRowAvx2(const uint16_t* a, const uint16_t* b,
                                                    const uint16_t* m, const uint16_t* d,
                                                    const uint16_t* e, int w, uint8_t* out,
                                                    LevelCounts* counts) {
  const __m256i round = _mm256_set1_epi16(128);
  WindowCountsAvx2 window;
  int c = 0;
  for (; c + 32 <= w; c += 32) {
    __m256i half[2];
    for (int k = 0; k < 2; ++k) {
      const int o = c + 16 * k;
      const __m256i va = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + o));
      const __m256i vb = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + o));
      const __m256i vm = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(m + o));
      const __m256i vd = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(d + o));
      const __m256i ve = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(e + o));
      const __m256i sum = _mm256_add_epi16(
          _mm256_add_epi16(_mm256_add_epi16(va, ve),
                           _mm256_slli_epi16(_mm256_add_epi16(vb, vd), 2)),
          _mm256_add_epi16(_mm256_slli_epi16(vm, 2), _mm256_slli_epi16(vm, 1)));
      half[k] = _mm256_srli_epi16(_mm256_add_epi16(sum, round), 8);
    }
    // packus works per 128-bit lane: put the four quarters back in order.
    const __m256i v = _mm256_permute4x64_epi64(_mm256_packus_epi16(half[0], half[1]), 0xD8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + c), v);
    CountVector(v, out + c, &window, counts);
  }
  FlushWindow(&window, counts);
  return c;
}
#endif

// (1 4 6 4 1) along a row with the edge pixels replicated: sums up to
// 16 * 255, in 16 bits.
void HorizontalRow(const uint8_t* src, int w, uint8_t* padded, uint16_t* out, bool avx2) {
  padded[0] = padded[1] = src[0];
  std::copy(src, src + w, padded + 2);
  padded[w + 2] = padded[w + 3] = src[w - 1];
  int c = 0;
#if MCV_CPU_X86
  if (avx2) c = HorizontalRowAvx2(padded, w, out);
#else
  (void)avx2;
#endif
#ifdef __SSE2__
  const __m128i zero = _mm_setzero_si128();
  for (; c + 8 <= w; c += 8) {
    auto load = [&](int k) {
      return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(padded + c + k)),
                               zero);
    };
    const __m128i p0 = load(0), p1 = load(1), p2 = load(2), p3 = load(3), p4 = load(4);
    const __m128i outer = _mm_add_epi16(p0, p4);
    const __m128i inner = _mm_slli_epi16(_mm_add_epi16(p1, p3), 2);
    const __m128i centre = _mm_add_epi16(_mm_slli_epi16(p2, 2), _mm_slli_epi16(p2, 1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + c),
                     _mm_add_epi16(_mm_add_epi16(outer, inner), centre));
  }
#endif
  for (; c < w; ++c)
    out[c] = static_cast<uint16_t>(padded[c] + 4 * padded[c + 1] + 6 * padded[c + 2] +
                                   4 * padded[c + 3] + padded[c + 4]);
}

}  // namespace

void GaussianBlur5WithHistogram(const cv::Mat& grey, cv::Mat* smooth,
                                std::array<double, 256>* histogram, std::vector<uint16_t>* rows) {
  if (grey.type() != CV_8UC1 || grey.empty())
    throw std::invalid_argument("GaussianBlur5WithHistogram: expected a non-empty CV_8UC1 image");
  const int w = grey.cols, h = grey.rows;
  if (smooth->rows != h || smooth->cols != w || smooth->type() != CV_8UC1)
    smooth->create(h, w, CV_8UC1);
  // Five horizontal sums in a ring (row r of the image in slot r mod 5),
  // plus a padded copy of one source row (as bytes, after the ring).
  const bool avx2 = CpuUsable().avx2;
  const size_t stride = static_cast<size_t>(w + 8) & ~size_t(7);
  rows->resize(5 * stride + (w + 4 + 1) / 2 + 1);
  uint16_t* ring = rows->data();
  uint8_t* padded = reinterpret_cast<uint8_t*>(ring + 5 * stride);
  auto slot = [&](int r) { return ring + static_cast<size_t>(r % 5) * stride; };
  // Rows 0 .. 2 first; -2 and -1 replicate row 0 (slots filled on demand).
  int loaded = -1;
  auto load_up_to = [&](int r) {
    for (; loaded < std::min(r, h - 1); ++loaded)
      HorizontalRow(grey.ptr<uint8_t>(loaded + 1), w, padded, slot(loaded + 1), avx2);
  };
  LevelCounts counts;
  for (int r = 0; r < h; ++r) {
    load_up_to(r + 2);
    const uint16_t* a = slot(std::max(r - 2, 0));
    const uint16_t* b = slot(std::max(r - 1, 0));
    const uint16_t* m = slot(r);
    const uint16_t* d = slot(std::min(r + 1, h - 1));
    const uint16_t* e = slot(std::min(r + 2, h - 1));
    uint8_t* out = smooth->ptr<uint8_t>(r);
    int c = 0;
#if MCV_CPU_X86
    if (avx2) c = VerticalRowAvx2(a, b, m, d, e, w, out, &counts);
#endif
#ifdef __SSE2__
    // Up to 16 * 4080 + 128 = 65408: the vertical sum and its rounding fit
    // 16 unsigned bits.
    const __m128i round = _mm_set1_epi16(128);
    alignas(16) uint8_t v8[16];
    for (; c + 16 <= w; c += 16) {
      __m128i half[2];
      for (int k = 0; k < 2; ++k) {
        auto ld = [&](const uint16_t* p) {
          return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + c + 8 * k));
        };
        const __m128i mid = ld(m);
        const __m128i sum = _mm_add_epi16(
            _mm_add_epi16(_mm_add_epi16(ld(a), ld(e)),
                          _mm_slli_epi16(_mm_add_epi16(ld(b), ld(d)), 2)),
            _mm_add_epi16(_mm_slli_epi16(mid, 2), _mm_slli_epi16(mid, 1)));
        half[k] = _mm_srli_epi16(_mm_add_epi16(sum, round), 8);
      }
      const __m128i v = _mm_packus_epi16(half[0], half[1]);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + c), v);
      _mm_store_si128(reinterpret_cast<__m128i*>(v8), v);
      counts.Add(v8, 16);
    }
#endif
    const int tail = c;
    for (; c < w; ++c) {
      const uint32_t sum = a[c] + e[c] + 4u * (b[c] + d[c]) + 6u * m[c];
      out[c] = static_cast<uint8_t>((sum + 128) >> 8);
    }
    counts.Add(out + tail, w - tail);
  }
  *histogram = counts.Histogram();
}

void ThresholdInto(const cv::Mat& src, int level, bool invert, cv::Mat* out) {
  if (src.type() != CV_8UC1) throw std::invalid_argument("ThresholdInto: expected CV_8UC1");
  if (out->rows != src.rows || out->cols != src.cols || out->type() != CV_8UC1)
    out->create(src.rows, src.cols, CV_8UC1);
  // Levels outside 0..254 put every pixel on one side.
  const int t = std::clamp(level, -1, 255);
  const uint8_t above = invert ? 0 : 255, below = invert ? 255 : 0;
  for (int r = 0; r < src.rows; ++r) {
    const uint8_t* s = src.ptr<uint8_t>(r);
    uint8_t* o = out->ptr<uint8_t>(r);
    int c = 0;
#ifdef __SSE2__
    if (t >= 0 && t < 255) {
      // Unsigned v > t as signed (v ^ 0x80) > (t ^ 0x80).
      const __m128i flip = _mm_set1_epi8(static_cast<char>(0x80));
      const __m128i tv = _mm_set1_epi8(static_cast<char>(t ^ 0x80));
      const __m128i inv = _mm_set1_epi8(invert ? static_cast<char>(0xff) : 0);
      for (; c + 16 <= src.cols; c += 16) {
        const __m128i v = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + c)),
                                        flip);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o + c),
                         _mm_xor_si128(_mm_cmpgt_epi8(v, tv), inv));
      }
    }
#endif
    for (; c < src.cols; ++c) o[c] = s[c] > t ? above : below;
  }
}

}  // namespace mcv
