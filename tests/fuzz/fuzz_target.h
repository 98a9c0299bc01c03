// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// What the fuzz targets share: the entry points libFuzzer (or the replay
// main) calls, the initialisation of the targets that run OpenCV, and how a
// target says that an input broke a rule.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv);

// Defines LLVMFuzzerInitialize for a target that runs OpenCV: OpenCV on
// one thread, under libFuzzer and in the replay alike.
#define MCV_FUZZ_OPENCV_ONE_THREAD()                   \
  extern "C" int LLVMFuzzerInitialize(int*, char***) { \
    cv::setNumThreads(1);                              \
    return 0;                                          \
  }

// MCV_FUZZ_VERBOSE=1 in the environment: the targets print what an input
// decoded to (for checking that a seed is the case it is meant to be).
inline bool FuzzVerbose() {
  static const bool verbose = std::getenv("MCV_FUZZ_VERBOSE") != nullptr;
  return verbose;
}

// A broken rule is a crash: libFuzzer keeps the input, the replay test fails.
#define MCV_FUZZ_CHECK(cond, ...)                                                   \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                            \
      std::fprintf(stderr, "\n");                                                   \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)
