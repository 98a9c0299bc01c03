// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The measurement record (docs/RECORD.md): the same fields on the bus, in
// the meta and as one JSON object per line of the text output.
#pragma once

#include "core/estimator.h"
#include "core/view.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mcv {

struct MeasurementRecord {
  VolumeEstimate estimate;  // mm^3 inside; the record speaks cm^3
  int views = 0;            // views that took part
  bool complete = false;    // every view had a usable silhouette not cut by the border
  int64_t object_id = -1;   // -1: none assigned
  uint64_t set_index = 0;   // count of frame sets measured, from 0
  int64_t pts_ns = -1;      // PTS of the frame set, -1 when none
  int64_t running_time_ns = -1;
  double density_g_cm3 = 0;                   // 0: no mass reported
  std::vector<std::string> missing;           // views that had no frame in the set
  std::vector<std::string> incomplete_views;  // views whose silhouette is empty or cut
  // Several objects: views whose silhouette of this object merges with a
  // neighbour's (the volume is then an upper bound; see SeparateObjects).
  std::vector<std::string> shared_views;
  // Views whose silhouette the other views' silhouettes and the calibration
  // cannot explain (core/consistency.h): swapped or moved cameras, frames of
  // another rig or moment. The record is then not complete.
  std::vector<std::string> inconsistent_views;
  std::string sampler;  // "random" / "sobol"
  std::string bounds;   // "paper" / "tight"
  std::string note;     // why a measurement could not be made, empty otherwise
  // Identity: which record, of which lane, when, by which software, seed and
  // cameras (the element stamps them; lib's own callers may leave them empty).
  std::string id;              // unique across restarts and lanes (RecordId)
  std::string utc;             // capture time of the set, FormatUtc's ISO 8601
  std::string lane;            // mcvolume's lane-id
  std::string software;        // the project's version
  uint64_t seed = 0;           // mcvolume's seed the set was measured with
  std::string calibration;     // SHA-256 of the cameras in use (calib/fingerprint.h)
  std::vector<uint64_t> sets;  // per-object records: the sets combined
  double spread_mm3 = -1;      // per-object records: sd of the per-set volumes (< 0: one set)
  // combine=passage records (core/passage.h); < 0: not a passage record.
  int views_used = -1;                // views fused over the object's passage
  double alignment_residual_mm = -1;  // RMS of the sets' placements about a steady belt
  double set_volume_mm3 = -1;         // the sets' median, beside the passage volume

  double volume_cm3() const { return estimate.volume_mm3 / 1000.0; }
  double stderr_cm3() const { return estimate.stderr_mm3 / 1000.0; }
  double raw_volume_cm3() const { return estimate.raw_volume_mm3 / 1000.0; }
  double box_volume_cm3() const { return estimate.box_volume_mm3 / 1000.0; }
  bool has_mass() const { return density_g_cm3 > 0; }
  double mass_g() const { return volume_cm3() * density_g_cm3; }

  // One line of JSON (no trailing newline), the fields of docs/RECORD.md in
  // the order VisitFields gives them.
  std::string ToJson() const;
};

// The one list of the record's fields: VisitFields shows a visitor each field
// by its name in docs/RECORD.md and its value as the record reports it (cm^3,
// g, ns), in the order of the JSON line. The JSON line, the bus message and
// the meta are written by visitors; RecordFromJson reads by one. Optional
// fields (mass, sets, spread, the passage's fields, note) are shown only when the record holds
// them, and then with a non-null `present`.
//
// A visitor that fills a record (Fills() true) is shown every field, the
// optional ones with *present false; it sets the values (and *present) it
// read, and VisitFields stores them back into the record.
class RecordFieldVisitor {
 public:
  virtual ~RecordFieldVisitor() = default;
  virtual bool Fills() const { return false; }
  // Called by VisitFields when a filled value cannot be held by the record
  // (a volume beyond what mm^3 hold, a mass no density gives, a hit fraction
  // that is not hits / points).
  virtual void Refuse(const char* name, const std::string& why) { (void)name, (void)why; }

  // A double; not finite is null in JSON.
  virtual void Number(const char* name, double& value, bool* present) = 0;
  // A count of 64 bits (the message's guint64).
  virtual void Count(const char* name, uint64_t& value) = 0;
  // A count of a few (the message's guint).
  virtual void SmallCount(const char* name, int& value) = 0;
  // The same, optional (shown only when the record holds it, with a
  // non-null `present`): writers need not tell it from SmallCount, a
  // visitor that fills a record does.
  virtual void OptionalCount(const char* name, int& value, bool* present) {
    (void)present;
    SmallCount(name, value);
  }
  // An id, < 0 for none (null in JSON, -1 in the message).
  virtual void IntegerOrNull(const char* name, int64_t& value) = 0;
  // A time in ns, < 0 for none (null in JSON, GST_CLOCK_TIME_NONE in the message).
  virtual void TimeOrNull(const char* name, int64_t& ns) = 0;
  virtual void Flag(const char* name, bool& value) = 0;
  virtual void Text(const char* name, std::string& value, bool* present) = 0;
  // View names.
  virtual void Names(const char* name, std::vector<std::string>& value) = 0;
  // x_l, x_u, y_l, y_u, z_l, z_u in mm.
  virtual void BoxField(const char* name, Box& value) = 0;
  // Indices of frame sets.
  virtual void SetList(const char* name, std::vector<uint64_t>& value, bool* present) = 0;
};

void VisitFields(const MeasurementRecord& r, RecordFieldVisitor& v);

// How RecordFromJson reads a line.
enum class RecordJson {
  kExact,    // every field of the record and no other: ToJson's lines
  kPartial,  // fields may be absent (numbers are then NaN, ids and times none)
             // and keys that are no field are skipped: lines of other writers
};

// The record of one JSON line as ToJson writes it (its numbers, strings with
// JsonString's escapes, true/false/null, arrays of numbers or strings); with
// kExact, ToJson of the result is the line again. False with *error naming
// what is wrong (the field, the offset in the line) on anything else.
bool RecordFromJson(const std::string& line, MeasurementRecord* out, std::string* error,
                    RecordJson mode = RecordJson::kExact);

// What every record of one element carries beside its set (FrameSetParams).
struct RecordIdentity {
  std::string lane;
  std::string software;
  std::string calibration;
};

// A time in microseconds since the Unix epoch as ISO 8601 UTC with
// microseconds: "2026-12-21T20:31:14.123456Z" (years 0000-9999; a time
// outside them is clamped to the nearest).
std::string FormatUtc(int64_t unix_us);

// The record's id: "<lane>/<utc>/<set>/<n>", n the object's id when it has
// one, else the record's place among the records of its set (several
// objects in one set, trigger=every-set). Unique across restarts (the utc)
// and lanes given distinct lane-ids.
std::string RecordId(const MeasurementRecord& r, uint64_t n);

// Gives each record its id: records of one set (the same `set`) without an
// object id are numbered in order from 0.
void AssignRecordIds(std::vector<MeasurementRecord>* records);

// Quotes a string for JSON.
std::string JsonString(const std::string& s);

}  // namespace mcv
