// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/mask_extent.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace mcv {

namespace {

void CheckMask(const cv::Mat& mask) {
  if (!mask.empty() && mask.type() != CV_8UC1)
    throw std::invalid_argument("mask is not 8-bit single-channel (CV_8UC1)");
}

#ifdef __SSE2__
// Bit i set when byte i of the 16 at p is zero.
inline int ZeroBits(const uint8_t* p) {
  return _mm_movemask_epi8(
      _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), _mm_setzero_si128()));
}
inline bool AllZero64(const uint8_t* p) {
  const __m128i* q = reinterpret_cast<const __m128i*>(p);
  const __m128i o = _mm_or_si128(_mm_or_si128(_mm_loadu_si128(q), _mm_loadu_si128(q + 1)),
                                 _mm_or_si128(_mm_loadu_si128(q + 2), _mm_loadu_si128(q + 3)));
  return _mm_movemask_epi8(_mm_cmpeq_epi8(o, _mm_setzero_si128())) == 0xFFFF;
}
#endif

// Index of the first non-zero byte of p[0, n), or -1.
int FirstNonZero(const uint8_t* p, int n) {
  int i = 0;
#ifdef __SSE2__
  while (i + 64 <= n && AllZero64(p + i)) i += 64;
  for (; i + 16 <= n; i += 16) {
    const int nonzero = ~ZeroBits(p + i) & 0xFFFF;
    if (nonzero) return i + __builtin_ctz(nonzero);
  }
#endif
  for (; i < n; ++i)
    if (p[i]) return i;
  return -1;
}

// Index of the last non-zero byte of p[0, n), or -1.
int LastNonZero(const uint8_t* p, int n) {
  int i = n;  // p[i, n) is zero
#ifdef __SSE2__
  while (i >= 64 && AllZero64(p + i - 64)) i -= 64;
  for (; i >= 16; i -= 16) {
    const int nonzero = ~ZeroBits(p + i - 16) & 0xFFFF;
    if (nonzero) return i - 16 + 31 - __builtin_clz(nonzero);
  }
#endif
  for (; i > 0; --i)
    if (p[i - 1]) return i - 1;
  return -1;
}

// Union-find over the runs, with path halving; the root is the lowest index.
int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void Join(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a < b) std::swap(a, b);
  if (a != b) parent[a] = b;
}

}  // namespace

void ScanMask(const cv::Mat& mask, MaskExtent* out) {
  CheckMask(mask);
  out->size = mask.size();
  out->rect = cv::Rect();
  out->first.clear();
  out->last.clear();
  if (mask.empty()) return;
  // Every row's first and last column first (most are -1), then the
  // rectangle's rows moved to the front.
  out->first.resize(mask.rows);
  out->last.resize(mask.rows);
  int top = -1, bottom = -1, left = mask.cols, right = -1;
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    const int f = FirstNonZero(row, mask.cols);
    if (f < 0) {
      out->first[y] = out->last[y] = -1;
      continue;
    }
    const int l = f + LastNonZero(row + f, mask.cols - f);
    out->first[y] = f;
    out->last[y] = l;
    if (top < 0) top = y;
    bottom = y;
    left = std::min(left, f);
    right = std::max(right, l);
  }
  if (top < 0) {
    out->first.clear();
    out->last.clear();
    return;
  }
  out->rect = cv::Rect(left, top, right - left + 1, bottom - top + 1);
  const int rows = bottom - top + 1;
  std::copy(out->first.begin() + top, out->first.begin() + top + rows, out->first.begin());
  std::copy(out->last.begin() + top, out->last.begin() + top + rows, out->last.begin());
  out->first.resize(rows);
  out->last.resize(rows);
}

MaskExtent ScanMask(const cv::Mat& mask) {
  MaskExtent e;
  ScanMask(mask, &e);
  return e;
}

cv::Rect MaskBoundingRect(const cv::Mat& mask) {
  CheckMask(mask);
  int top = -1, bottom = -1, left = mask.cols, right = -1;
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    // Only columns outside [left, right] can widen the rectangle.
    const int f = FirstNonZero(row, std::min(left, mask.cols));
    const int l = right + 1 < mask.cols ? LastNonZero(row + right + 1, mask.cols - right - 1) : -1;
    bool any = f >= 0 || l >= 0;  // else: is any pixel of [left, right] set?
    if (f >= 0) left = f;
    if (l >= 0) right = right + 1 + l;
    if (!any && left <= right) any = FirstNonZero(row + left, right - left + 1) >= 0;
    if (!any) continue;
    if (top < 0) top = y;
    bottom = y;
  }
  if (top < 0) return cv::Rect();
  return cv::Rect(left, top, right - left + 1, bottom - top + 1);
}

int CountObjects(const cv::Mat& mask, const MaskExtent& extent, int min_area_px) {
  CheckMask(mask);
  if (extent.size != mask.size() || extent.first.size() != static_cast<size_t>(extent.rect.height))
    throw std::invalid_argument("mask extent was not taken of this mask");
  if (extent.Empty()) return 0;
  // Runs of non-zero pixels, row by row; a run joins every run of the row
  // above that it touches 8-connectedly (columns overlapping or diagonal).
  struct Run {
    int x0, x1;
  };
  thread_local std::vector<Run> runs;
  thread_local std::vector<int> parent;
  thread_local std::vector<int> area;
  runs.clear();
  parent.clear();
  size_t prev_begin = 0, prev_end = 0;
  for (int i = 0; i < extent.rect.height; ++i) {
    const size_t begin = runs.size();
    if (extent.first[i] >= 0) {
      const uint8_t* row = mask.ptr<uint8_t>(extent.rect.y + i);
      const int end = extent.last[i];
      int x = extent.first[i];
      while (x <= end) {
        const int x0 = x;
        while (x <= end && row[x]) ++x;
        runs.push_back({x0, x - 1});
        parent.push_back(static_cast<int>(parent.size()));
        while (x <= end && !row[x]) ++x;
      }
    }
    size_t j = prev_begin;
    for (size_t k = begin; k < runs.size(); ++k) {
      while (j < prev_end && runs[j].x1 < runs[k].x0 - 1) ++j;
      for (size_t m = j; m < prev_end && runs[m].x0 <= runs[k].x1 + 1; ++m)
        Join(parent, static_cast<int>(k), static_cast<int>(m));
    }
    prev_begin = begin;
    prev_end = runs.size();
  }
  area.assign(runs.size(), 0);
  for (size_t k = 0; k < runs.size(); ++k)
    area[Find(parent, static_cast<int>(k))] += runs[k].x1 - runs[k].x0 + 1;
  int objects = 0;
  for (size_t k = 0; k < runs.size(); ++k)
    objects += parent[k] == static_cast<int>(k) && area[k] >= min_area_px;
  return objects;
}

int CountObjects(const cv::Mat& mask, int min_area_px) {
  thread_local MaskExtent extent;
  ScanMask(mask, &extent);
  return CountObjects(mask, extent, min_area_px);
}

}  // namespace mcv
