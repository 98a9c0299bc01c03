// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The inputs of mcv-fit-adjustment: the references (CSV lines
// "id,true_volume_cm3") and mcvolume's JSON measurement records. One reader
// for the tool and its tests; every malformed line is a FitInputError
// naming the file and line.
#pragma once

#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcv {

class FitInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FitReference {
  std::string id;
  double true_volume_cm3 = 0;
};

struct FitMeasurement {
  std::string id;  // "" when the record has none
  double volume_cm3 = 0;
};

// A finite number, the whole of `s` ("" and "null" are not numbers).
bool ParseFiniteDouble(const std::string& s, double* v);

// The references in file order. A first line that is not a volume is a
// header; blank lines and # comments are skipped. Throws FitInputError
// (`name`:line: what) on a line without a comma, a volume that is not a
// number after the first reference, or a volume that is not positive.
std::vector<FitReference> ReadReferences(std::istream& in, const std::string& name);

// The measurements of a stream of JSON records, read with json-glib: one
// record a line as mcvolume writes them, records over several lines (`jq .`
// output), any number of records one after another, or JSON arrays of
// records. Lines outside a JSON value that do not start one ('{' or '[') are
// skipped (the other lines of a log). Of each record (a JSON object; other
// keys are ignored) it takes "raw-volume" (before any adjustment) when it is
// a number, else "volume" (cm^3), and "object-id" (a whole number, or null
// or absent for none). Throws FitInputError (`name`:line: what) on text
// that is not JSON, a record that is not an object, a record with neither
// volume, or a field of the wrong type; a record whose volume is not
// positive is skipped with a line in *skipped.
std::vector<FitMeasurement> ReadMeasurements(std::istream& in, const std::string& name,
                                             std::vector<std::string>* skipped);

}  // namespace mcv
