// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The readers of mcv-fit-adjustment (tools/fit_input.h). The first byte
// picks what the rest is:
//   0: a measurements file (JSON lines); 1: a references file (CSV);
//   2: the fields of a measurement record (core/record.h), which is printed
//      with MeasurementRecord::ToJson, as the element writes it, and read
//      back by json-glib: as a line, pretty-printed over several lines as
//      `jq .` would, and both in a JSON array, one measurement each, with
//      the record's raw volume (bit for bit) and object id, whatever its
//      note and view names hold; and RecordFromJson gives a record that
//      prints as the same line.
// The readers return or throw FitInputError naming the file and line;
// nothing else. Each line of a measurements file also goes through
// RecordFromJson (exact): refused with a reason, or read to a record whose
// line reads back to itself.
#include "core/record.h"
#include "fit_input.h"
#include "fuzz_input.h"
#include "fuzz_target.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

namespace {

using mcv::fuzz::FuzzInput;

std::string Text(FuzzInput* in, int max) {
  std::string s(in->Int(0, max), '\0');
  in->Bytes(reinterpret_cast<uint8_t*>(&s[0]), s.size());
  return s;
}

double AnyDouble(FuzzInput* in) {
  const int kind = in->Int(0, 7);
  if (kind == 0) {  // any bit pattern: NaN, infinities, denormals
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = bits << 8 | in->Byte();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  if (kind == 1) return 0;
  const double mantissa = in->Real(-1, 1);
  return mantissa * std::pow(10.0, in->Int(-12, 12));
}

// The record's line over several lines, as `jq .` prints it: a line break
// and indent after '{', '[' and ',' and before '}' and ']', a space after
// ':', outside strings.
std::string Pretty(const std::string& line) {
  std::string out;
  bool in_string = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < line.size()) out += line[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '}' || c == ']') out += "\n";
    out += c;
    if (c == '"') in_string = true;
    else if (c == '{' || c == '[' || c == ',') out += "\n  ";
    else if (c == ':') out += ' ';
  }
  return out;
}

void RoundTrip(FuzzInput* in) {
  mcv::MeasurementRecord r;
  r.estimate.raw_volume_mm3 = AnyDouble(in);
  r.estimate.adjustment = AnyDouble(in);
  r.estimate.volume_mm3 = r.estimate.raw_volume_mm3 * r.estimate.adjustment;
  r.estimate.stderr_mm3 = AnyDouble(in);
  r.estimate.points = in->U32();
  r.estimate.hits = in->U32();
  r.views = in->Int(0, 5);
  r.complete = in->Bool();
  r.object_id = in->Bool() ? -1 : static_cast<int64_t>(in->U32());
  r.set_index = in->U32();
  r.density_g_cm3 = in->Bool() ? AnyDouble(in) : 0;
  r.sampler = Text(in, 12);
  r.bounds = Text(in, 12);
  for (int i = in->Int(0, 3); i > 0; --i) r.missing.push_back(Text(in, 16));
  for (int i = in->Int(0, 3); i > 0; --i) r.incomplete_views.push_back(Text(in, 16));
  r.note = Text(in, 200);
  // Drawn after the fields above, so that older seeds keep their meaning.
  r.pts_ns = in->Bool() ? -1 : static_cast<int64_t>(in->U32()) * 1000;
  r.running_time_ns = in->Bool() ? -1 : static_cast<int64_t>(in->U32()) * 1000;
  for (int i = in->Int(0, 2); i > 0; --i) r.shared_views.push_back(Text(in, 16));
  for (int i = in->Int(0, 2); i > 0; --i) r.inconsistent_views.push_back(Text(in, 16));
  for (int i = in->Int(0, 3); i > 0; --i) r.sets.push_back(in->U32());
  r.spread_mm3 = in->Bool() ? AnyDouble(in) : -1;
  r.estimate.box = {AnyDouble(in), AnyDouble(in), AnyDouble(in),
                    AnyDouble(in), AnyDouble(in), AnyDouble(in)};
  r.estimate.box_volume_mm3 = AnyDouble(in);
  const std::string line = r.ToJson();
  MCV_FUZZ_CHECK(line.find('\n') == std::string::npos, "a record of more than one line");
  {
    mcv::MeasurementRecord back;
    std::string error;
    MCV_FUZZ_CHECK(mcv::RecordFromJson(line, &back, &error), "%s: %s", error.c_str(), line.c_str());
    MCV_FUZZ_CHECK(back.ToJson() == line, "read back as %s: %s", back.ToJson().c_str(),
                   line.c_str());
  }

  // The line; the record pretty-printed; and both in an array.
  const std::string pretty = Pretty(line);
  std::istringstream stream(line + "\n" + pretty + "\n[" + line + ",\n" + pretty + "]\n");
  std::vector<std::string> skipped;
  std::vector<mcv::FitMeasurement> m;
  const double raw_cm3 = r.raw_volume_cm3(), volume_cm3 = r.volume_cm3();
  // The reader falls back to "volume" when "raw-volume" is not a number.
  const double expected = std::isfinite(raw_cm3) ? raw_cm3 : volume_cm3;
  try {
    m = mcv::ReadMeasurements(stream, "record", &skipped);
  } catch (const mcv::FitInputError& e) {
    MCV_FUZZ_CHECK(!std::isfinite(expected), "%s for %s", e.what(), pretty.c_str());
    return;
  }
  MCV_FUZZ_CHECK(std::isfinite(expected), "a measurement without a finite volume: %s",
                 line.c_str());
  if (expected <= 0) {
    MCV_FUZZ_CHECK(m.empty() && skipped.size() == 4, "volume %g not skipped: %s", expected,
                   line.c_str());
    return;
  }
  MCV_FUZZ_CHECK(m.size() == 4, "%zu measurements from four records: %s", m.size(), pretty.c_str());
  const std::string id = r.object_id >= 0 ? std::to_string(r.object_id) : "";
  for (const mcv::FitMeasurement& one : m) {
    MCV_FUZZ_CHECK(one.volume_cm3 == expected, "read %.17g, record holds %.17g: %s", one.volume_cm3,
                   expected, pretty.c_str());
    MCV_FUZZ_CHECK(one.id == id, "read id \"%s\", record holds \"%s\": %s", one.id.c_str(),
                   id.c_str(), pretty.c_str());
  }
}

