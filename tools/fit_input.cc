// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "fit_input.h"

#include "core/record.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mcv {

namespace {

std::string Trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

std::string Where(const std::string& name, int line) {
  return name + ":" + std::to_string(line) + ": ";
}

// Calls each(line, number) with every line of `in`, trimmed, numbered from 1.
template <typename Each>
void ForEachLine(std::istream& in, const Each& each) {
  std::string line;
  int number = 0;
  while (std::getline(in, line)) each(Trim(line), ++number);
}

}  // namespace

bool ParseFiniteDouble(const std::string& s, double* v) {
  if (s.empty() || s == "null") return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

std::vector<FitReference> ReadReferences(std::istream& in, const std::string& name) {
  std::vector<FitReference> refs;
  ForEachLine(in, [&](const std::string& line, int number) {
    if (line.empty() || line[0] == '#') return;
    const size_t comma = line.find(',');
    if (comma == std::string::npos)
      throw FitInputError(Where(name, number) + "expected id,true_volume_cm3");
    const std::string id = Trim(line.substr(0, comma));
    double v;
    if (!ParseFiniteDouble(Trim(line.substr(comma + 1)), &v)) {
      if (refs.empty()) return;  // a header line
      throw FitInputError(Where(name, number) + "not a volume: " + line);
    }
    if (v <= 0) throw FitInputError(Where(name, number) + "volume must be positive");
    refs.push_back({id, v});
  });
  return refs;
}

std::vector<FitMeasurement> ReadMeasurements(std::istream& in, const std::string& name,
                                             std::vector<std::string>* skipped) {
  std::vector<FitMeasurement> measured;
  ForEachLine(in, [&](const std::string& line, int number) {
    if (line.empty() || line[0] != '{') return;
    MeasurementRecord r;
    std::string error;
    if (!RecordFromJson(line, &r, &error, RecordJson::kPartial))
      throw FitInputError(Where(name, number) + error);
    double v = r.raw_volume_cm3();
    if (!std::isfinite(v)) v = r.volume_cm3();
    if (!std::isfinite(v)) throw FitInputError(Where(name, number) + "no volume");
    if (v <= 0) {
      if (skipped) {
        char text[64];
        std::snprintf(text, sizeof text, "volume %g skipped", v);
        skipped->push_back(Where(name, number) + text);
      }
      return;
    }
    measured.push_back({r.object_id >= 0 ? std::to_string(r.object_id) : "", v});
  });
  return measured;
}

}  // namespace mcv
