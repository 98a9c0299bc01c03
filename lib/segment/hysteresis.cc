// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "segment/hysteresis.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace mcv {

namespace {

#ifdef __SSE2__
// Bit i set where p[i] == value, for the sixteen bytes at p.
inline unsigned BytesEqual(const uint8_t* p, char value) {
  return static_cast<unsigned>(_mm_movemask_epi8(
      _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), _mm_set1_epi8(value))));
}
#endif

// How many bytes from p on (p[0], p[1], ...) equal 1. Both scans stop at a
// byte that is not 1 (the map's frame at the latest) and read at most 15
// bytes beyond it, into the frame rows or the slack.
inline int OnesForward(const uint8_t* p) {
  int n = 0;
#ifdef __SSE2__
  for (;;) {
    const unsigned m = BytesEqual(p + n, 1);
    if (m != 0xffff) return n + __builtin_ctz(~m);
    n += 16;
  }
#else
  while (p[n] == 1) ++n;
  return n;
#endif
}

// How many bytes before p (p[-1], p[-2], ...) equal 1.
inline int OnesBackward(const uint8_t* p) {
  int n = 0;
#ifdef __SSE2__
  for (;;) {
    const unsigned m = BytesEqual(p - n - 16, 1);
    if (m != 0xffff) return n + __builtin_clz(~m & 0xffffu) - 16;
    n += 16;
  }
#else
  while (p[-1 - n] == 1) ++n;
  return n;
#endif
}

}  // namespace

// One pass marks the weak pixels in a byte map with a one-pixel frame of
// "off" around it, so the flood needs no bounds checks and no division to
// find a pixel's row; a second pass starts a flood from every strong pixel
// not yet reached.
void Hysteresis(const cv::Mat& evidence, float weak, float strong, HysteresisBuffers* buffers,
                cv::Mat* out) {
  if (evidence.type() != CV_32F)
    throw std::invalid_argument("Hysteresis: expected CV_32F evidence");
  const int w = evidence.cols, h = evidence.rows;
  const int stride = w + 2;
  std::vector<uint8_t>& state = buffers->state;
  std::vector<int>& stack = buffers->stack;
  // Sixteen bytes of slack (never 1) before and after the framed map, so
  // that sixteen-byte reads near its ends stay inside the buffer.
  constexpr int kSlack = 16;
  const size_t framed = static_cast<size_t>(stride) * (h + 2);
  state.resize(framed + 2 * kSlack);
  uint8_t* st = state.data() + kSlack;
  std::memset(state.data(), 0, kSlack + stride);
  std::memset(st + framed - stride, 0, stride + kSlack);
  // "Not at or below": a NaN counts as above both levels, as it always has.
  for (int r = 0; r < h; ++r) {
    const float* e = evidence.ptr<float>(r);
    uint8_t* s = st + static_cast<size_t>(r + 1) * stride;
    s[0] = s[w + 1] = 0;
    int c = 0;
#ifdef __SSE2__
    // Sixteen pixels at a time: the "at or below" compare, inverted and
    // narrowed to one byte per pixel.
    const __m128 level = _mm_set1_ps(weak);
    const __m128i one = _mm_set1_epi8(1);
    for (; c + 16 <= w; c += 16) {
      const __m128i a = _mm_packs_epi32(
          _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(e + c), level)),
          _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(e + c + 4), level)));
      const __m128i b = _mm_packs_epi32(
          _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(e + c + 8), level)),
          _mm_castps_si128(_mm_cmple_ps(_mm_loadu_ps(e + c + 12), level)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(s + 1 + c),
                       _mm_andnot_si128(_mm_packs_epi16(a, b), one));
    }
#endif
    for (; c < w; ++c) s[c + 1] = !(e[c] <= weak);
  }
  // Scanline flood: a popped pixel grows into its whole run of weak pixels
  // along the row, then the rows above and below are searched, one pixel
  // beyond each end (8-connectivity), for the runs touching it. Runs are
  // found sixteen bytes at a time; the set reached does not depend on the
  // order the runs are taken in.
  stack.clear();
  auto push_runs = [&](int from, int to) {
#ifdef __SSE2__
    unsigned before = 0;  // st[from - 1] does not count: a run may start at from
    for (int b = from; b <= to; b += 16) {
      unsigned m = BytesEqual(st + b, 1);
      if (to - b < 15) m &= (2u << (to - b)) - 1;
      unsigned starts = m & ~((m << 1) | before);
      before = (m >> 15) & 1;
      while (starts) {
        stack.push_back(b + __builtin_ctz(starts));
        starts &= starts - 1;
      }
    }
#else
    for (int i = from; i <= to; ++i)
      if (st[i] == 1 && (i == from || st[i - 1] != 1)) stack.push_back(i);
#endif
  };
  auto flood = [&]() {
    while (!stack.empty()) {
      const int at = stack.back();
      stack.pop_back();
      if (st[at] != 1) continue;
      const int left = at - OnesBackward(st + at);
      const int right = at + OnesForward(st + at + 1);
      std::memset(st + left, 2, static_cast<size_t>(right - left + 1));
      push_runs(left - 1 - stride, right + 1 - stride);
      push_runs(left - 1 + stride, right + 1 + stride);
    }
  };
  for (int r = 0; r < h; ++r) {
    const float* e = evidence.ptr<float>(r);
    const int row = (r + 1) * stride + 1;
    for (int c = 0; c < w; ++c) {
#ifdef __SSE2__
      // Skip sixteen pixels at a time while each is at or below the strong
      // level or already in the mask; then go to the first that is not.
      const __m128 level = _mm_set1_ps(strong);
      while (c + 16 <= w) {
        const unsigned le =
            static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(e + c), level))) |
            static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(e + c + 4), level)))
                << 4 |
            static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(e + c + 8), level)))
                << 8 |
            static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(e + c + 12), level)))
                << 12;
        const unsigned skip = le | BytesEqual(st + row + c, 2);
        if (skip != 0xffff) {
          c += __builtin_ctz(~skip);
          break;
        }
        c += 16;
      }
      if (c >= w) break;
#endif
      if (e[c] <= strong || st[row + c] == 2) continue;
      const int at = row + c;
      if (st[at] == 1) {
        stack.push_back(at);
      } else {
        // A seed that is not itself above the weak level joins, and so do
        // its weak neighbours.
        st[at] = 2;
        push_runs(at - 1 - stride, at + 1 - stride);
        push_runs(at - 1, at + 1);
        push_runs(at - 1 + stride, at + 1 + stride);
      }
      flood();
    }
  }
  if (out->rows != h || out->cols != w || out->type() != CV_8UC1) out->create(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r) {
    const uint8_t* s = st + static_cast<size_t>(r + 1) * stride + 1;
    uint8_t* o = out->ptr<uint8_t>(r);
    int c = 0;
#ifdef __SSE2__
    const __m128i in = _mm_set1_epi8(2);
    for (; c + 16 <= w; c += 16)
      _mm_storeu_si128(
          reinterpret_cast<__m128i*>(o + c),
          _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(s + c)), in));
#endif
    for (; c < w; ++c) o[c] = s[c] == 2 ? 255 : 0;
  }
}

}  // namespace mcv