// Every line RecordFromJson takes as a record is one ToJson reads back to
// itself; every other line is refused with a reason.
void ExactLines(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    mcv::MeasurementRecord r;
    std::string error;
    if (!mcv::RecordFromJson(line, &r, &error)) {
      MCV_FUZZ_CHECK(!error.empty(), "refused without a reason: %s", line.c_str());
      continue;
    }
    const std::string again = r.ToJson();
    mcv::MeasurementRecord back;
    MCV_FUZZ_CHECK(mcv::RecordFromJson(again, &back, &error), "%s: %s", error.c_str(),
                   again.c_str());
    MCV_FUZZ_CHECK(back.ToJson() == again, "read back as %s: %s", back.ToJson().c_str(),
                   again.c_str());
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 3;
  if (mode == 2) {
    FuzzInput in(data + 1, size - 1);
    RoundTrip(&in);
    return 0;
  }
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (mode == 0) ExactLines(text);
  std::istringstream stream(text);
  try {
    if (mode == 0) {
      std::vector<std::string> skipped;
      for (const mcv::FitMeasurement& m : mcv::ReadMeasurements(stream, "input.jsonl", &skipped))
        MCV_FUZZ_CHECK(std::isfinite(m.volume_cm3) && m.volume_cm3 > 0, "volume %g", m.volume_cm3);
    } else {
      for (const mcv::FitReference& r : mcv::ReadReferences(stream, "refs.csv"))
        MCV_FUZZ_CHECK(std::isfinite(r.true_volume_cm3) && r.true_volume_cm3 > 0, "volume %g",
                       r.true_volume_cm3);
    }
  } catch (const mcv::FitInputError& e) {
    const std::string what = e.what();
    MCV_FUZZ_CHECK(what.rfind(mode == 0 ? "input.jsonl:" : "refs.csv:", 0) == 0,
                   "the error does not name the file and line: %s", what.c_str());
  } catch (const std::exception& e) {
    MCV_FUZZ_CHECK(false, "a reader threw something else: %s", e.what());
  }
  return 0;
}
