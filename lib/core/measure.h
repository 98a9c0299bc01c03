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

struct MeasureParams {
  EstimatorParams estimator;
  BoundsKind bounds = BoundsKind::kTight;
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

}  // namespace mcv
