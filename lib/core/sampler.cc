// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/sampler.h"

#include "core/cpu.h"

namespace mcv {

uint64_t MixSeed(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void Sampler::Fill(double* out, size_t n) {
  for (size_t i = 0; i < n; ++i) Next(out + 3 * i);
}

void Sampler::FillPlanar(double* x, double* y, double* z, size_t n) {
  double u[3];
  for (size_t i = 0; i < n; ++i) {
    Next(u);
    x[i] = u[0];
    y[i] = u[1];
    z[i] = u[2];
  }
}

void RandomSampler::Reset(uint64_t seed, uint32_t replicate) {
  rng_.seed(MixSeed(seed ^ MixSeed(replicate)));
}

void RandomSampler::Next(double u[3]) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  u[0] = uniform(rng_);
  u[1] = uniform(rng_);
  u[2] = uniform(rng_);
}

namespace {

// Direction numbers m_k (odd, m_k < 2^k) of the first three Sobol'
// dimensions: the van der Corput sequence, then the primitive polynomials
// x + 1 and x^2 + x + 1 with initial values (1) and (1, 3) of Joe and Kuo's
// table (new-joe-kuo-6.21201, dimensions 2 and 3).
void UnscrambledDirections(uint32_t v[3][SobolSampler::kBits]) {
  constexpr int kBits = SobolSampler::kBits;
  for (int k = 0; k < kBits; ++k) v[0][k] = 1u << (kBits - 1 - k);
  const struct {
    int degree;
    uint32_t a;  // inner coefficients of the polynomial, as bits
    uint32_t m[2];
  } poly[2] = {{1, 0, {1, 0}}, {2, 1, {1, 3}}};
  for (int d = 0; d < 2; ++d) {
    const int s = poly[d].degree;
    uint64_t m[kBits + 1];
    for (int k = 1; k <= s; ++k) m[k] = poly[d].m[k - 1];
    for (int k = s + 1; k <= kBits; ++k) {
      uint64_t mk = m[k - s] ^ (m[k - s] << s);
      for (int j = 1; j < s; ++j)
        if ((poly[d].a >> (s - 1 - j)) & 1u) mk ^= m[k - j] << j;
      m[k] = mk;
    }
    for (int k = 1; k <= kBits; ++k) v[d + 1][k - 1] = static_cast<uint32_t>(m[k] << (kBits - k));
  }
}

inline uint32_t Parity(uint32_t x) { return static_cast<uint32_t>(__builtin_parity(x)); }

inline uint32_t ReverseBits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Point 8 m + j of a Gray-code sequence is point 8 m XOR the direction
// numbers of the bits of gray(8 m + j) XOR gray(8 m) = j XOR (j >> 1), which
// does not depend on m.
void FillBlockTable(const uint32_t v[3][SobolSampler::kBits], uint32_t table[3][8]) {
  for (int d = 0; d < 3; ++d) {
    for (int j = 0; j < 8; ++j) {
      const int g = j ^ (j >> 1);
      uint32_t x = 0;
      for (int b = 0; b < 3; ++b)
        if ((g >> b) & 1) x ^= v[d][b];
      table[d][j] = x;
    }
  }
}

}  // namespace

uint32_t OwenScramble(uint32_t x, uint64_t seed) {
  // With the digits reversed, digit j is bit j counted from the least
  // significant end; each step below changes bit j only by a function of the
  // bits below it (multiplication by an odd or even constant, addition), so
  // the map is a nested (tree) permutation: Owen's scrambling with the
  // per-node random flips drawn from a hash (Laine and Karras 2011, in the
  // improved constants of Vegdahl 2021 after Burley 2020).
  const uint32_t s = static_cast<uint32_t>(seed);
  x = ReverseBits(x);
  x ^= x * 0x3d20adeau;
  x += s;
  x *= (s >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  x ^= static_cast<uint32_t>(seed >> 32);  // digital shift: exact uniformity
  return ReverseBits(x);
}

SobolSampler::SobolSampler(Scramble scramble) : scramble_(scramble) { Reset(0, 0); }

void SobolSampler::Reset(uint64_t seed, uint32_t replicate) {
  uint32_t v[3][kBits];
  UnscrambledDirections(v);
  std::mt19937_64 rng(MixSeed(seed ^ MixSeed(0x5eed0000ull + replicate)));
  if (scramble_ == Scramble::kOwen) {
    for (int d = 0; d < 3; ++d) {
      for (int k = 0; k < kBits; ++k) direction_[d][k] = v[d][k];
      state_[d] = 0;
      owen_seed_[d] = rng();
    }
    index_ = 0;
    FillBlockTable(direction_, block_);
    ReverseTables();
    return;
  }
  for (int d = 0; d < 3; ++d) {
    // Random lower-triangular binary matrix with unit diagonal, acting on the
    // digits (most significant first): row j mixes digits 0..j.
    uint32_t rows[kBits];
    for (int j = 0; j < kBits; ++j) {
      const uint32_t below = j == 0 ? 0u : static_cast<uint32_t>(rng()) & ~(0xffffffffu >> j);
      rows[j] = below | (1u << (kBits - 1 - j));
    }
    for (int k = 0; k < kBits; ++k) {
      uint32_t out = 0;
      for (int j = 0; j < kBits; ++j) out |= Parity(rows[j] & v[d][k]) << (kBits - 1 - j);
      direction_[d][k] = out;
    }
    state_[d] = static_cast<uint32_t>(rng());  // the digital shift
  }
  index_ = 0;
  FillBlockTable(direction_, block_);
  ReverseTables();
}

void SobolSampler::ReverseTables() {
  for (int d = 0; d < 3; ++d) {
    for (int j = 0; j < 8; ++j) rev_block_[d][j] = ReverseBits(block_[d][j]);
    for (int k = 0; k < kBits; ++k) rev_direction_[d][k] = ReverseBits(direction_[d][k]);
  }
}

void SobolSampler::Next(double u[3]) {
  constexpr double kScale = 1.0 / 4294967296.0;
  if (scramble_ == Scramble::kOwen) {
    for (int d = 0; d < 3; ++d)
      u[d] = (static_cast<double>(OwenScramble(state_[d], owen_seed_[d])) + 0.5) * kScale;
  } else {
    for (int d = 0; d < 3; ++d) u[d] = (static_cast<double>(state_[d]) + 0.5) * kScale;
  }
  // Gray-code step: flip the direction number of the lowest zero bit.
  const int c = __builtin_ctz(~index_);
  for (int d = 0; d < 3; ++d) state_[d] ^= direction_[d][c];
  ++index_;
}

namespace {

constexpr double kCellScale = 1.0 / 4294967296.0;

#if MCV_CPU_X86
// OwenScramble's keys of one coordinate, as lane values: from its seed the
// addend, the odd multiplier and the digital shift; and the hash's three
// multipliers.
struct OwenKeys {
  int add, mul, shift;
  explicit OwenKeys(uint64_t seed)
      : add(static_cast<int>(static_cast<uint32_t>(seed))),
        mul(static_cast<int>((static_cast<uint32_t>(seed) >> 16) | 1u)),
        shift(static_cast<int>(static_cast<uint32_t>(seed >> 32))) {}
};
constexpr int kOwenMix[3] = {0x3d20adea, 0x05526c56, 0x53a22864};

// Bit reversal of each 32-bit lane: bytes reversed by a shuffle, the bits of
// each byte by two nibble lookups.
__attribute__((target("avx2"))) inline __m256i ReverseBits8(__m256i x) {
  const __m256i bytes = _mm256_setr_epi8(3, 2, 1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12, 3, 2,
                                         1, 0, 7, 6, 5, 4, 11, 10, 9, 8, 15, 14, 13, 12);
  // rev4(n) in the high nibble, and in the low nibble.
  const __m256i rev_hi = _mm256_setr_epi8(0x00, 0x80, 0x40, 0xc0, 0x20, 0xa0, 0x60, 0xe0, 0x10,
                                          0x90, 0x50, 0xd0, 0x30, 0xb0, 0x70, 0xf0, 0x00, 0x80,
                                          0x40, 0xc0, 0x20, 0xa0, 0x60, 0xe0, 0x10, 0x90, 0x50,
                                          0xd0, 0x30, 0xb0, 0x70, 0xf0);
  const __m256i rev_lo = _mm256_setr_epi8(0x0, 0x8, 0x4, 0xc, 0x2, 0xa, 0x6, 0xe, 0x1, 0x9, 0x5,
                                          0xd, 0x3, 0xb, 0x7, 0xf, 0x0, 0x8, 0x4, 0xc, 0x2, 0xa,
                                          0x6, 0xe, 0x1, 0x9, 0x5, 0xd, 0x3, 0xb, 0x7, 0xf);
  const __m256i nibble = _mm256_set1_epi8(0x0f);
  x = _mm256_shuffle_epi8(x, bytes);
  const __m256i lo = _mm256_and_si256(x, nibble);
  const __m256i hi = _mm256_and_si256(_mm256_srli_epi16(x, 4), nibble);
  return _mm256_or_si256(_mm256_shuffle_epi8(rev_hi, lo), _mm256_shuffle_epi8(rev_lo, hi));
}

// OwenScramble on eight lanes, step for step.
__attribute__((target("avx2"))) inline __m256i OwenScramble8(__m256i x, uint64_t seed) {
  const OwenKeys key(seed);
  x = ReverseBits8(x);
  x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(kOwenMix[0])));
  x = _mm256_add_epi32(x, _mm256_set1_epi32(key.add));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(key.mul));
  x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(kOwenMix[1])));
  x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, _mm256_set1_epi32(kOwenMix[2])));
  x = _mm256_xor_si256(x, _mm256_set1_epi32(key.shift));
  return ReverseBits8(x);
}

