// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Point sequences in the unit cube: the paper's pseudo-random points, and
// randomized quasi-Monte Carlo (Sobol' points, randomized either by nested
// uniform "Owen" scrambling, the default, or by a random linear matrix
// scramble plus a digital shift), all seedable and reproducible.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>

namespace mcv {

// kSobol: Owen-scrambled Sobol' points (the default). The linear scramble
// is kept as SobolSampler(Scramble::kLinear), for comparisons.
enum class SamplerKind { kRandom, kSobol };

enum class Scramble { kOwen, kLinear };

class Sampler {
 public:
  virtual ~Sampler() = default;
  // Restart as the independent randomization number `replicate` of `seed`.
  virtual void Reset(uint64_t seed, uint32_t replicate) = 0;
  // Next point, each coordinate in [0, 1).
  virtual void Next(double u[3]) = 0;
  // The next n points, exactly the ones n calls of Next would give:
  // out[3 i + d] is coordinate d of point i. Samplers override it with a
  // batch generator; this default calls Next.
  virtual void Fill(double* out, size_t n);
  // The same n points as Fill, one array per coordinate: point i is
  // (x[i], y[i], z[i]).
  virtual void FillPlanar(double* x, double* y, double* z, size_t n);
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
// dimensions 2 and 3), in natural order (point i is the i-th point of the
// sequence up to a reordering inside aligned blocks of 2^k points: Gray-code
// order, so every such block is a (1, k, 3)-net).
// Each randomization is independent:
// - kOwen: nested uniform scrambling (Owen 1995) in the hash-based form of
//   Laine and Karras (2011) and Burley (2020): digit j of a coordinate is
//   flipped by a pseudo-random function of the seed and of digits 0..j-1.
//   Every point is uniform on the cube and the net structure is kept; the
//   variance for an indicator of a smooth solid falls as N^(-1-2/3) with a
//   smaller constant than the linear scramble's (docs/ACCURACY.md).
// - kLinear: a Matousek random lower-triangular linear matrix scramble plus
//   a digital shift, generated in Gray-code order.
// Either way each randomization is an unbiased estimate and their spread
// gives the standard error.
class SobolSampler : public Sampler {
 public:
  explicit SobolSampler(Scramble scramble = Scramble::kOwen);
  void Reset(uint64_t seed, uint32_t replicate) override;
  void Next(double u[3]) override;
  // Batch generation, bit-identical to Next: eight points at a time from one
  // Gray-code state (point 8 m + j is the state of 8 m XOR a fixed
  // combination of the three lowest direction numbers), the scramble and
  // the conversion vectorized with AVX2 where core/cpu.h allows it (chosen
  // at each call), else the same steps in scalar code.
  void Fill(double* out, size_t n) override;
  void FillPlanar(double* x, double* y, double* z, size_t n) override;
  Scramble scramble() const { return scramble_; }

  static constexpr int kBits = 32;
  // Whether Fill and FillPlanar use the AVX2 path now: the CPU has AVX2 and
  // core/cpu.h's limit allows it (tests hold it to the scalar path there).
  bool FillUsesAvx2() const;
  // Whether FillPlanar also uses the AVX-512 path now (AVX-512F/BW and GFNI,
  // sixteen points a step), the same way.
  bool FillUsesAvx512() const;

 private:
  Scramble scramble_;
  uint32_t direction_[3][kBits];  // linear: scrambled direction numbers; Owen: plain ones
  uint32_t state_[3];             // linear: current (shifted) point; Owen: unscrambled point
  uint64_t owen_seed_[3];         // Owen: per-coordinate scrambling seeds
  uint32_t block_[3][8];          // XOR of point 8 m + j with point 8 m, j = 0..7
  uint32_t rev_block_[3][8];      // the same, bit-reversed (for the Owen hash)
  uint32_t rev_direction_[3][kBits];
  uint32_t index_ = 0;

  // Eight points from the aligned index_ into x[0..8), y[0..8), z[0..8), by
  // AVX2 (FillUsesAvx2()) or scalar code.
  void Block8(double* x, double* y, double* z, bool avx2);
  void ReverseTables();
};

// The nested uniform scramble of one 32-bit coordinate (digits most
// significant first) under `seed`: a bijection on 32-bit words that flips
// digit j by a function of the seed and of the digits above it, ending with
// a digital shift by the seed's high word (which alone makes every point
// exactly uniform over seeds).
uint32_t OwenScramble(uint32_t x, uint64_t seed);

std::unique_ptr<Sampler> MakeSampler(SamplerKind kind);

// SplitMix64: a seed mixer for deriving independent streams.
uint64_t MixSeed(uint64_t x);

}  // namespace mcv
