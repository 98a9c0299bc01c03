// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The kernel's float passes: one view's test of a block of points in
// single precision, in scalar code and with AVX2 (eight points at a time)
// and AVX-512 (sixteen), the same operations in the same order on each, so
// the same verdicts; with the block's start and the survivors' count.
#include "core/kernel_internal.h"

#include <cmath>

namespace mcv {
namespace kernel_internal {

namespace {

size_t PassScalar(const HitKernel::ViewState& s, int k, float* X, float* Y, float* Z, uint32_t* id,
                  uint32_t* flags, size_t n) {
  const float(*a)[4] = s.a;
  const float ww = static_cast<float>(s.ww), wh = static_cast<float>(s.wh);
  const float g = s.guard, g1 = 1.0f - s.guard;
  const uint32_t* bits = s.bits.data();
  size_t out = 0;
  for (size_t i = 0; i < n; ++i) {
    const float x = X[i], y = Y[i], z = Z[i];
    const float den = a[2][0] * x + a[2][1] * y + a[2][2] * z + a[2][3];
    const float r = 1.0f / den;
    const float qu = (a[0][0] * x + a[0][1] * y + a[0][2] * z + a[0][3]) * r;
    const float qv = (a[1][0] * x + a[1][1] * y + a[1][2] * z + a[1][3]) * r;
    const float fu = std::floor(qu), fv = std::floor(qv);
    const float du = qu - fu, dv = qv - fv;
    const bool front = den > s.den_min;
    const bool edge = !front || !(du >= g && du <= g1 && dv >= g && dv <= g1);
    if (edge) {
      flags[id[i]] |= 1u << k;
    } else {
      const bool in = fu >= 0 && fu < ww && fv >= 0 && fv < wh;
      if (!in) continue;
      const uint32_t idx = static_cast<uint32_t>(fv) * static_cast<uint32_t>(s.row_bits) +
                           static_cast<uint32_t>(fu);
      if (!((bits[idx >> 5] >> (idx & 31)) & 1u)) continue;
    }
    X[out] = x;
    Y[out] = y;
    Z[out] = z;
    id[out] = id[i];
    ++out;
  }
  return out;
}

// For each 8-bit lane mask, the indices of its set lanes in order, one per
// 4-bit nibble (the permutation that moves the kept lanes to the front).
struct CompactTable {
  uint32_t perm[256] = {};
  constexpr CompactTable() {
    for (int m = 0; m < 256; ++m) {
      uint32_t p = 0;
      int at = 0;
      for (int lane = 0; lane < 8; ++lane)
        if ((m >> lane) & 1) p |= static_cast<uint32_t>(lane) << (4 * at++);
      perm[m] = p;
    }
  }
};
constexpr CompactTable kCompact;

#if MCV_CPU_X86
// One row of the projection, a . (x, y, z, 1), on eight points: three FMAs,
// innermost the z term.
__attribute__((target("avx2,fma"))) inline __m256 Row8(const __m256 a[4], __m256 x, __m256 y,
                                                       __m256 z) {
  return _mm256_fmadd_ps(a[0], x, _mm256_fmadd_ps(a[1], y, _mm256_fmadd_ps(a[2], z, a[3])));
}

template <bool kWindowTest>
__attribute__((target("avx2,fma,popcnt"))) size_t PassAvx2(const HitKernel::ViewState& s, int k,
                                                           float* X, float* Y, float* Z,
                                                           uint32_t* id, uint32_t* flags,
                                                           size_t n) {
  const __m256i last_word = _mm256_set1_epi32(static_cast<int>(s.bits.size() - 1));
  __m256 a[3][4];  // the view's projection, a coefficient in every lane
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a[r][c] = _mm256_set1_ps(s.a[r][c]);
  const __m256 ww = _mm256_set1_ps(static_cast<float>(s.ww));
  const __m256 wh = _mm256_set1_ps(static_cast<float>(s.wh));
  const __m256 g = _mm256_set1_ps(s.guard), g1 = _mm256_set1_ps(1.0f - s.guard);
  const __m256 dmin = _mm256_set1_ps(s.den_min), zero = _mm256_setzero_ps();
  const __m256 one_f = _mm256_set1_ps(1.0f);
  const __m256i row_bits = _mm256_set1_epi32(s.row_bits);
  const __m256i c31 = _mm256_set1_epi32(31), one = _mm256_set1_epi32(1);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i nibble_shift = _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28);
  const __m256i nibble = _mm256_set1_epi32(7);
  const int* bits = reinterpret_cast<const int*>(s.bits.data());
  size_t out = 0;
  for (size_t i = 0; i < n; i += 8) {
    // Lanes past n hold stale values: never kept.
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(n - i)), lanes);
    const __m256 x = _mm256_loadu_ps(X + i), y = _mm256_loadu_ps(Y + i), z = _mm256_loadu_ps(Z + i);
    const __m256 den = Row8(a[2], x, y, z), nu = Row8(a[0], x, y, z), nv = Row8(a[1], x, y, z);
    const __m256 r = _mm256_div_ps(one_f, den);
    const __m256 qu = _mm256_mul_ps(nu, r), qv = _mm256_mul_ps(nv, r);
    const __m256 fu = _mm256_floor_ps(qu), fv = _mm256_floor_ps(qv);
    const __m256 du = _mm256_sub_ps(qu, fu), dv = _mm256_sub_ps(qv, fv);
    // ok: in front and clear of every pixel edge (false for NaN)
    __m256 ok = _mm256_cmp_ps(den, dmin, _CMP_GT_OQ);
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(du, g, _CMP_GE_OQ));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(du, g1, _CMP_LE_OQ));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(dv, g, _CMP_GE_OQ));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(dv, g1, _CMP_LE_OQ));
    __m256 in = ok;
    if (kWindowTest) {
      in = _mm256_and_ps(in, _mm256_and_ps(_mm256_cmp_ps(fu, zero, _CMP_GE_OQ),
                                           _mm256_cmp_ps(fu, ww, _CMP_LT_OQ)));
      in = _mm256_and_ps(in, _mm256_and_ps(_mm256_cmp_ps(fv, zero, _CMP_GE_OQ),
                                           _mm256_cmp_ps(fv, wh, _CMP_LT_OQ)));
    }
    const __m256i in_i = _mm256_and_si256(_mm256_castps_si256(in), valid);
    const __m256i ok_i = _mm256_castps_si256(ok);
    const __m256i ci = _mm256_cvttps_epi32(fu), ri = _mm256_cvttps_epi32(fv);
    const __m256i idx = _mm256_and_si256(_mm256_add_epi32(_mm256_mullo_epi32(ri, row_bits), ci),
                                         in_i);
    // (The clamp only keeps memory safe; decided points are in the window.)
    const __m256i word = _mm256_mask_i32gather_epi32(
        _mm256_setzero_si256(), bits, _mm256_min_epu32(_mm256_srli_epi32(idx, 5), last_word), in_i,
        4);
    const __m256i bit = _mm256_and_si256(_mm256_srlv_epi32(word, _mm256_and_si256(idx, c31)), one);
    // Kept: in the window with the bit set, or not decidable here (flagged).
    const __m256i inside = _mm256_and_si256(_mm256_cmpeq_epi32(bit, one), in_i);
    const __m256i undecided = _mm256_andnot_si256(ok_i, valid);
    const __m256i keep = _mm256_or_si256(inside, undecided);
    const int m = _mm256_movemask_ps(_mm256_castsi256_ps(keep));
    if (m == 0) continue;
    const __m256i ids = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(id + i));
    const int um = _mm256_movemask_ps(_mm256_castsi256_ps(undecided));
    if (um) {  // rare: flag those points for the exact test
      alignas(32) uint32_t lane_id[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(lane_id), ids);
      for (int b = um; b; b &= b - 1) flags[lane_id[__builtin_ctz(b)]] |= 1u << k;
    }
    const __m256i perm = _mm256_and_si256(
        _mm256_srlv_epi32(_mm256_set1_epi32(static_cast<int>(kCompact.perm[m])), nibble_shift),
        nibble);
    // In place: out <= i, and the eight lanes at i are already loaded.
    _mm256_storeu_ps(X + out, _mm256_permutevar8x32_ps(x, perm));
    _mm256_storeu_ps(Y + out, _mm256_permutevar8x32_ps(y, perm));
    _mm256_storeu_ps(Z + out, _mm256_permutevar8x32_ps(z, perm));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(id + out),
                        _mm256_permutevar8x32_epi32(ids, perm));
    out += static_cast<size_t>(__builtin_popcount(static_cast<unsigned>(m)));
  }
  return out;
}
#endif