// (double(x) + 0.5) / 2^32 of four unsigned lanes: x - 2^31 converted as a
// signed integer, plus 2^31 + 0.5, all exact; the scaling by a power of two
// too.
__attribute__((target("avx2"))) inline __m256d CellCentre4(__m128i x) {
  const __m128i bias = _mm_set1_epi32(static_cast<int>(0x80000000u));
  const __m256d d = _mm256_cvtepi32_pd(_mm_xor_si128(x, bias));
  return _mm256_mul_pd(_mm256_add_pd(d, _mm256_set1_pd(2147483648.5)), _mm256_set1_pd(kCellScale));
}

// Eight points of a block: the state of point 8 m (unscrambled for Owen)
// XOR the block table, scrambled, as cell centres.
__attribute__((target("avx2"))) void Block8Avx2(const uint32_t state[3], const uint32_t block[3][8],
                                                const uint64_t owen_seed[3], bool owen,
                                                double* out[3]) {
  for (int d = 0; d < 3; ++d) {
    __m256i x = _mm256_xor_si256(_mm256_set1_epi32(static_cast<int>(state[d])),
                                 _mm256_loadu_si256(reinterpret_cast<const __m256i*>(block[d])));
    if (owen) x = OwenScramble8(x, owen_seed[d]);
    _mm256_storeu_pd(out[d], CellCentre4(_mm256_castsi256_si128(x)));
    _mm256_storeu_pd(out[d] + 4, CellCentre4(_mm256_extracti128_si256(x, 1)));
  }
}

