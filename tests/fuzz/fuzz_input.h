// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Reads a fuzz input as a stream of choices: small integers, fractions and
// byte runs taken from the front, the rest left for bulk data (pixels,
// file bytes). An exhausted input gives zeros, so every input is valid.
// Each choice is one call: never two in one expression, whose order of
// evaluation C++ leaves open (the replay build must read the same choices).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace mcv::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t remaining() const { return size_ - pos_; }
  const uint8_t* rest() const { return data_ + pos_; }

  uint8_t Byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | Byte();
    return v;
  }
  bool Bool() { return Byte() & 1; }
  // An integer in [lo, hi] (lo <= hi).
  int Int(int lo, int hi) {
    const uint32_t span = static_cast<uint32_t>(hi - lo) + 1;
    uint32_t v;
    if (span <= 256) {
      v = Byte();
    } else if (span <= 65536) {
      v = Byte();
      v = v << 8 | Byte();
    } else {
      v = U32();
    }
    return lo + static_cast<int>(v % span);
  }
  // A value in [lo, hi], 16 bits of resolution.
  double Real(double lo, double hi) {
    uint32_t v = Byte();
    v = v << 8 | Byte();
    return lo + v / 65535.0 * (hi - lo);
  }
  // Copies up to n bytes into out; the missing ones are zero.
  void Bytes(uint8_t* out, size_t n) {
    const size_t k = std::min(n, remaining());
    if (k) std::memcpy(out, data_ + pos_, k);
    if (n > k) std::memset(out + k, 0, n - k);
    pos_ += k;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// A file name for the bytes of one input, private to this process, in
// memory when /dev/shm exists.
std::string ScratchPath(const std::string& suffix);
// Writes the bytes to ScratchPath(suffix) and returns the path.
std::string WriteScratch(const uint8_t* data, size_t size, const std::string& suffix);

// A file input: its first byte picks the file's suffix, suffixes[byte % 4]
// (its higher bits are left for the target's other choices), the bytes after
// it are the file, written with WriteScratch. size must be at least 1.
struct ScratchFile {
  uint8_t choice;    // the first byte
  std::string path;  // where the rest was written
};
ScratchFile WriteScratchFile(const uint8_t* data, size_t size, const char* const (&suffixes)[4]);

}  // namespace mcv::fuzz