#if MCV_CPU_X86
// One row of the projection on sixteen points, as Row8.
__attribute__((target("avx512f"))) inline __m512 Row16(const __m512 a[4], __m512 x, __m512 y,
                                                       __m512 z) {
  return _mm512_fmadd_ps(a[0], x, _mm512_fmadd_ps(a[1], y, _mm512_fmadd_ps(a[2], z, a[3])));
}

// The same pass, sixteen points at a time with AVX-512 (chosen at run time
// when the CPU has it): the same operations in the same order, so the same
// verdicts, with the lane masks in mask registers and the survivors moved to
// the front by a register compress (vcompressps into a register, then a
// plain store: the compress-to-memory form is slow on some CPUs).
// (GCC 12's AVX-512 headers trip -W[maybe-]uninitialized on their own
// _mm512_undefined_* placeholders (seen here when building); nothing in this
// function reads an uninitialized value.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
template <bool kWindowTest>
__attribute__((target("avx512f,avx2,fma,popcnt"))) size_t PassAvx512(const HitKernel::ViewState& s,
                                                                     int k, float* X, float* Y,
                                                                     float* Z, uint32_t* id,
                                                                     uint32_t* flags, size_t n) {
  const __m512i last_word = _mm512_set1_epi32(static_cast<int>(s.bits.size() - 1));
  __m512 a[3][4];  // the view's projection, a coefficient in every lane
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a[r][c] = _mm512_set1_ps(s.a[r][c]);
  const __m512 ww = _mm512_set1_ps(static_cast<float>(s.ww));
  const __m512 wh = _mm512_set1_ps(static_cast<float>(s.wh));
  const __m512 g = _mm512_set1_ps(s.guard), g1 = _mm512_set1_ps(1.0f - s.guard);
  const __m512 dmin = _mm512_set1_ps(s.den_min), zero = _mm512_setzero_ps();
  const __m512 one_f = _mm512_set1_ps(1.0f);
  const __m512i row_bits = _mm512_set1_epi32(s.row_bits);
  const __m512i c31 = _mm512_set1_epi32(31), one = _mm512_set1_epi32(1);
  const int* bits = reinterpret_cast<const int*>(s.bits.data());
  size_t out = 0;
  for (size_t i = 0; i < n; i += 16) {
    // Lanes past n hold stale values: never kept.
    const __mmask16 valid = n - i >= 16 ? static_cast<__mmask16>(0xFFFF)
                                        : static_cast<__mmask16>((1u << (n - i)) - 1u);
    const __m512 x = _mm512_loadu_ps(X + i), y = _mm512_loadu_ps(Y + i), z = _mm512_loadu_ps(Z + i);
    const __m512 den = Row16(a[2], x, y, z), nu = Row16(a[0], x, y, z), nv = Row16(a[1], x, y, z);
    const __m512 r = _mm512_div_ps(one_f, den);
    const __m512 qu = _mm512_mul_ps(nu, r), qv = _mm512_mul_ps(nv, r);
    const __m512 fu = _mm512_roundscale_ps(qu, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const __m512 fv = _mm512_roundscale_ps(qv, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    const __m512 du = _mm512_sub_ps(qu, fu), dv = _mm512_sub_ps(qv, fv);
    // ok: in front and clear of every pixel edge (false for NaN)
    __mmask16 ok = _mm512_mask_cmp_ps_mask(valid, den, dmin, _CMP_GT_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, du, g, _CMP_GE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, du, g1, _CMP_LE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, dv, g, _CMP_GE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, dv, g1, _CMP_LE_OQ);
    __mmask16 in = ok;
    if (kWindowTest) {
      in = _mm512_mask_cmp_ps_mask(in, fu, zero, _CMP_GE_OQ);
      in = _mm512_mask_cmp_ps_mask(in, fu, ww, _CMP_LT_OQ);
      in = _mm512_mask_cmp_ps_mask(in, fv, zero, _CMP_GE_OQ);
      in = _mm512_mask_cmp_ps_mask(in, fv, wh, _CMP_LT_OQ);
    }
    const __m512i ci = _mm512_cvttps_epi32(fu), ri = _mm512_cvttps_epi32(fv);
    const __m512i idx = _mm512_maskz_add_epi32(in, _mm512_mullo_epi32(ri, row_bits), ci);
    // (The clamp only keeps memory safe; decided points are in the window.)
    const __m512i word = _mm512_mask_i32gather_epi32(
        _mm512_setzero_si512(), in, _mm512_min_epu32(_mm512_srli_epi32(idx, 5), last_word), bits,
        4);
    const __mmask16 inside = _mm512_mask_test_epi32_mask(
        in, _mm512_srlv_epi32(word, _mm512_and_si512(idx, c31)), one);
    // Kept: in the window with the bit set, or not decidable here (flagged).
    const __mmask16 undecided = static_cast<__mmask16>(valid & ~ok);
    const __mmask16 keep = static_cast<__mmask16>(inside | undecided);
    if (keep == 0) continue;
    const __m512i ids = _mm512_loadu_si512(id + i);
    if (undecided) {  // rare: flag those points for the exact test
      alignas(64) uint32_t lane_id[16];
      _mm512_store_si512(lane_id, ids);
      for (unsigned b = undecided; b; b &= b - 1) flags[lane_id[__builtin_ctz(b)]] |= 1u << k;
    }
    // In place: out <= i, and the sixteen lanes at i are already loaded.
    _mm512_storeu_ps(X + out, _mm512_maskz_compress_ps(keep, x));
    _mm512_storeu_ps(Y + out, _mm512_maskz_compress_ps(keep, y));
    _mm512_storeu_ps(Z + out, _mm512_maskz_compress_ps(keep, z));
    _mm512_storeu_si512(id + out, _mm512_maskz_compress_epi32(keep, ids));
    out += static_cast<size_t>(__builtin_popcount(static_cast<unsigned>(keep)));
  }
  return out;
}
#pragma GCC diagnostic pop
#endif

// Centred float coordinates (float(u - 0.5), u - 0.5 exact in double) and
// the points' initial ids and flags, for n points rounded up to eight.
void StartBlockScalar(const double* ux, const double* uy, const double* uz, float* X, float* Y,
                      float* Z, uint32_t* id, uint32_t* flags, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    X[i] = static_cast<float>(ux[i] - 0.5);
    Y[i] = static_cast<float>(uy[i] - 0.5);
    Z[i] = static_cast<float>(uz[i] - 0.5);
    id[i] = static_cast<uint32_t>(i);
    flags[i] = 0;
  }
}

#if MCV_CPU_X86
__attribute__((target("avx2"))) void StartBlockAvx2(const double* ux, const double* uy,
                                                    const double* uz, float* X, float* Y, float* Z,
                                                    uint32_t* id, uint32_t* flags, size_t n) {
  const __m256d half = _mm256_set1_pd(0.5);
  const __m256i eight = _mm256_set1_epi32(8);
  __m256i ids = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const double* u[3] = {ux, uy, uz};
  float* out[3] = {X, Y, Z};
  for (size_t i = 0; i < n; i += 8) {
    for (int d = 0; d < 3; ++d) {
      const __m128 lo = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_loadu_pd(u[d] + i), half));
      const __m128 hi = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_loadu_pd(u[d] + i + 4), half));
      _mm256_storeu_ps(out[d] + i, _mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(id + i), ids);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(flags + i), _mm256_setzero_si256());
    ids = _mm256_add_epi32(ids, eight);
  }
}
#endif

