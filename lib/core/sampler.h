// Point sequences in the unit cube: the paper's pseudo-random points, and
// randomized quasi-Monte Carlo (Sobol' points with a random linear matrix
// scramble and a digital shift), both seedable and reproducible.
#pragma once

#include <cstdint>
#include <memory>
#include <random>

namespace mcv {

enum class SamplerKind { kRandom, kSobol };

class Sampler {
 public:
  virtual ~Sampler() = default;
  // Restart as the independent randomization number `replicate` of `seed`.
  virtual void Reset(uint64_t seed, uint32_t replicate) = 0;
  // Next point, each coordinate in [0, 1).
  virtual void Next(double u[3]) = 0;
};

// Uniform pseudo-random points (the paper's), from std::mt19937_64.
class RandomSampler : public Sampler {
 public:
  void Reset(uint64_t seed, uint32_t replicate) override;
  void Next(double u[3]) override;

 private:
  std::mt19937_64 rng_;
};

// Three-dimensional Sobol' sequence (direction numbers of Joe and Kuo for
// dimensions 2 and 3), generated in Gray-code order, each randomization an
// independent Matousek linear matrix scramble plus digital shift: every point
// is uniform on the cube, so each randomization is an unbiased estimate and
// their spread gives the standard error.
class SobolSampler : public Sampler {
 public:
  SobolSampler();
  void Reset(uint64_t seed, uint32_t replicate) override;
  void Next(double u[3]) override;

  static constexpr int kBits = 32;

 private:
  uint32_t direction_[3][kBits];  // scrambled direction numbers
  uint32_t state_[3];
  uint32_t index_ = 0;
};

std::unique_ptr<Sampler> MakeSampler(SamplerKind kind);

// SplitMix64: a seed mixer for deriving independent streams.
uint64_t MixSeed(uint64_t x);

}  // namespace mcv
