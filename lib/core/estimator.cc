#include "core/estimator.h"

#include "core/kernel.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace mcv {

namespace {

// Points per replicate and number of replicates for the points asked for.
// Quasi-Monte Carlo: independent randomizations of 2^k points each (a
// Sobol' sequence is balanced on powers of two), at least params.replicates
// of them, covering the points asked for. Pseudo-random: one run of N.
void Replicates(const EstimatorParams& params, uint32_t* reps, uint64_t* per_rep) {
  *reps = 1;
  *per_rep = params.points;
  if (params.sampler == SamplerKind::kSobol) {
    const uint64_t min_reps = std::max<uint32_t>(2, params.replicates);
    uint64_t n = 1;
    while (n * 2 * min_reps <= params.points) n *= 2;
    *per_rep = n;
    *reps = static_cast<uint32_t>(std::max<uint64_t>(min_reps, (params.points + n - 1) / n));
  }
}

// The estimate from the hits of each replicate (in replicate order, so the
// sums are the same whatever computed the counts).
VolumeEstimate FromHits(const Box& box, const EstimatorParams& params, uint32_t reps,
                        uint64_t per_rep, const uint64_t* rep_hits) {
  VolumeEstimate est;
  est.box = box;
  est.adjustment = params.adjustment;
  est.box_volume_mm3 = box.VolumeMm3();
  const bool qmc = params.sampler == SamplerKind::kSobol;
  double sum = 0, sum_sq = 0;
  for (uint32_t r = 0; r < reps; ++r) {
    const uint64_t hits = rep_hits[r];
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

VolumeEstimate Empty(const Box& box, const EstimatorParams& params) {
  VolumeEstimate est;
  est.box = box;
  est.adjustment = params.adjustment;
  est.box_volume_mm3 = box.VolumeMm3();
  return est;
}

// The straightforward loop, for any indicator.
template <typename Inside>
VolumeEstimate Run(const Inside& inside, const Box& box, const EstimatorParams& params) {
  if (box.Empty() || params.points == 0) return Empty(box, params);
  uint32_t reps;
  uint64_t per_rep;
  Replicates(params, &reps, &per_rep);
  std::unique_ptr<Sampler> sampler = MakeSampler(params.sampler);
  std::vector<uint64_t> rep_hits(reps);
  for (uint32_t r = 0; r < reps; ++r) {
    sampler->Reset(params.seed, r);
    uint64_t hits = 0;
    double u[3];
    for (uint64_t i = 0; i < per_rep; ++i) {
      sampler->Next(u);
      if (inside(box.At(u[0], u[1], u[2]))) ++hits;
    }
    rep_hits[r] = hits;
  }
  return FromHits(box, params, reps, per_rep, rep_hits.data());
}

// One kernel per calling thread (an aggregator's streaming thread): its
// buffers and worker threads' state are kept from one frame set to the next.
struct KernelSlot {
  HitKernel kernel;
  std::vector<uint64_t> rep_hits;
};

KernelSlot& ThreadKernel() {
  thread_local KernelSlot slot;
  return slot;
}

}  // namespace

VolumeEstimate EstimateVolume(const std::vector<View>& views, const Box& box,
                              const EstimatorParams& params) {
  if (views.empty()) return Empty(Box(), params);
  if (box.Empty() || params.points == 0) return Empty(box, params);
  uint32_t reps;
  uint64_t per_rep;
  Replicates(params, &reps, &per_rep);
  KernelSlot& slot = ThreadKernel();
  KernelOptions options;
  options.threads = static_cast<int>(params.threads);
  slot.kernel.Prepare(views, box, options);
  slot.rep_hits.assign(reps, 0);
  slot.kernel.CountReplicates(params.sampler, params.seed, reps, per_rep, slot.rep_hits.data());
  return FromHits(box, params, reps, per_rep, slot.rep_hits.data());
}

VolumeEstimate EstimateVolumeReference(const std::vector<View>& views, const Box& box,
                                       const EstimatorParams& params) {
  std::vector<ExactProjector> projectors;
  projectors.reserve(views.size());
  for (const View& v : views) projectors.emplace_back(v);
  auto inside = [&projectors](const cv::Vec3d& x) {
    for (const ExactProjector& p : projectors)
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
