// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <sys/stat.h>

namespace mcv::fuzz {

std::string ScratchPath(const std::string& suffix) {
  struct stat st;
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = stat("/dev/shm", &st) == 0 && S_ISDIR(st.st_mode)
                              ? "/dev/shm"
                              : (tmp && *tmp ? tmp : "/tmp");
  return dir + "/mcv-fuzz-" + std::to_string(getpid()) + suffix;
}

std::string WriteScratch(const uint8_t* data, size_t size, const std::string& suffix) {
  const std::string path = ScratchPath(suffix);
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path);
  const bool ok = (size == 0 || std::fwrite(data, 1, size, f) == size);
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path);
  return path;
}

ScratchFile WriteScratchFile(const uint8_t* data, size_t size, const char* const (&suffixes)[4]) {
  const uint8_t choice = data[0];
  return {choice, WriteScratch(data + 1, size - 1, suffixes[choice % 4])};
}

}  // namespace mcv::fuzz