// Many blocks at once into planar arrays, the constants held in registers.
// The Owen hash starts by reversing the bits of state XOR table, which is
// Rev(state) XOR Rev(table): the reversed state is stepped alongside, with
// reversed tables, and the first reversal disappears.
__attribute__((target("avx2"))) void BlocksPlanarAvx2(
    uint32_t state[3], uint32_t* index, const uint32_t block[3][8], const uint32_t rev_block[3][8],
    const uint32_t dir[3][SobolSampler::kBits], const uint32_t rev_dir[3][SobolSampler::kBits],
    const uint64_t owen_seed[3], bool owen, size_t blocks, double* out[3]) {
  __m256i table[3], vs[3], vm[3], shift[3];
  uint32_t rs[3];
  for (int d = 0; d < 3; ++d) {
    table[d] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(owen ? rev_block[d] : block[d]));
    const OwenKeys key(owen_seed[d]);
    vs[d] = _mm256_set1_epi32(key.add);
    vm[d] = _mm256_set1_epi32(key.mul);
    shift[d] = _mm256_set1_epi32(key.shift);
    rs[d] = ReverseBits(state[d]);
  }
  __m256i mix[3];
  for (int j = 0; j < 3; ++j) mix[j] = _mm256_set1_epi32(kOwenMix[j]);
  for (size_t b = 0; b < blocks; ++b) {
    for (int d = 0; d < 3; ++d) {
      __m256i x;
      if (owen) {
        x = _mm256_xor_si256(_mm256_set1_epi32(static_cast<int>(rs[d])), table[d]);
        x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, mix[0]));
        x = _mm256_add_epi32(x, vs[d]);
        x = _mm256_mullo_epi32(x, vm[d]);
        x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, mix[1]));
        x = _mm256_xor_si256(x, _mm256_mullo_epi32(x, mix[2]));
        x = ReverseBits8(_mm256_xor_si256(x, shift[d]));
      } else {
        x = _mm256_xor_si256(_mm256_set1_epi32(static_cast<int>(state[d])), table[d]);
      }
      _mm256_storeu_pd(out[d] + 8 * b, CellCentre4(_mm256_castsi256_si128(x)));
      _mm256_storeu_pd(out[d] + 8 * b + 4, CellCentre4(_mm256_extracti128_si256(x, 1)));
    }
    const int k = __builtin_ctz(~(*index + 7u));
    for (int d = 0; d < 3; ++d) {
      state[d] ^= block[d][7] ^ dir[d][k];
      rs[d] ^= rev_block[d][7] ^ rev_dir[d][k];
    }
    *index += 8;
  }
}

