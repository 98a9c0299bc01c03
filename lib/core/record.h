// The measurement record (DESIGN.md "Measurement record"): the same fields on
// the bus, in the meta and as one JSON object per line of the text output.
#pragma once

#include "core/estimator.h"

#include <cstdint>
#include <string>
#include <vector>

namespace mcv {

struct MeasurementRecord {
  VolumeEstimate estimate;     // mm^3 inside; the record speaks cm^3
  int views = 0;               // views that took part
  bool complete = false;       // every view had a usable silhouette not cut by the border
  int64_t object_id = -1;      // -1: none assigned
  uint64_t set_index = 0;      // count of frame sets measured, from 0
  int64_t pts_ns = -1;         // PTS of the frame set, -1 when none
  int64_t running_time_ns = -1;
  double density_g_cm3 = 0;    // 0: no mass reported
  std::vector<std::string> missing;  // views that had no frame in the set
  std::vector<std::string> incomplete_views;  // views whose silhouette is empty or cut
  // Several objects: views whose silhouette of this object merges with a
  // neighbour's (the volume is then an upper bound; see SeparateObjects).
  std::vector<std::string> shared_views;
  // Views whose silhouette the other views' silhouettes and the calibration
  // cannot explain (core/consistency.h): swapped or moved cameras, frames of
  // another rig or moment. The record is then not complete.
  std::vector<std::string> inconsistent_views;
  std::string sampler;         // "random" / "sobol"
  std::string bounds;          // "paper" / "tight"
  std::string note;            // why a measurement could not be made, empty otherwise
  std::vector<uint64_t> sets;  // per-object records: the sets combined
  double spread_mm3 = -1;      // per-object records: sd of the per-set volumes (< 0: one set)

  double volume_cm3() const { return estimate.volume_mm3 / 1000.0; }
  double stderr_cm3() const { return estimate.stderr_mm3 / 1000.0; }
  double raw_volume_cm3() const { return estimate.raw_volume_mm3 / 1000.0; }
  double box_volume_cm3() const { return estimate.box_volume_mm3 / 1000.0; }
  bool has_mass() const { return density_g_cm3 > 0; }
  double mass_g() const { return volume_cm3() * density_g_cm3; }

  // One line of JSON (no trailing newline), keys as in DESIGN.md.
  std::string ToJson() const;
};

// Quotes a string for JSON.
std::string JsonString(const std::string& s);

}  // namespace mcv
