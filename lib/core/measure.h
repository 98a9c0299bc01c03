// One measurement from one matched set of silhouettes: checks the views,
// builds the box, runs the estimator, fills the record.
#pragma once

#include "core/bounds.h"
#include "core/estimator.h"
#include "core/record.h"

#include <string>
#include <vector>

namespace mcv {

enum class BoundsKind { kPaper, kTight };
// kMonteCarlo: the estimator (EstimateVolume, or EstimateVolumeAdaptive when
// target_rel_error > 0); kCarving: voxel counting (CarveVolume), the paper's
// comparison.
enum class MethodKind { kMonteCarlo, kCarving };

struct MeasureParams {
  EstimatorParams estimator;
  BoundsKind bounds = BoundsKind::kTight;
  MethodKind method = MethodKind::kMonteCarlo;
  uint64_t voxels = 100000;       // kCarving: voxels in the box
  // kMonteCarlo: > 0 draws more points, from estimator.points on, until the
  // relative standard error is below it or max_points are drawn.
  double target_rel_error = 0;
  uint64_t max_points = 10000000;
  int top_view = -1;          // index of the top view for the paper's box; -1 = find it
  double density_g_cm3 = 0;   // 0 = no mass
};

// True when any non-zero pixel lies on the outermost rows or columns.
bool TouchesBorder(const cv::Mat& mask);

// Measures the views (names label them in the record). A view whose
// silhouette is empty gives volume 0 and complete = false; one cut by the
// border is measured but flagged complete = false; fewer than two views, or
// silhouettes that do not bound the object, give volume 0 with a note.
MeasurementRecord Measure(const std::vector<View>& views, const std::vector<std::string>& names,
                          const MeasureParams& params);

const char* SamplerName(SamplerKind kind);
const char* BoundsName(BoundsKind kind);
const char* MethodName(MethodKind kind);  // "monte-carlo" / "carving"

}  // namespace mcv
