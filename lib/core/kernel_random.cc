// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The kernel's pseudo-random point generator: std::mt19937_64's stream as
// RandomSampler draws it, a whole state at a time, the twist by AVX-512,
// AVX2 or scalar code (the kernel's path), the same doubles on each.
#include "core/kernel_internal.h"

#include <algorithm>
#include <cstring>

namespace mcv {
namespace kernel_internal {

namespace {

constexpr int kN = FastMt64::kN, kM = FastMt64::kM;
// std::mt19937_64's twist: the masks of a word's upper bit and lower bits,
// and the matrix.
constexpr uint64_t kUpper = 0xFFFFFFFF80000000ull, kLower = 0x7FFFFFFFull;
constexpr uint64_t kMatrix = 0xB5026F5AA96619E9ull;

// One word of the twist: mt[i] from its upper bit, mt[next]'s lower bits and
// mt[j].
inline void TwistWord(uint64_t* mt, int i, int next, int j) {
  const uint64_t y = (mt[i] & kUpper) | (mt[next] & kLower);
  mt[i] = mt[j] ^ (y >> 1) ^ ((y & 1) ? kMatrix : 0);
}

// The twist's words from `from` (at least kN - kM) to the end, one at a
// time: those of the second part, then the last, which wraps to mt[0].
inline void TwistTail(uint64_t* mt, int from) {
  for (int i = from; i < kN - 1; ++i) TwistWord(mt, i, i + 1, i + kM - kN);
  TwistWord(mt, kN - 1, 0, kM - 1);
}

#if MCV_CPU_X86
// The same twist, tempering and conversion, four 64-bit lanes at a time.
// The conversion splits z into 32-bit halves, each exact as a double
// (2^52 + half, minus 2^52), and adds hi * 2^32 + lo with one rounding: the
// correctly rounded double(z) that the scalar conversion gives.
__attribute__((target("avx2"))) void TwistAvx2(uint64_t* mt, double* ready) {
  const __m256i upper = _mm256_set1_epi64x(static_cast<long long>(0xFFFFFFFF80000000ull));
  const __m256i lower = _mm256_set1_epi64x(0x7FFFFFFFll);
  const __m256i matrix = _mm256_set1_epi64x(static_cast<long long>(0xB5026F5AA96619E9ull));
  const __m256i one = _mm256_set1_epi64x(1), zero = _mm256_setzero_si256();
  // mt[i..i+3] from mt[i..i+4] and mt[j..j+3] (a macro: a lambda would not
  // inherit the target attribute).
#define MCV_TWIST_STEP(i, j)                                                                   \
  do {                                                                                         \
    const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + (i)));          \
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + (i) + 1));      \
    const __m256i c = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + (j)));          \
    const __m256i y = _mm256_or_si256(_mm256_and_si256(a, upper), _mm256_and_si256(b, lower)); \
    const __m256i odd = _mm256_sub_epi64(zero, _mm256_and_si256(y, one));                      \
    const __m256i r = _mm256_xor_si256(_mm256_xor_si256(c, _mm256_srli_epi64(y, 1)),           \
                                       _mm256_and_si256(odd, matrix));                         \
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(mt + (i)), r);                              \
  } while (0)
  int i = 0;
  for (; i < kN - kM; i += 4) MCV_TWIST_STEP(i, i + kM);           // 156 = 39 x 4
  for (; i + 4 <= kN - 1; i += 4) MCV_TWIST_STEP(i, i + kM - kN);  // 156 .. 307
#undef MCV_TWIST_STEP
  TwistTail(mt, i);

  const __m256i t1 = _mm256_set1_epi64x(0x5555555555555555ll);
  const __m256i t2 = _mm256_set1_epi64x(0x71D67FFFEDA60000ll);
  const __m256i t3 = _mm256_set1_epi64x(static_cast<long long>(0xFFF7EEE000000000ull));
  const __m256i low32 = _mm256_set1_epi64x(0xFFFFFFFFll);
  const __m256i magic = _mm256_set1_epi64x(0x4330000000000000ll);  // 2^52
  const __m256d two52 = _mm256_set1_pd(0x1p52), two32 = _mm256_set1_pd(0x1p32);
  const __m256d two_m64 = _mm256_set1_pd(0x1p-64), below_one = _mm256_set1_pd(0x1.fffffffffffffp-1);
  for (int k = 0; k < kN; k += 4) {
    __m256i z = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(mt + k));
    z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_srli_epi64(z, 29), t1));
    z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_slli_epi64(z, 17), t2));
    z = _mm256_xor_si256(z, _mm256_and_si256(_mm256_slli_epi64(z, 37), t3));
    z = _mm256_xor_si256(z, _mm256_srli_epi64(z, 43));
    const __m256d hi = _mm256_sub_pd(
        _mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(z, 32), magic)), two52);
    const __m256d lo = _mm256_sub_pd(
        _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(z, low32), magic)), two52);
    const __m256d d = _mm256_add_pd(_mm256_mul_pd(hi, two32), lo);
    _mm256_storeu_pd(ready + k, _mm256_min_pd(_mm256_mul_pd(d, two_m64), below_one));
  }
}

