#include "core/estimator.h"

#include <algorithm>
#include <cmath>

namespace mcv {

namespace {

// Projection of world points into one view, precomputed: for a pinhole
// camera the 3x4 matrix K [R | t]; with distortion the full camera model.
class Projector {
 public:
  explicit Projector(const View& view) : view_(view) {
    const Camera& cam = view.camera;
    distorted_ = cam.HasDistortion();
    const cv::Matx33d KR = cam.K * cam.R;
    const cv::Vec3d Kt = cam.K * cam.t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) P_[r][c] = KR(r, c);
      P_[r][3] = Kt[r];
    }
    mask_ = view.mask.ptr<uint8_t>();
    step_ = view.mask.step[0];
    cols_ = view.mask.cols;
    rows_ = view.mask.rows;
  }

  bool Inside(const cv::Vec3d& x) const {
    double u, v;
    if (!distorted_) {
      const double w = P_[2][0] * x[0] + P_[2][1] * x[1] + P_[2][2] * x[2] + P_[2][3];
      if (w <= 0) return false;
      u = (P_[0][0] * x[0] + P_[0][1] * x[1] + P_[0][2] * x[2] + P_[0][3]) / w;
      v = (P_[1][0] * x[0] + P_[1][1] * x[1] + P_[1][2] * x[2] + P_[1][3]) / w;
    } else {
      cv::Point2d px;
      if (!view_.camera.ImgFromWorld(x, &px)) return false;
      u = px.x;
      v = px.y;
    }
    const double col = std::floor(u + 0.5), row = std::floor(v + 0.5);
    if (!(col >= 0 && row >= 0 && col < cols_ && row < rows_)) return false;
    return mask_[static_cast<size_t>(row) * step_ + static_cast<size_t>(col)] != 0;
  }

 private:
  const View& view_;
  bool distorted_ = false;
  double P_[3][4];
  const uint8_t* mask_ = nullptr;
  size_t step_ = 0;
  int cols_ = 0, rows_ = 0;
};

template <typename Inside>
VolumeEstimate Run(const Inside& inside, const Box& box, const EstimatorParams& params) {
  VolumeEstimate est;
  est.box = box;
  est.adjustment = params.adjustment;
  est.box_volume_mm3 = box.VolumeMm3();
  if (box.Empty() || params.points == 0) return est;

  std::unique_ptr<Sampler> sampler = MakeSampler(params.sampler);
  const bool qmc = params.sampler == SamplerKind::kSobol;
  // Quasi-Monte Carlo: independent randomizations of 2^k points each (a
  // Sobol' sequence is balanced on powers of two), at least
  // params.replicates of them, covering the points asked for.
  uint32_t reps = 1;
  uint64_t per_rep = params.points;
  if (qmc) {
    const uint64_t min_reps = std::max<uint32_t>(2, params.replicates);
    per_rep = 1;
    while (per_rep * 2 * min_reps <= params.points) per_rep *= 2;
    reps = static_cast<uint32_t>(std::max<uint64_t>(min_reps, (params.points + per_rep - 1) / per_rep));
  }

  double sum = 0, sum_sq = 0;
  for (uint32_t r = 0; r < reps; ++r) {
    sampler->Reset(params.seed, r);
    uint64_t hits = 0;
    double u[3];
    for (uint64_t i = 0; i < per_rep; ++i) {
      sampler->Next(u);
      if (inside(box.At(u[0], u[1], u[2]))) ++hits;
    }
    est.hits += hits;
    est.points += per_rep;
    const double f = double(hits) / double(per_rep);
    sum += f;
    sum_sq += f * f;
  }
  const double p = double(est.hits) / double(est.points);
  double se_fraction;
  if (qmc) {
    // Spread of the independent randomizations: the standard error of their
    // mean is s / sqrt(R).
    const double mean = sum / reps;
    const double var = std::max(0.0, (sum_sq - reps * mean * mean) / (reps - 1));
    se_fraction = std::sqrt(var / reps);
  } else {
    se_fraction = std::sqrt(p * (1 - p) / double(est.points));  // binomial
  }
  est.raw_volume_mm3 = est.box_volume_mm3 * p;
  est.raw_stderr_mm3 = est.box_volume_mm3 * se_fraction;
  est.volume_mm3 = est.raw_volume_mm3 * params.adjustment;
  est.stderr_mm3 = est.raw_stderr_mm3 * params.adjustment;
  return est;
}

}  // namespace

VolumeEstimate EstimateVolume(const std::vector<View>& views, const Box& box,
                              const EstimatorParams& params) {
  std::vector<Projector> projectors;
  projectors.reserve(views.size());
  for (const View& v : views) projectors.emplace_back(v);
  auto inside = [&projectors](const cv::Vec3d& x) {
    for (const Projector& p : projectors)
      if (!p.Inside(x)) return false;  // early exit on the first rejecting view
    return true;
  };
  if (views.empty()) return Run([](const cv::Vec3d&) { return false; }, Box(), params);
  return Run(inside, box, params);
}

VolumeEstimate EstimateVolume(const std::function<bool(const cv::Vec3d&)>& inside, const Box& box,
                              const EstimatorParams& params) {
  return Run(inside, box, params);
}

}  // namespace mcv