// Two blocks (sixteen points) per step with AVX-512: lanes 0..7 are block b,
// lanes 8..15 block b + 1 (its state one Gray-code step on). The same Owen
// hash; the bit reversal of each 32-bit lane by one GFNI affine transform
// (the bits of each byte reversed) and one byte shuffle; the cell centre by
// the exact unsigned conversion (vcvtudq2pd), plus 0.5, times 2^-32, all
// exact: the same doubles as the scalar path.
// (GCC 12's AVX-512 headers trip -W[maybe-]uninitialized on their own
// _mm512_undefined_* placeholders; nothing here reads an uninitialized value.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
__attribute__((target("avx512f,avx512bw,gfni,avx2"))) void BlocksPlanarAvx512(
    uint32_t state[3], uint32_t* index, const uint32_t block[3][8], const uint32_t rev_block[3][8],
    const uint32_t dir[3][SobolSampler::kBits], const uint32_t rev_dir[3][SobolSampler::kBits],
    const uint64_t owen_seed[3], bool owen, size_t pairs, double* out[3]) {
  __m512i table[3], vs[3], vm[3], shift[3];
  uint32_t rs[3];
  for (int d = 0; d < 3; ++d) {
    const __m256i t = _mm256_loadu_si256(
        reinterpret_cast<const __m256i*>(owen ? rev_block[d] : block[d]));
    table[d] = _mm512_inserti64x4(_mm512_castsi256_si512(t), t, 1);
    const OwenKeys key(owen_seed[d]);
    vs[d] = _mm512_set1_epi32(key.add);
    vm[d] = _mm512_set1_epi32(key.mul);
    shift[d] = _mm512_set1_epi32(key.shift);
    rs[d] = ReverseBits(state[d]);
  }
  __m512i mix[3];
  for (int j = 0; j < 3; ++j) mix[j] = _mm512_set1_epi32(kOwenMix[j]);
  const __m512i rev_byte_bits = _mm512_set1_epi64(0x8040201008040201ll);
  const __m512i rev_bytes = _mm512_set_epi8(12, 13, 14, 15, 8, 9, 10, 11, 4, 5, 6, 7, 0, 1, 2, 3,
                                            12, 13, 14, 15, 8, 9, 10, 11, 4, 5, 6, 7, 0, 1, 2, 3,
                                            12, 13, 14, 15, 8, 9, 10, 11, 4, 5, 6, 7, 0, 1, 2, 3,
                                            12, 13, 14, 15, 8, 9, 10, 11, 4, 5, 6, 7, 0, 1, 2, 3);
  const __m512d half = _mm512_set1_pd(0.5), scale = _mm512_set1_pd(kCellScale);
  for (size_t b = 0; b < pairs; ++b) {
    // The states of the two blocks: s0 now, s1 one step on, s2 after both.
    const int k0 = __builtin_ctz(~(*index + 7u));
    const int k1s = __builtin_ctz(~(*index + 15u));
    for (int d = 0; d < 3; ++d) {
      const uint32_t s0 = owen ? rs[d] : state[d];
      const uint32_t s1 = owen ? s0 ^ rev_block[d][7] ^ rev_dir[d][k0]
                               : s0 ^ block[d][7] ^ dir[d][k0];
      __m512i x = _mm512_xor_si512(_mm512_mask_set1_epi32(_mm512_set1_epi32(static_cast<int>(s0)),
                                                          0xFF00, static_cast<int>(s1)),
                                   table[d]);
      if (owen) {
        x = _mm512_xor_si512(x, _mm512_mullo_epi32(x, mix[0]));
        x = _mm512_add_epi32(x, vs[d]);
        x = _mm512_mullo_epi32(x, vm[d]);
        x = _mm512_xor_si512(x, _mm512_mullo_epi32(x, mix[1]));
        x = _mm512_xor_si512(x, _mm512_mullo_epi32(x, mix[2]));
        x = _mm512_xor_si512(x, shift[d]);
        x = _mm512_shuffle_epi8(_mm512_gf2p8affine_epi64_epi8(x, rev_byte_bits, 0), rev_bytes);
      }
      const __m512d lo = _mm512_cvtepu32_pd(_mm512_castsi512_si256(x));
      const __m512d hi = _mm512_cvtepu32_pd(_mm512_extracti64x4_epi64(x, 1));
      _mm512_storeu_pd(out[d] + 16 * b, _mm512_mul_pd(_mm512_add_pd(lo, half), scale));
      _mm512_storeu_pd(out[d] + 16 * b + 8, _mm512_mul_pd(_mm512_add_pd(hi, half), scale));
      state[d] ^= block[d][7] ^ dir[d][k0];
      state[d] ^= block[d][7] ^ dir[d][k1s];
      rs[d] ^= rev_block[d][7] ^ rev_dir[d][k0];
      rs[d] ^= rev_block[d][7] ^ rev_dir[d][k1s];
    }
    *index += 16;
  }
}
#pragma GCC diagnostic pop
#endif

}  // namespace

