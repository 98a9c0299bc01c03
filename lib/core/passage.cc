// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/passage.h"

#include "core/mask_extent.h"
#include "core/sampler.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mcv {

namespace {

// A crop of `mask` around its non-zero pixels, or an empty view when the
// mask is empty or comes closer than margin_px to the border.
bool CropView(const View& full, int index, const PassageCropParams& params, PassageView* out) {
  if (full.mask.empty() || full.mask.type() != CV_8UC1) return false;
  const MaskExtent extent = ScanMask(full.mask);
  if (extent.Empty()) return false;
  const cv::Rect& r = extent.rect;
  const int m = params.margin_px;
  if (r.x < m || r.y < m || r.x + r.width > full.mask.cols - m ||
      r.y + r.height > full.mask.rows - m)
    return false;
  cv::Rect crop(r.x - params.pad_px, r.y - params.pad_px, r.width + 2 * params.pad_px,
                r.height + 2 * params.pad_px);
  crop &= cv::Rect(0, 0, full.mask.cols, full.mask.rows);
  out->index = index;
  out->offset = crop.tl();
  out->view.mask = full.mask(crop).clone();
  out->view.camera = full.camera;
  out->view.camera.width = crop.width;
  out->view.camera.height = crop.height;
  out->view.camera.K(0, 2) -= crop.x;
  out->view.camera.K(1, 2) -= crop.y;
  return true;
}

// One view of the passage as the fusion reads it: the coverage map (0..255,
// smoothed) and the projection of a reference-frame point with the set's
// displacement.
struct FusedView {
  int set = 0;  // index into the fused sets
  const Camera* camera = nullptr;
  bool distorted = false;
  cv::Mat1b coverage;
  cv::Mat1b deep;       // the coverage's minimum over 7 x 7 pixels
  double P[3][4] = {};  // pinhole: K [R | t + R d]
  cv::Vec3d t_moved;    // t + R d

  void Place(const cv::Vec3d& d) {
    const Camera& c = *camera;
    t_moved = c.t + c.R * d;
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) {
        double s = 0;
        for (int k = 0; k < 3; ++k) s += c.K(r, k) * c.R(k, col);
        P[r][col] = s;
      }
      P[r][3] = c.K(r, 0) * t_moved[0] + c.K(r, 1) * t_moved[1] + c.K(r, 2) * t_moved[2];
    }
  }

  // The pixel coordinate of x; false behind the camera.
  bool Project(const cv::Vec3d& x, double* u, double* v) const {
    if (!distorted) {
      const double w = P[2][0] * x[0] + P[2][1] * x[1] + P[2][2] * x[2] + P[2][3];
      if (w <= 0) return false;
      const double inv = 1.0 / w;
      *u = (P[0][0] * x[0] + P[0][1] * x[1] + P[0][2] * x[2] + P[0][3]) * inv;
      *v = (P[1][0] * x[0] + P[1][1] * x[1] + P[1][2] * x[2] + P[1][3]) * inv;
      return true;
    }
    const cv::Vec3d xc = camera->R * x + t_moved;
    if (xc[2] <= 0) return false;
    const cv::Point2d px = camera->ImgFromCam(xc);
    *u = px.x;
    *v = px.y;
    return true;
  }

  // Coverage (0..255) at the projection of x, interpolated bilinearly
  // between pixel centres; 0 behind the camera or off the crop.
  float At(const cv::Vec3d& x) const {
    double u, v;
    if (!Project(x, &u, &v) || !(u >= 0 && v >= 0)) return 0.f;
    const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
    if (x0 + 1 >= coverage.cols || y0 + 1 >= coverage.rows) return 0.f;
    const float fx = static_cast<float>(u - x0), fy = static_cast<float>(v - y0);
    const uint8_t* r0 = coverage[y0] + x0;
    const uint8_t* r1 = coverage[y0 + 1] + x0;
    const float top = r0[0] + fx * (r0[1] - r0[0]);
    const float bottom = r1[0] + fx * (r1[1] - r1[0]);
    return top + fy * (bottom - top);
  }

  // True when x projects at least three pixels inside full coverage.
  bool Deep(const cv::Vec3d& x) const {
    double u, v;
    if (!Project(x, &u, &v) || !(u >= 0 && v >= 0)) return false;
    const int x0 = static_cast<int>(u + 0.5), y0 = static_cast<int>(v + 0.5);
    if (x0 >= deep.cols || y0 >= deep.rows) return false;
    return deep(y0, x0) == 255;
  }
};

