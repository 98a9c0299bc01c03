#include "core/sampler.h"

namespace mcv {

uint64_t MixSeed(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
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

std::unique_ptr<Sampler> MakeSampler(SamplerKind kind) {
  if (kind == SamplerKind::kRandom) return std::make_unique<RandomSampler>();
  return std::make_unique<SobolSampler>(Scramble::kOwen);
}

}  // namespace mcv
