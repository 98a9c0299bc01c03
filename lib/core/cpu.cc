// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/cpu.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace mcv {

namespace {

CpuFeatures Detect() {
  CpuFeatures f;
#if MCV_CPU_X86
  __builtin_cpu_init();
  f.popcnt = __builtin_cpu_supports("popcnt");
  f.avx2 = __builtin_cpu_supports("avx2");
  f.fma = __builtin_cpu_supports("fma");
  f.avx512f = __builtin_cpu_supports("avx512f");
  f.avx512bw = __builtin_cpu_supports("avx512bw");
  f.avx512dq = __builtin_cpu_supports("avx512dq");
  f.gfni = __builtin_cpu_supports("gfni");
#endif
  return f;
}

// The limit a process starts with: MCV_CPU_PATH, else none.
CpuPath LimitFromEnvironment() {
  const char* v = std::getenv("MCV_CPU_PATH");
  if (!v || !*v) return CpuPath::kAvx512;
  for (CpuPath p : {CpuPath::kScalar, CpuPath::kAvx2, CpuPath::kAvx512})
    if (std::strcmp(v, CpuPathName(p)) == 0) return p;
  std::fprintf(stderr, "MCV_CPU_PATH=%s: not scalar, avx2 or avx512; ignored\n", v);
  return CpuPath::kAvx512;
}

std::atomic<int>& Limit() {
  static std::atomic<int> limit(static_cast<int>(LimitFromEnvironment()));
  return limit;
}

}  // namespace

const CpuFeatures& CpuDetected() {
  static const CpuFeatures detected = Detect();
  return detected;
}

CpuFeatures CpuUsable() {
  CpuFeatures f = CpuDetected();
  const CpuPath limit = CpuPathLimit();
  if (limit < CpuPath::kAvx512) f.avx512f = f.avx512bw = f.avx512dq = f.gfni = false;
  if (limit < CpuPath::kAvx2) f = CpuFeatures();
  return f;
}

CpuPath SetCpuPathLimit(CpuPath path) {
  return static_cast<CpuPath>(Limit().exchange(static_cast<int>(path)));
}

CpuPath CpuPathLimit() { return static_cast<CpuPath>(Limit().load()); }

const char* CpuPathName(CpuPath path) {
  switch (path) {
    case CpuPath::kScalar: return "scalar";
    case CpuPath::kAvx2: return "avx2";
    case CpuPath::kAvx512: return "avx512";
  }
  return "?";
}

}  // namespace mcv