constexpr float kHalf = 127.5f;

cv::Mat1b CoverageOf(const cv::Mat& mask, double sigma) {
  cv::Mat1f c;
  mask.convertTo(c, CV_32F);
  if (sigma > 0) cv::GaussianBlur(c, c, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  cv::Mat1b out;
  c.convertTo(out, CV_8U);
  return out;
}

cv::Vec3d BoxCentre(const Box& b) {
  return {0.5 * (b.x_l + b.x_u), 0.5 * (b.y_l + b.y_u), 0.5 * (b.z_l + b.z_u)};
}

// Least-squares line p(tau) = a + v tau through the points (one per set),
// once more without the points beyond three times the median residual.
void FitUniform(const std::vector<double>& tau, const std::vector<cv::Vec3d>& p, cv::Vec3d* a,
                cv::Vec3d* v, std::vector<double>* residual) {
  const size_t n = tau.size();
  std::vector<bool> use(n, true);
  for (int pass = 0; pass < 2; ++pass) {
    double st = 0, stt = 0, w = 0;
    cv::Vec3d sp(0, 0, 0), stp(0, 0, 0);
    for (size_t i = 0; i < n; ++i) {
      if (!use[i]) continue;
      w += 1;
      st += tau[i];
      stt += tau[i] * tau[i];
      sp += p[i];
      stp += tau[i] * p[i];
    }
    const double den = w * stt - st * st;
    if (w >= 2 && std::abs(den) > 1e-12) {
      *v = (w * stp - st * sp) / den;
      *a = (sp - st * *v) / w;
    } else {
      *v = cv::Vec3d(0, 0, 0);
      *a = w > 0 ? sp / w : cv::Vec3d(0, 0, 0);
    }
    residual->assign(n, 0);
    for (size_t i = 0; i < n; ++i) (*residual)[i] = cv::norm(p[i] - (*a + tau[i] * *v));
    if (pass == 0) {
      std::vector<double> r = *residual;
      std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
      const double limit = 3 * r[r.size() / 2] + 1e-9;
      for (size_t i = 0; i < n; ++i) use[i] = (*residual)[i] <= limit;
    }
  }
}

uint64_t NextPow2(uint64_t x) {
  uint64_t p = 1;
  while (p < x) p <<= 1;
  return p;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

class Fusion {
 public:
  Fusion(const std::vector<const PassageSet*>& sets, const PassageParams& params)
      : sets_(sets), params_(params) {
    size_t total = 0;
    for (const PassageSet* s : sets) total += s->views.size();
    max_outside_ = std::max(params.max_outside,
                            static_cast<int>(std::floor(params.outside_share * double(total))));
    for (size_t k = 0; k < sets.size(); ++k) {
      ThrowIfCancelled(params.estimator.cancel);
      first_.push_back(views_.size());
      for (const PassageView& pv : sets[k]->views) {
        FusedView f;
        f.set = static_cast<int>(k);
        f.camera = &pv.view.camera;
        f.distorted = pv.view.camera.HasDistortion();
        f.coverage = CoverageOf(pv.view.mask, params.blur_sigma_px);
        cv::erode(f.coverage, f.deep, cv::Mat(7, 7, CV_8U, cv::Scalar(1)), cv::Point(-1, -1), 1,
                  cv::BORDER_CONSTANT, cv::Scalar(0));
        views_.push_back(std::move(f));
      }
    }
    first_.push_back(views_.size());
    // Views tried in an order that spreads the sets: the sets' bit-reversed
    // ranks, so consecutive views look from far-apart positions.
    const size_t n = sets.size();
    std::vector<size_t> rank(n);
    std::iota(rank.begin(), rank.end(), 0);
    auto reversed = [](size_t x) {
      size_t r = 0;
      for (int b = 0; b < 16; ++b) r |= ((x >> b) & 1) << (15 - b);
      return r;
    };
    std::sort(rank.begin(), rank.end(),
              [&](size_t a, size_t b) { return reversed(a) < reversed(b); });
    for (size_t k : rank)
      for (size_t v = first_[k]; v < first_[k + 1]; ++v) order_.push_back(static_cast<int>(v));
  }

  size_t sets() const { return sets_.size(); }
  int max_outside() const { return max_outside_; }
  size_t views() const { return views_.size(); }

  void Place(const std::vector<cv::Vec3d>& d) {
    for (FusedView& f : views_) f.Place(d[f.set]);
  }
  void PlaceSet(size_t k, const cv::Vec3d& d) {
    for (size_t v = first_[k]; v < first_[k + 1]; ++v) views_[v].Place(d);
  }

  bool Inside(const cv::Vec3d& x) const {
    int outside = 0;
    for (int v : order_)
      if (views_[v].At(x) < kHalf && ++outside > max_outside_) return false;
    return true;
  }

  // Views of set k that see x outside.
  int OutsideInSet(size_t k, const cv::Vec3d& x) const {
    int outside = 0;
    for (size_t v = first_[k]; v < first_[k + 1]; ++v) outside += views_[v].At(x) < kHalf;
    return outside;
  }

  // The share of set k's silhouettes, three pixels in from their outline,
  // that no point of `inside` projects near (mean over its views): the
  // points are marked on a grid of cells sized so that a filled region gets
  // about eight points a cell.
  double Uncovered(size_t k, const std::vector<cv::Vec3d>& inside) const {
    double sum = 0;
    int views = 0;
    for (size_t v = first_[k]; v < first_[k + 1]; ++v) {
      const FusedView& f = views_[v];
      cv::Mat1b core = f.coverage >= 128;
      cv::erode(core, core, cv::Mat(7, 7, CV_8U, cv::Scalar(1)));
      const int area = cv::countNonZero(core);
      if (area == 0) continue;
      const int cell = std::max(
          1, static_cast<int>(std::ceil(std::sqrt(8.0 * cv::countNonZero(f.coverage >= 128) /
                                                  std::max<size_t>(inside.size(), 1)))));
      cv::Mat1b marked = cv::Mat1b::zeros((core.rows + cell - 1) / cell,
                                          (core.cols + cell - 1) / cell);
      for (const cv::Vec3d& x : inside) {
        double u, w;
        if (!f.Project(x, &u, &w)) continue;
        const int cx = static_cast<int>(std::floor((u + 0.5) / cell));
        const int cy = static_cast<int>(std::floor((w + 0.5) / cell));
        if (cx >= 0 && cy >= 0 && cx < marked.cols && cy < marked.rows) marked(cy, cx) = 1;
      }
      int uncovered = 0;
      for (int y = 0; y < core.rows; ++y)
        for (int x = 0; x < core.cols; ++x) uncovered += core(y, x) && !marked(y / cell, x / cell);
      sum += double(uncovered) / area;
      views++;
    }
    return views ? sum / views : 0;
  }

  // True when x lies deep inside every view of set k (its coverage there
  // stays full for shifts of up to three pixels).
  bool DeepInSet(size_t k, const cv::Vec3d& x) const {
    for (size_t v = first_[k]; v < first_[k + 1]; ++v)
      if (!views_[v].Deep(x)) return false;
    return true;
  }

  // Sum of set k's coverages at x + shift (its views placed at d_k, so x + shift
  // reads them as if the set were displaced by d_k + shift).
  double SetCoverage(size_t k, const cv::Vec3d& x) const {
    double s = 0;
    for (size_t v = first_[k]; v < first_[k + 1]; ++v) s += views_[v].At(x);
    return s;
  }

 private:
  std::vector<const PassageSet*> sets_;
  PassageParams params_;
  std::vector<FusedView> views_;
  std::vector<size_t> first_;
  std::vector<int> order_;
  int max_outside_ = 0;
};

// The points of the consistency measure, in the box.
std::vector<cv::Vec3d> ConsistencyPoints(const Box& box, uint64_t seed, uint32_t n) {
  SobolSampler sampler;
  sampler.Reset(seed ^ 0x9e3779b97f4a7c15ull, 0);
  std::vector<double> u(3 * size_t(n));
  sampler.Fill(u.data(), n);
  std::vector<cv::Vec3d> points(n);
  for (uint32_t i = 0; i < n; ++i) points[i] = box.At(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
  return points;
}

}  // namespace

PassageSet MakePassageSet(const std::vector<View>& views, const Box& box, uint64_t set_index,
                          int64_t time_ns, double volume_mm3, double stderr_mm3,
                          const PassageCropParams& params) {
  PassageSet set;
  set.box = box;
  set.set_index = set_index;
  set.time_ns = time_ns;
  set.volume_mm3 = volume_mm3;
  set.stderr_mm3 = stderr_mm3;
  for (size_t v = 0; v < views.size(); ++v) {
    PassageView pv;
    if (CropView(views[v], static_cast<int>(v), params, &pv)) set.views.push_back(std::move(pv));
  }
  set.full = !box.Empty() && set.views.size() == views.size();
  return set;
}

PassageSet MakePassageSet(const ObjectViews& object, uint64_t set_index, int64_t time_ns,
                          const MeasurementRecord& set_record, const PassageCropParams& params) {
  PassageSet set;
  set.box = object.box;
  set.set_index = set_index;
  set.time_ns = time_ns;
  set.volume_mm3 = set_record.estimate.volume_mm3;
  set.stderr_mm3 = set_record.estimate.stderr_mm3;
  set.full = object.bounded && !object.box.Empty() && object.clear_of_border;
  for (size_t v = 0; v < object.views.size(); ++v) {
    if (std::find(object.shared_views.begin(), object.shared_views.end(), static_cast<int>(v)) !=
        object.shared_views.end())
      continue;
    PassageView pv;
    if (CropView(object.views[v], static_cast<int>(v), params, &pv))
      set.views.push_back(std::move(pv));
  }
  return set;
}

void ThinPassage(std::vector<PassageSet>* sets, int max_views) {
  auto total = [&] {
    size_t n = 0;
    for (const PassageSet& s : *sets) n += s.views.size();
    return n;
  };
  while (sets->size() > 2 && max_views > 0 && total() > static_cast<size_t>(max_views)) {
    // Drop the inner set whose neighbours are closest together in the clock.
    auto clock = [&](size_t i) {
      const PassageSet& s = (*sets)[i];
      return s.time_ns >= 0 ? double(s.time_ns) : double(s.set_index);
    };
    size_t drop = 1;
    double best = 1e300;
    for (size_t i = 1; i + 1 < sets->size(); ++i) {
      const double gap = clock(i + 1) - clock(i - 1);
      if (gap < best) {
        best = gap;
        drop = i;
      }
    }
    sets->erase(sets->begin() + drop);
  }
}

PassageResult MeasurePassage(const std::vector<PassageSet>& all_sets, const PassageParams& params) {
  PassageResult res;
  std::vector<PassageSet> kept;
  std::vector<double> set_volumes;
  double sum_sq_se = 0;
  for (const PassageSet& s : all_sets) {
    if (!s.full) continue;
    set_volumes.push_back(s.volume_mm3);
    sum_sq_se += s.stderr_mm3 * s.stderr_mm3;
  }
  res.set_volume_mm3 = Median(set_volumes);
  res.set_stderr_mm3 = set_volumes.empty() ? 0 : 1.2533 * std::sqrt(sum_sq_se) / set_volumes.size();

  std::vector<const PassageSet*> sets;
  {
    std::vector<size_t> idx;
    for (size_t i = 0; i < all_sets.size(); ++i)
      if (!all_sets[i].views.empty() && (!all_sets[i].full || !all_sets[i].box.Empty()))
        idx.push_back(i);
    const bool timed = std::all_of(idx.begin(), idx.end(),
                                   [&](size_t i) { return all_sets[i].time_ns >= 0; });
    auto clock = [&](const PassageSet& s) {
      return timed ? double(s.time_ns) : double(s.set_index);
    };
    std::sort(idx.begin(), idx.end(),
              [&](size_t a, size_t b) { return clock(all_sets[a]) < clock(all_sets[b]); });
    // Thinning needs copies only when the limit bites.
    size_t total = 0;
    for (size_t i : idx) total += all_sets[i].views.size();
    if (params.max_views > 0 && total > static_cast<size_t>(params.max_views)) {
      for (size_t i : idx) kept.push_back(all_sets[i]);
      ThinPassage(&kept, params.max_views);
      for (const PassageSet& s : kept) sets.push_back(&s);
    } else {
      for (size_t i : idx) sets.push_back(&all_sets[i]);
    }
  }
  std::vector<size_t> full;  // indices into sets
  for (size_t k = 0; k < sets.size(); ++k)
    if (sets[k]->full) full.push_back(k);
  if (static_cast<int>(full.size()) < std::max(params.min_sets, 2)) {
    res.note = "passage of " + std::to_string(full.size()) +
               " sets with the object in every view: the median of the sets";
    return res;
  }
  const bool timed = std::all_of(sets.begin(), sets.end(),
                                 [](const PassageSet* s) { return s->time_ns >= 0; });
  const size_t n = sets.size();
  const size_t ref = full[full.size() / 2];
  std::vector<double> tau(n);
  for (size_t k = 0; k < n; ++k)
    tau[k] = timed ? 1e-9 * double(sets[k]->time_ns - sets[ref]->time_ns)
                   : double(sets[k]->set_index) - double(sets[ref]->set_index);

  // Start: a uniform translation through the full sets' box centres.
  cv::Vec3d a, v;
  std::vector<double> residual;
  {
    std::vector<double> full_tau;
    std::vector<cv::Vec3d> centres;
    for (size_t k : full) {
      full_tau.push_back(tau[k]);
      centres.push_back(BoxCentre(sets[k]->box));
    }
    FitUniform(full_tau, centres, &a, &v, &residual);
  }
  std::vector<cv::Vec3d> d(n);
  if (params.known_motion) v = params.belt_velocity;
  for (size_t k = 0; k < n; ++k) d[k] = tau[k] * v;

  auto fused_box = [&](const std::vector<cv::Vec3d>& disp) {
    Box b{-1e300, 1e300, -1e300, 1e300, -1e300, 1e300};
    for (size_t k : full) {
      const Box& s = sets[k]->box;
      b.x_l = std::max(b.x_l, s.x_l - disp[k][0]);
      b.x_u = std::min(b.x_u, s.x_u - disp[k][0]);
      b.y_l = std::max(b.y_l, s.y_l - disp[k][1]);
      b.y_u = std::min(b.y_u, s.y_u - disp[k][1]);
      b.z_l = std::max(b.z_l, s.z_l - disp[k][2]);
      b.z_u = std::min(b.z_u, s.z_u - disp[k][2]);
    }
    const double g = params.box_margin_mm;
    b.x_l -= g, b.x_u += g, b.y_l -= g, b.y_u += g, b.z_l = std::max(0.0, b.z_l - g), b.z_u += g;
    return b;
  };

  Fusion fusion(sets, params);
  fusion.Place(d);
  res.set_misfit.assign(n, 0);
  Box box = fused_box(d);
  if (box.Empty()) {
    res.note = "the sets' boxes do not meet under a uniform translation: the median of the sets";
    return res;
  }

  // Refinement by silhouette consistency: each set's displacement is moved
  // to where its soft silhouettes best cover the hull of the other sets
  // (the most coverage of that hull's points in the set's views, found by a
  // pattern search down to refine_tolerance_mm). Points deep inside all of
  // the set's silhouettes keep full coverage for any small move and are
  // left out of the sum.
  const CancelFlag cancel = params.estimator.cancel;
  auto align = [&](size_t k, const std::vector<cv::Vec3d>& hull_points, double first_step) {
    std::vector<cv::Vec3d> others;
    for (const cv::Vec3d& x : hull_points)
      if (!fusion.DeepInSet(k, x)) others.push_back(x);
    cv::Vec3d shift(0, 0, 0);
    if (others.empty()) return shift;
    auto score = [&](const cv::Vec3d& sh) {
      double s = 0;
      for (const cv::Vec3d& x : others) s += fusion.SetCoverage(k, x + sh);
      return s;
    };
    double best = score(shift);
    for (double step = first_step; step >= params.refine_tolerance_mm; step *= 0.5) {
      for (int guard = 0; guard < 64; ++guard) {
        ThrowIfCancelled(cancel);
        int best_dir = -1;
        double best_score = best;
        for (int dir = 0; dir < 6; ++dir) {
          cv::Vec3d trial = shift;
          trial[dir / 2] += (dir % 2 ? -step : step);
          const double s = score(trial);
          if (s > best_score + 1e-9) {
            best_score = s;
            best_dir = dir;
          }
        }
        if (best_dir < 0) break;
        shift[best_dir / 2] += (best_dir % 2 ? -step : step);
        best = best_score;
      }
    }
    return shift;
  };
  // Sets where the object is not in every view have too few views to fix
  // a displacement on their own: they follow the uniform motion of the
  // full sets.
  auto place_partial = [&]() {
    std::vector<double> full_tau;
    std::vector<cv::Vec3d> full_d;
    for (size_t k : full) {
      full_tau.push_back(tau[k]);
      full_d.push_back(d[k]);
    }
    cv::Vec3d fa, fv;
    std::vector<double> fr;
    FitUniform(full_tau, full_d, &fa, &fv, &fr);
    for (size_t k = 0; k < n; ++k)
      if (!sets[k]->full) {
        d[k] = fa + tau[k] * fv;
        fusion.PlaceSet(k, d[k]);
      }
  };
  const int rounds = params.known_motion ? 0 : params.refine_rounds;
  if (rounds > 0) {
    // First pass, outward from the reference: each set is aligned to the
    // intersection of the sets aligned before it (its neighbours towards
    // the reference and beyond), starting from its neighbour's correction,
    // so an error of the initial fit does not propagate from set to set.
    const std::vector<cv::Vec3d> points = ConsistencyPoints(box, params.estimator.seed,
                                                            params.refine_points);
    std::vector<int> outside(points.size(), 0);
    for (size_t i = 0; i < points.size(); ++i) outside[i] = fusion.OutsideInSet(ref, points[i]);
    cv::Vec3d carried[2] = {{0, 0, 0}, {0, 0, 0}};
    for (size_t step = 1; step < n; ++step)
      for (int side = 0; side < 2; ++side) {
        if (side == 0 && ref + step >= n) continue;
        if (side == 1 && step > ref) continue;
        const size_t k = side == 0 ? ref + step : ref - step;
        if (!sets[k]->full) continue;  // placed by the full sets' motion below
        d[k] += carried[side];
        fusion.PlaceSet(k, d[k]);
        std::vector<cv::Vec3d> hull;
        for (size_t i = 0; i < points.size(); ++i)
          if (outside[i] == 0) hull.push_back(points[i]);
        const cv::Vec3d shift = align(k, hull, step == 1 ? 1.0 : 0.5);
        d[k] += shift;
        carried[side] += shift;
        fusion.PlaceSet(k, d[k]);
        for (size_t i = 0; i < points.size(); ++i)
          if (outside[i] == 0) outside[i] = fusion.OutsideInSet(k, points[i]);
      }
    place_partial();
    box = fused_box(d);
  }
  // Then rounds over all sets at once, each against all the others (k-of-n).
  for (int round = 1; round < rounds && !box.Empty(); ++round) {
    const std::vector<cv::Vec3d> points = ConsistencyPoints(box, params.estimator.seed + round,
                                                            params.refine_points);
    const size_t np = points.size();
    std::vector<uint8_t> out(np * n);
    std::vector<int> total(np, 0);
    for (size_t i = 0; i < np; ++i) {
      if (i % 1024 == 0) ThrowIfCancelled(cancel);
      for (size_t k = 0; k < n; ++k) {
        out[i * n + k] = static_cast<uint8_t>(fusion.OutsideInSet(k, points[i]));
        total[i] += out[i * n + k];
      }
    }
    std::vector<cv::Vec3d> next = d;
    for (size_t k = 0; k < n; ++k) {
      std::vector<cv::Vec3d> others;
      for (size_t i = 0; i < np; ++i)
        if (total[i] - out[i * n + k] <= fusion.max_outside()) others.push_back(points[i]);
      if (sets[k]->full) next[k] = d[k] + align(k, others, 0.125);
    }
    // The reference stays at d = 0: the passage is measured in its frame.
    const cv::Vec3d anchor = next[ref];
    for (size_t k = 0; k < n; ++k) d[k] = next[k] - anchor;
    fusion.Place(d);
    place_partial();
    box = fused_box(d);
  }
  if (box.Empty()) {
    res.note = "the sets' boxes do not meet after alignment: the median of the sets";
    return res;
  }

  {
    std::vector<double> full_tau;
    std::vector<cv::Vec3d> full_d;
    for (size_t k : full) {
      full_tau.push_back(tau[k]);
      full_d.push_back(d[k]);
    }
    FitUniform(full_tau, full_d, &a, &v, &residual);
  }
  double sq = 0;
  for (double r : residual) sq += r * r;
  res.alignment_residual_mm = std::sqrt(sq / residual.size());
  res.velocity_mm_s = v;

  // The passage volume.
  const uint32_t reps = std::max<uint32_t>(params.estimator.replicates, 2);
  const uint64_t per_rep = NextPow2((params.estimator.points + reps - 1) / reps);
  SobolSampler sampler;
  std::vector<double> u(3 * per_rep);
  std::vector<double> fractions(reps);
  uint64_t hits = 0;
  std::vector<cv::Vec3d> inside_points;  // a share of the hits, for the rigidity check
  for (uint32_t r = 0; r < reps; ++r) {
    sampler.Reset(params.estimator.seed, r);
    sampler.Fill(u.data(), per_rep);
    uint64_t h = 0;
    for (uint64_t i = 0; i < per_rep; ++i) {
      if (i % 4096 == 0) ThrowIfCancelled(cancel);
      const cv::Vec3d x = box.At(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
      if (!fusion.Inside(x)) continue;
      h++;
      if (r == 0) inside_points.push_back(x);
    }
    fractions[r] = double(h) / double(per_rep);
    hits += h;
  }
  const double mean = std::accumulate(fractions.begin(), fractions.end(), 0.0) / reps;
  double var = 0;
  for (double f : fractions) var += (f - mean) * (f - mean);
  var /= (reps - 1);
  const double box_mm3 = box.VolumeMm3();
  VolumeEstimate& e = res.estimate;
  e.box = box;
  e.box_volume_mm3 = box_mm3;
  e.points = per_rep * reps;
  e.hits = hits;
  e.adjustment = 1;
  e.volume_mm3 = e.raw_volume_mm3 = box_mm3 * mean;
  e.stderr_mm3 = e.raw_stderr_mm3 = box_mm3 * std::sqrt(var / reps);
  // Rigidity: the passage hull contains the object, so seen from any set it
  // covers that set's silhouettes; where a set's silhouettes reach well
  // beyond it (more than three pixels in), no rigid translation explains the
  // sets: the object rolled or slid.
  int misfits = 0;
  res.set_misfit.assign(n, 0);
  for (size_t k = 0; k < n; ++k) {
    ThrowIfCancelled(cancel);
    res.set_misfit[k] = fusion.Uncovered(k, inside_points);
    misfits += res.set_misfit[k] > params.max_set_misfit;
  }
  res.sets.clear();
  res.set_views.clear();
  for (const PassageSet* s : sets) {
    res.sets.push_back(s->set_index);
    res.set_views.emplace_back();
    for (const PassageView& pv : s->views) res.set_views.back().push_back(pv.index);
  }
  res.displacement_mm = d;
  res.reference_set = sets[ref]->set_index;
  if (misfits > params.max_misfit_share * n) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%d of %zu sets do not fit a rigid translation (the object rolled or slid): "
                  "the median of the sets",
                  misfits, n);
    res.note = buf;
    return res;
  }
  res.ok = true;
  res.views_used = static_cast<int>(fusion.views());
  res.sets_used = static_cast<int>(n);
  return res;
}

}  // namespace mcv