#if MCV_CPU_X86
// Survivors id[0 .. live): returns how many have no flag, and moves the ids
// of the flagged ones to id[0 .. *flagged) (in place: never ahead of the
// reading position). Lanes past live are ignored.
__attribute__((target("avx2"))) uint64_t CountUnflaggedAvx2(uint32_t* id, const uint32_t* flags,
                                                            size_t live, size_t* flagged) {
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  uint64_t clear = 0;
  size_t out = 0;
  for (size_t j = 0; j < live; j += 8) {
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(live - j)), lanes);
    const __m256i ids = _mm256_and_si256(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(id + j)), valid);
    const __m256i f = _mm256_mask_i32gather_epi32(
        _mm256_setzero_si256(), reinterpret_cast<const int*>(flags), ids, valid, 4);
    const int nonzero = ~_mm256_movemask_ps(
                            _mm256_castsi256_ps(_mm256_cmpeq_epi32(f, _mm256_setzero_si256()))) &
                        _mm256_movemask_ps(_mm256_castsi256_ps(valid));
    const int lanes_valid = __builtin_popcount(
        static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(valid))));
    clear += static_cast<uint64_t>(lanes_valid -
                                   __builtin_popcount(static_cast<unsigned>(nonzero)));
    if (nonzero) {
      alignas(32) uint32_t lane_id[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(lane_id), ids);
      for (int b = nonzero; b; b &= b - 1) id[out++] = lane_id[__builtin_ctz(b)];
    }
  }
  *flagged = out;
  return clear;
}
#endif

}  // namespace

