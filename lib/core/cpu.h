// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// CPU dispatch, in one place: whether x86 SIMD code is compiled in, what the
// running CPU supports, and the one switch that holds every fast path to a
// lower one.
//
// Each fast path (the measurement kernel, core/kernel.h; the Sobol' sampler,
// core/sampler.h; the grey-threshold blur, segment/grey_fast.h) asks
// CpuUsable() at the moment it chooses its code, and gives the same bits on
// every path it can take: the switch only chooses which code computes them.
//
// The switch: SetCpuPathLimit(path) caps what CpuUsable() reports, for the
// whole process, from the next choice on; tests and benchmarks use it to run
// each path on a CPU that has a faster one. A process starts with the limit
// named by the environment variable MCV_CPU_PATH (`scalar`, `avx2` or
// `avx512`; unset: no limit), so a whole pipeline or test run, the golden
// records' included, can be held to a path without changing code:
//   MCV_CPU_PATH=scalar meson test -C build --suite golden
// (OpenCV, libm and GStreamer's orc keep dispatching on the CPU itself; a
// qemu CPU model holds them too, tests/golden/golden_test.cc says how).
#pragma once

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
// x86 SIMD code is compiled in (GCC or Clang: functions with
// __attribute__((target(...))), chosen at run time).
#define MCV_CPU_X86 1
#include <immintrin.h>
#else
#define MCV_CPU_X86 0
#endif

namespace mcv {

// The paths, slowest first. kScalar: no instruction beyond the compiler's
// baseline (SSE2 on x86-64), not even popcnt; kAvx2: AVX2, FMA and popcnt,
// no AVX-512; kAvx512: everything the CPU has.
enum class CpuPath { kScalar, kAvx2, kAvx512 };

// The instruction-set extensions the fast paths look at.
struct CpuFeatures {
  bool popcnt = false;
  bool avx2 = false, fma = false;
  bool avx512f = false, avx512bw = false, avx512dq = false;
  bool gfni = false;  // used with AVX-512 alone
};

// What the running CPU supports (all false where MCV_CPU_X86 is 0), whatever
// the limit. Detected once.
const CpuFeatures& CpuDetected();

// What the fast paths may use now: CpuDetected() less what the limit takes
// away (kAvx2 removes AVX-512 and GFNI, kScalar everything).
CpuFeatures CpuUsable();

// Caps CpuUsable() at `path` for the whole process; returns the limit it
// replaces. Not for use while another thread measures (a measurement that
// has chosen its path keeps it).
CpuPath SetCpuPathLimit(CpuPath path);
CpuPath CpuPathLimit();

// Holds the limit at `path` for its lifetime, then puts the previous one
// back (for a test or a benchmark of one path).
class ScopedCpuPathLimit {
 public:
  explicit ScopedCpuPathLimit(CpuPath path) : previous_(SetCpuPathLimit(path)) {}
  ~ScopedCpuPathLimit() { SetCpuPathLimit(previous_); }
  ScopedCpuPathLimit(const ScopedCpuPathLimit&) = delete;
  ScopedCpuPathLimit& operator=(const ScopedCpuPathLimit&) = delete;

 private:
  CpuPath previous_;
};

// "scalar", "avx2", "avx512".
const char* CpuPathName(CpuPath path);

}  // namespace mcv