bool SobolSampler::FillUsesAvx2() const { return CpuUsable().avx2; }

bool SobolSampler::FillUsesAvx512() const {
  const CpuFeatures cpu = CpuUsable();
  return cpu.avx2 && cpu.avx512f && cpu.avx512bw && cpu.gfni;
}

void SobolSampler::Block8(double* x, double* y, double* z, bool avx2) {
  const bool owen = scramble_ == Scramble::kOwen;
  double* out[3] = {x, y, z};
#if MCV_CPU_X86
  if (avx2) {
    Block8Avx2(state_, block_, owen_seed_, owen, out);
  } else
#else
  (void)avx2;
#endif
  {
    for (int d = 0; d < 3; ++d) {
      for (int j = 0; j < 8; ++j) {
        const uint32_t v = state_[d] ^ block_[d][j];
        out[d][j] = (static_cast<double>(owen ? OwenScramble(v, owen_seed_[d]) : v) + 0.5) *
                    kCellScale;
      }
    }
  }
  // Step to point 8 (m + 1): point 8 m + 7, then the Gray-code step.
  const int k = __builtin_ctz(~(index_ + 7u));
  for (int d = 0; d < 3; ++d) state_[d] ^= block_[d][7] ^ direction_[d][k];
  index_ += 8;
}

void SobolSampler::Fill(double* out, size_t n) {
  // Point by point up to the next multiple of eight, and for the tail.
  while (n > 0 && (index_ & 7u) != 0) {
    Next(out);
    out += 3;
    --n;
  }
  alignas(32) double c[3][8];
  const bool avx2 = FillUsesAvx2();
  for (; n >= 8; n -= 8, out += 24) {
    Block8(c[0], c[1], c[2], avx2);
    for (int j = 0; j < 8; ++j) {
      out[3 * j] = c[0][j];
      out[3 * j + 1] = c[1][j];
      out[3 * j + 2] = c[2][j];
    }
  }
  for (; n > 0; --n, out += 3) Next(out);
}

void SobolSampler::FillPlanar(double* x, double* y, double* z, size_t n) {
  double u[3];
  size_t i = 0;
  for (; i < n && (index_ & 7u) != 0; ++i) {
    Next(u);
    x[i] = u[0];
    y[i] = u[1];
    z[i] = u[2];
  }
  const bool avx2 = FillUsesAvx2();
#if MCV_CPU_X86
  if (FillUsesAvx512() && i + 16 <= n) {
    const size_t pairs = (n - i) / 16;
    double* out[3] = {x + i, y + i, z + i};
    BlocksPlanarAvx512(state_, &index_, block_, rev_block_, direction_, rev_direction_, owen_seed_,
                       scramble_ == Scramble::kOwen, pairs, out);
    i += 16 * pairs;
  }
  if (avx2 && i + 8 <= n) {
    const size_t blocks = (n - i) / 8;
    double* out[3] = {x + i, y + i, z + i};
    BlocksPlanarAvx2(state_, &index_, block_, rev_block_, direction_, rev_direction_, owen_seed_,
                     scramble_ == Scramble::kOwen, blocks, out);
    i += 8 * blocks;
  }
#endif
  for (; i + 8 <= n; i += 8) Block8(x + i, y + i, z + i, avx2);
  for (; i < n; ++i) {
    Next(u);
    x[i] = u[0];
    y[i] = u[1];
    z[i] = u[2];
  }
}

std::unique_ptr<Sampler> MakeSampler(SamplerKind kind) {
  if (kind == SamplerKind::kRandom) return std::make_unique<RandomSampler>();
  return std::make_unique<SobolSampler>(Scramble::kOwen);
}

}  // namespace mcv