size_t Pass(KernelIsa isa, const HitKernel::ViewState& s, int k, float* X, float* Y, float* Z,
            uint32_t* id, uint32_t* flags, size_t n) {
#if MCV_CPU_X86
  if (isa == KernelIsa::kAvx512)
    return s.inner ? PassAvx512<false>(s, k, X, Y, Z, id, flags, n)
                   : PassAvx512<true>(s, k, X, Y, Z, id, flags, n);
  if (isa == KernelIsa::kAvx2)
    return s.inner ? PassAvx2<false>(s, k, X, Y, Z, id, flags, n)
                   : PassAvx2<true>(s, k, X, Y, Z, id, flags, n);
#endif
  return PassScalar(s, k, X, Y, Z, id, flags, n);
}

void StartBlock(KernelIsa isa, const double* ux, const double* uy, const double* uz, float* X,
                float* Y, float* Z, uint32_t* id, uint32_t* flags, size_t n) {
#if MCV_CPU_X86
  if (isa != KernelIsa::kScalar) {  // AVX2 or AVX-512: AVX2 helpers
    StartBlockAvx2(ux, uy, uz, X, Y, Z, id, flags, n);
    return;
  }
#endif
  StartBlockScalar(ux, uy, uz, X, Y, Z, id, flags, n);
}

bool CountUnflagged(KernelIsa isa, uint32_t* id, const uint32_t* flags, size_t live,
                    size_t* flagged, uint64_t* clear) {
#if MCV_CPU_X86
  if (isa != KernelIsa::kScalar) {
    *clear = CountUnflaggedAvx2(id, flags, live, flagged);
    return true;
  }
#endif
  (void)isa, (void)id, (void)flags, (void)live, (void)flagged, (void)clear;
  return false;
}

}  // namespace kernel_internal
}  // namespace mcv
