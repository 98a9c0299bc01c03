// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "calib/fingerprint.h"

#include <cstdio>
#include <string>

namespace mcv {

namespace {

// `v` with `decimals` digits after the point, a rounded negative zero
// written as zero.
std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

void Numbers(std::string* out, const char* key, const double* v, size_t n, int decimals) {
  *out += key;
  for (size_t i = 0; i < n; ++i) *out += " " + Fixed(v[i], decimals);
  *out += '\n';
}

}  // namespace

std::string CanonicalCameras(const std::vector<const Camera*>& cameras) {
  std::string out;
  for (size_t i = 0; i < cameras.size(); ++i) {
    out += "camera " + std::to_string(i);
    const Camera* c = cameras[i];
    if (!c) {
      out += " none\n";
      continue;
    }
    out += "\nsize " + std::to_string(c->width) + " " + std::to_string(c->height) + "\n";
    Numbers(&out, "K", c->K.val, 9, 6);
    // An ideal lens written as no coefficients, 5 zeros or 14 zeros is one lens.
    size_t n = c->distortion.size();
    while (n > 0 && Fixed(c->distortion[n - 1], 9) == Fixed(0.0, 9)) --n;
    Numbers(&out, "distortion", c->distortion.data(), n, 9);
    Numbers(&out, "R", c->R.val, 9, 9);
    Numbers(&out, "t", c->t.val, 3, 6);
  }
  return out;
}

}  // namespace mcv