// The same twist and tempering, eight lanes at a time, and the conversion by
// vcvtuqq2pd: the correctly rounded double(z), as the scalar conversion.
// (The pragmas: as for PassAvx512 below.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
__attribute__((target("avx512f,avx512dq,avx2"))) void TwistAvx512(uint64_t* mt, double* ready) {
  const __m512i upper = _mm512_set1_epi64(static_cast<long long>(0xFFFFFFFF80000000ull));
  const __m512i lower = _mm512_set1_epi64(0x7FFFFFFFll);
  const __m512i matrix = _mm512_set1_epi64(static_cast<long long>(0xB5026F5AA96619E9ull));
  const __m512i one = _mm512_set1_epi64(1);
  // mt[i..i+7] from mt[i..i+8] and mt[j..j+7]: the odd y's get the matrix.
#define MCV_TWIST_STEP8(i, j)                                                                  \
  do {                                                                                         \
    const __m512i a = _mm512_loadu_si512(mt + (i));                                            \
    const __m512i b = _mm512_loadu_si512(mt + (i) + 1);                                        \
    const __m512i c = _mm512_loadu_si512(mt + (j));                                            \
    const __m512i y = _mm512_or_si512(_mm512_and_si512(a, upper), _mm512_and_si512(b, lower)); \
    const __mmask8 odd = _mm512_test_epi64_mask(y, one);                                       \
    const __m512i r0 = _mm512_xor_si512(c, _mm512_srli_epi64(y, 1));                           \
    _mm512_storeu_si512(mt + (i), _mm512_mask_xor_epi64(r0, odd, r0, matrix));                 \
  } while (0)
  int i = 0;
  for (; i + 8 <= kN - kM; i += 8) MCV_TWIST_STEP8(i, i + kM);  // 0 .. 151
  for (; i < kN - kM; ++i) TwistWord(mt, i, i + 1, i + kM);     // 152 .. 155
  // From 156 on, mt[i - 156 ..] is already new: eight lanes read only those.
  for (; i + 8 <= kN - 1; i += 8) MCV_TWIST_STEP8(i, i + kM - kN);  // 156 .. 307
#undef MCV_TWIST_STEP8
  TwistTail(mt, i);

  const __m512i t1 = _mm512_set1_epi64(0x5555555555555555ll);
  const __m512i t2 = _mm512_set1_epi64(0x71D67FFFEDA60000ll);
  const __m512i t3 = _mm512_set1_epi64(static_cast<long long>(0xFFF7EEE000000000ull));
  const __m512d two_m64 = _mm512_set1_pd(0x1p-64), below_one = _mm512_set1_pd(0x1.fffffffffffffp-1);
  for (int k = 0; k < kN; k += 8) {  // 312 = 39 x 8
    __m512i z = _mm512_loadu_si512(mt + k);
    z = _mm512_xor_si512(z, _mm512_and_si512(_mm512_srli_epi64(z, 29), t1));
    z = _mm512_xor_si512(z, _mm512_and_si512(_mm512_slli_epi64(z, 17), t2));
    z = _mm512_xor_si512(z, _mm512_and_si512(_mm512_slli_epi64(z, 37), t3));
    z = _mm512_xor_si512(z, _mm512_srli_epi64(z, 43));
    const __m512d d = _mm512_cvtepu64_pd(z);  // round to nearest, as static_cast
    _mm512_storeu_pd(ready + k, _mm512_min_pd(_mm512_mul_pd(d, two_m64), below_one));
  }
}
#pragma GCC diagnostic pop
#endif

}  // namespace

void FastMt64::Twist() {
#if MCV_CPU_X86
  if (isa == KernelIsa::kAvx512 && CpuDetected().avx512dq) {
    TwistAvx512(mt_, ready_);
    next_ = 0;
    return;
  }
  if (isa != KernelIsa::kScalar) {  // AVX2 or AVX-512: AVX2 at least
    TwistAvx2(mt_, ready_);
    next_ = 0;
    return;
  }
#endif
  for (int i = 0; i < kN - kM; ++i) TwistWord(mt_, i, i + 1, i + kM);
  TwistTail(mt_, kN - kM);
  // Tempering and the conversion to [0, 1).
  constexpr double kBelowOne = 0x1.fffffffffffffp-1;
  for (int k = 0; k < kN; ++k) {
    uint64_t z = mt_[k];
    z ^= (z >> 29) & 0x5555555555555555ull;
    z ^= (z << 17) & 0x71D67FFFEDA60000ull;
    z ^= (z << 37) & 0xFFF7EEE000000000ull;
    z ^= z >> 43;
    const double r = static_cast<double>(z) * 0x1p-64;
    ready_[k] = r >= 1.0 ? kBelowOne : r;
  }
  next_ = 0;
}

void FastMt64::Fill(double* out, size_t n) {
  while (n > 0) {
    if (next_ >= kN) Twist();
    const size_t m = std::min<size_t>(n, static_cast<size_t>(kN - next_));
    std::memcpy(out, ready_ + next_, m * sizeof(double));
    next_ += static_cast<int>(m);
    out += m;
    n -= m;
  }
}

}  // namespace kernel_internal
}  // namespace mcv
