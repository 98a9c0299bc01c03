// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-accuracy: the program behind docs/ACCURACY.md (run it through
// scripts/accuracy-report.sh). Every figure of the report is computed here,
// from exact synthetic silhouettes (lib/render) and the development renders.
//
//   mcv-accuracy --out DIR [--dev DATA_DIR] [--runs 100] [--quick]
//
// Writes DIR/ACCURACY.md and DIR/*.dat (the plots' data; the script turns
// them into docs/images/accuracy-*.png with gnuplot).
#include "core/adaptive.h"
#include "core/bounds.h"
#include "core/carving.h"
#include "core/estimator.h"
#include "core/kernel.h"
#include "core/measure.h"
#include "core/sampler.h"
#include "render/renderer.h"
#include "render/shapes.h"
#include "segment/segmentation.h"
#include "devdata.h"
#include "tool.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace mcv;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr auto F = tool::Format;

std::vector<View> Render(const std::vector<Camera>& rig, const Shape& shape) {
  Scene scene;
  scene.Add(std::shared_ptr<const Shape>(&shape, [](const Shape*) {}));
  std::vector<View> views;
  for (const Camera& c : rig) views.push_back({c, RenderMask(c, scene)});
  return views;
}

// The dense visual hull: scrambled Sobol' with 2^24 points in the tight box
// (its standard error is printed beside it).
VolumeEstimate DenseHull(const std::vector<View>& views) {
  EstimatorParams p;
  p.points = 1u << 24;
  p.replicates = 16;
  p.seed = 777;
  return EstimateVolume(views, TightBox(views), p);
}

struct Stats {
  double mean_v = 0, mean_abs_exact = 0, mean_abs_hull = 0, cv = 0, mean_se = 0, mean_ms = 0;
  double mean_points = 0, bias_hull = 0;
};

struct Method {
  std::string name;
  SamplerKind sampler;
  BoundsKind bounds;
  uint32_t replicates;
  bool stratified = false;  // method=stratified: points in the undecided cells only
};

Stats Repeat(const std::vector<View>& views, const Box& box, const Method& m, uint64_t n, int runs,
             double exact, double hull) {
  Stats s;
  std::vector<double> v;
  for (int r = 0; r < runs; ++r) {
    EstimatorParams p;
    p.points = n;
    p.sampler = m.sampler;
    p.replicates = m.replicates;
    p.seed = MixSeed(1000 + r);
    const double t0 = Now();
    const VolumeEstimate e = m.stratified ? EstimateVolumeStratified(views, box, p)
                                          : EstimateVolume(views, box, p);
    s.mean_ms += (Now() - t0) * 1000 / runs;
    v.push_back(e.volume_mm3);
    s.mean_se += e.stderr_mm3 / runs;
    s.mean_points += double(e.points) / runs;
  }
  for (double x : v) {
    s.mean_v += x / runs;
    s.mean_abs_exact += std::abs(x / exact - 1) / runs;
    s.mean_abs_hull += std::abs(x / hull - 1) / runs;
  }
  double ss = 0;
  for (double x : v) ss += (x - s.mean_v) * (x - s.mean_v);
  s.cv = std::sqrt(ss / (runs - 1)) / s.mean_v;
  s.mean_se /= s.mean_v;
  s.bias_hull = s.mean_v / hull - 1;
  return s;
}

// ---- shapes ----

TriangleMesh Deformed(TriangleMesh mesh, const std::function<cv::Vec3d(const cv::Vec3d&)>& f) {
  for (cv::Vec3d& v : mesh.vertices) v = f(v);
  return mesh;
}

// Resting on the belt under the rig centre, turned by yaw.
std::unique_ptr<Shape> OnBelt(TriangleMesh mesh, double yaw_deg) {
  double zmin = 1e9;
  for (const cv::Vec3d& v : mesh.vertices) zmin = std::min(zmin, v[2]);
  for (cv::Vec3d& v : mesh.vertices) v[2] -= zmin;
  const cv::Vec3d c = DefaultRigCentre();
  return MakeMesh(Pose::FromYawRollPitch(yaw_deg, 0, 0, {c[0], c[1], 0}), std::move(mesh));
}

TriangleMesh Egg(double length, double breadth, double k) {
  return Deformed(MakeIcosphere(1.0, 5), [=](const cv::Vec3d& p) {
    const double s = breadth / 2 * (1 + k * p[0]) / (1 + k / 2);
    return cv::Vec3d(length / 2 * p[0], s * p[1], s * p[2]);
  });
}

TriangleMesh BentMango(double a, double b, double c, double rise) {
  return Deformed(MakeIcosphere(1.0, 5), [=](const cv::Vec3d& p) {
    const double x = a * p[0];
    return cv::Vec3d(x, b * p[1], c * p[2] + rise * (x / a) * (x / a));  // shear: volume kept
  });
}

TriangleMesh DimpledApple(double radius, double depth, double width) {
  return Deformed(MakeIcosphere(1.0, 5), [=](const cv::Vec3d& p) {
    const double theta = std::acos(std::max(-1.0, std::min(1.0, p[2])));
    const double r = radius *
                     (1 - depth * std::exp(-theta * theta / (width * width)) -
                      0.6 * depth * std::exp(-(CV_PI - theta) * (CV_PI - theta) / (width * width)));
    return cv::Vec3d(r * p[0], r * p[1], 0.92 * r * p[2]);
  });
}

struct Item {
  std::string name, cls;
  std::unique_ptr<Shape> shape;
};

std::unique_ptr<Shape> Ellipsoid(double a, double b, double c, double yaw) {
  const cv::Vec3d ctr = DefaultRigCentre();
  return MakeEllipsoid(Pose::FromYawRollPitch(yaw, 0, 0, {ctr[0], ctr[1], c}), {a, b, c});
}

std::vector<Item> Shapes(bool quick) {
  std::vector<Item> s;
  auto add = [&](std::string name, std::string cls, std::unique_ptr<Shape> shape) {
    s.push_back({std::move(name), std::move(cls), std::move(shape)});
  };
  const cv::Vec3d ctr = DefaultRigCentre();
  // The six shapes of the issue.
  add("ellipsoid 45x30x22", "ellipsoid", Ellipsoid(45, 30, 22, 30));
  add("egg 58x44 k=0.13", "egg", OnBelt(Egg(58, 44, 0.13), 20));
  add("bent mango 100x64x56", "mango", OnBelt(BentMango(50, 32, 28, 9), 15));
  add("dimpled apple r=38", "apple", OnBelt(DimpledApple(38, 0.12, 0.45), 0));
  add("bread roll (superquadric)", "roll",
      MakeSuperquadric(Pose::FromYawRollPitch(25, 0, 0, {ctr[0], ctr[1], 26}), {55, 36, 26}, 0.45,
                       0.8));
  add("potato seed 1", "potato", OnBelt(MakeBumpyMesh(36, 0.22, 5, 1), 0));
  if (quick) return s;
  // Classes of varied members, for the cross-validated adjustment.
  const double ell[5][3] = {{40, 32, 25}, {50, 28, 24}, {36, 36, 20}, {55, 35, 30}, {42, 25, 18}};
  for (int i = 0; i < 5; ++i)
    add(F("ellipsoid %gx%gx%g", ell[i][0], ell[i][1], ell[i][2]), "ellipsoid",
        Ellipsoid(ell[i][0], ell[i][1], ell[i][2], 10 + 17 * i));
  const double egg[4][3] = {{54, 42, 0.10}, {62, 45, 0.15}, {56, 40, 0.18}, {60, 46, 0.08}};
  for (int i = 0; i < 4; ++i)
    add(F("egg %gx%g k=%.2f", egg[i][0], egg[i][1], egg[i][2]), "egg",
        OnBelt(Egg(egg[i][0], egg[i][1], egg[i][2]), 40 * i));
  for (uint32_t seed = 2; seed <= 6; ++seed)
    add(F("potato seed %u", seed), "potato",
        OnBelt(MakeBumpyMesh(33 + seed, 0.22, 5, seed), 23.0 * seed));
  return s;
}

// ---- dev scenes ----

struct DevScene {
  std::string id;
  double exact = 0, hull_ref = 0;
  std::vector<View> views;
  // Masks from Segmenter on the rendered frames (empty-belt reference).
  std::vector<View> segmented;
  std::vector<double> iou;
};

// The static scenes of the development data, with the true cameras; none
// when DIR holds no gt_cameras.yml or ground_truth.json.
std::vector<DevScene> LoadDev(const std::string& dir) {
  std::vector<DevScene> out;
  const std::string cam_file = dir + "/gt_cameras.yml";
  if (!std::filesystem::is_regular_file(cam_file) ||
      !std::filesystem::is_regular_file(dir + "/ground_truth.json"))
    return out;
  const std::vector<Camera> rig = devdata::LoadCameras(cam_file);
  for (const devdata::DevScene& scene : devdata::LoadScenes(dir)) {
    if (scene.list != "static_scenes") continue;
    DevScene s;
    s.id = scene.id;
    s.exact = scene.exact_mm3;
    s.hull_ref = scene.hull_mm3;
    for (size_t i = 0; i < scene.masks.size() && i < rig.size(); ++i) {
      cv::Mat mask = cv::imread(dir + "/" + scene.masks[i], cv::IMREAD_GRAYSCALE);
      if (mask.empty()) break;
      s.views.push_back({rig[i], mask});
    }
    // The real segmentation of the rendered frames, against the empty belt.
    for (size_t i = 0; i < scene.images.size() && i < s.views.size(); ++i) {
      const cv::Mat rgb = cv::imread(dir + "/" + scene.images[i], cv::IMREAD_COLOR);
      const cv::Mat background = cv::imread(dir + "/" + devdata::BackgroundOf(scene, i),
                                            cv::IMREAD_COLOR);
      if (rgb.empty() || background.empty()) break;
      Segmenter segmenter;
      segmenter.SetBackground(background);
      const SegmentResult r = segmenter.Segment(ImageView::FromMat(rgb));
      s.segmented.push_back({rig[i], r.mask});
      s.iou.push_back(MaskIoU(r.mask, s.views[i].mask));
    }
    if (s.segmented.size() != s.views.size()) s.segmented.clear();
    if (s.views.size() == rig.size() && !rig.empty()) out.push_back(std::move(s));
  }
  return out;
}

// Paper's Table 3, for the plots and the side-by-side table.
const double kPaperTable[11][5] = {
    {1000, 209.82, 2.92, 3.43, 0.53},  {10000, 209.07, 0.85, 1.08, 0.57},
    {20000, 209.54, 0.76, 0.87, 0.65}, {30000, 209.74, 0.65, 0.64, 0.63},
    {40000, 209.49, 0.57, 0.63, 0.68}, {50000, 209.49, 0.54, 0.54, 0.68},
    {60000, 209.54, 0.49, 0.48, 0.79}, {70000, 209.48, 0.44, 0.39, 0.71},
    {80000, 209.43, 0.41, 0.37, 0.75}, {90000, 209.49, 0.40, 0.34, 0.70},
    {100000, 209.40, 0.36, 0.32, 0.73}};

struct Options {
  std::string out_dir = ".", dev_dir;
  int runs = 100;
  bool quick = false;
};

using tool::UsageError;

Options ParseArgs(int argc, char** argv) {
  Options opt;
  tool::Options cli(
      "mcv-accuracy", {"--out DIR [--dev DATA_DIR] [--runs N] [--quick]"},
      "Computes every figure of the accuracy report (docs/ACCURACY.md): the paper's Table 3 on "
      "exact synthetic\nsilhouettes of its ball, the shapes, the samplers and bounds, carving, "
      "and the development renders.",
      "Writes DIR/ACCURACY.md and DIR/*.dat (the plots' data; scripts/accuracy-report.sh runs "
      "this program\nand turns them into docs/images/accuracy-*.png with gnuplot). Progress goes "
      "to stderr.\nExit status: 0 on success, 1 when a figure cannot be computed, 2 on a usage "
      "error.");
  cli.Text("out", 0, "DIR", "Folder for ACCURACY.md and the .dat files (default: .)", &opt.out_dir)
      .Text("dev", 0, "DATA_DIR",
            "The development renders (ground_truth.json, static/, calib/); without it, "
            "their section says they were not found",
            &opt.dev_dir)
      .Value("runs", 0, "N",
             "Runs behind each scatter figure (Table 3's rows, the shapes' Sobol' column; default "
             "100)",
             [&](const std::string& o, const std::string& v) {
               opt.runs = static_cast<int>(tool::Count(o, v, 1));
             })
      .Flag("quick", 0,
            "Six shapes without the classes, fewer carving and adaptive runs: a quick look, not "
            "the report's figures",
            &opt.quick);
  cli.ParseOptions(argc, argv);
  return opt;
}

// Computes every figure and writes OUT/ACCURACY.md and OUT/*.dat.
int Run(const Options& opt) {
  std::ostringstream md;
  auto P = [&md](const std::string& s) { md << s << "\n"; };
  auto log = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };

  // ===== The ball =====
  log("ball: rendering exact masks");
  const std::vector<Camera> rig = DefaultRig();
  const std::unique_ptr<Shape> ball = PaperBall();
  const std::vector<View> views = Render(rig, *ball);
  const double exact = ball->VolumeMm3();
  double t0 = Now();
  const Box paper_box = PaperBox(views, FindTopView(views));
  const double paper_box_ms = (Now() - t0) * 1000;
  t0 = Now();
  const Box tight_box = TightBox(views);
  const double tight_box_ms = (Now() - t0) * 1000;
  log("ball: dense hull");
  const VolumeEstimate hull_est = DenseHull(views);
  const double hull = hull_est.volume_mm3;
  const Aabb aabb = ball->Bounds();
  const double aabb_v = (aabb.hi[0] - aabb.lo[0]) * (aabb.hi[1] - aabb.lo[1]) *
                        (aabb.hi[2] - aabb.lo[2]);
  const double p_paper = hull / paper_box.VolumeMm3(), p_tight = hull / tight_box.VolumeMm3();

  const std::vector<Method> methods = {
      {"paper: random points, paper's box", SamplerKind::kRandom, BoundsKind::kPaper, 8},
      {"random points, tight box", SamplerKind::kRandom, BoundsKind::kTight, 8},
      {"Sobol' (Owen), tight box, 8 randomizations (default)", SamplerKind::kSobol,
       BoundsKind::kTight, 8},
      {"Sobol' (Owen), tight box, 4 randomizations", SamplerKind::kSobol, BoundsKind::kTight, 4},
      {"Sobol' (Owen), tight box, 2 randomizations", SamplerKind::kSobol, BoundsKind::kTight, 2},
      {"Sobol' (Owen), 8 randomizations, only in the tight box's undecided cells "
       "(method=stratified, 32768 cells)",
       SamplerKind::kSobol, BoundsKind::kTight, 8, true},
  };
  const std::vector<uint64_t> ns = {1000,  10000, 20000, 30000, 40000, 50000,
                                    60000, 70000, 80000, 90000, 100000};
  std::vector<std::vector<Stats>> table(methods.size());
  for (size_t m = 0; m < methods.size(); ++m) {
    log("ball: " + methods[m].name);
    const Box& box = methods[m].bounds == BoundsKind::kPaper ? paper_box : tight_box;
    for (uint64_t n : ns)
      table[m].push_back(Repeat(views, box, methods[m], n, opt.runs, exact, hull));
  }
  {
    std::ofstream dat(opt.out_dir + "/ball.dat");
    dat << "# N paper_err paper_cv";
    for (size_t m = 0; m < methods.size(); ++m)
      dat << " m" << m << "_points m" << m << "_err_exact m" << m << "_err_hull m" << m << "_cv";
    dat << "\n";
    for (size_t i = 0; i < ns.size(); ++i) {
      dat << ns[i] << " " << kPaperTable[i][2] << " " << kPaperTable[i][3];
      for (size_t m = 0; m < methods.size(); ++m)
        dat << " " << table[m][i].mean_points << " " << 100 * table[m][i].mean_abs_exact << " "
            << 100 * table[m][i].mean_abs_hull << " " << 100 * table[m][i].cv;
      dat << "\n";
    }
  }

  // Linear scramble against Owen's, same points through the exact projection.
  log("ball: scramble comparison");
  std::vector<ExactProjector> projectors;
  for (const View& v : views) projectors.emplace_back(v);
  auto scramble_cv = [&](Scramble sc, uint64_t per_rep, uint32_t reps, int m) {
    SobolSampler smp(sc);
    std::vector<double> vs;
    for (int r = 0; r < m; ++r) {
      uint64_t hits = 0;
      for (uint32_t k = 0; k < reps; ++k) {
        smp.Reset(MixSeed(5000 + r), k);
        double u[3];
        for (uint64_t i = 0; i < per_rep; ++i) {
          smp.Next(u);
          const cv::Vec3d x = tight_box.At(u[0], u[1], u[2]);
          bool in = true;
          for (const ExactProjector& q : projectors)
            if (!q.Inside(x)) {
              in = false;
              break;
            }
          hits += in;
        }
      }
      vs.push_back(tight_box.VolumeMm3() * double(hits) / double(per_rep * reps));
    }
    double mean = 0, ss = 0;
    for (double x : vs) mean += x / vs.size();
    for (double x : vs) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / (vs.size() - 1)) / mean;
  };
  struct ScrambleRow {
    uint64_t per_rep;
    uint32_t reps;
    double lin, owen;
  };
  std::vector<ScrambleRow> scramble_rows;
  for (auto [per_rep, reps] :
       std::vector<std::pair<uint64_t, uint32_t>>{{4096, 25}, {8192, 13}, {16384, 7}, {1024, 10}}) {
    const int m = opt.quick ? 20 : 100;
    scramble_rows.push_back({per_rep, reps, scramble_cv(Scramble::kLinear, per_rep, reps, m),
                             scramble_cv(Scramble::kOwen, per_rep, reps, m)});
  }

  // Carving.
  log("ball: carving");
  struct CarveRow {
    uint64_t voxels;
    double paper_v, paper_ms, tight_v, tight_ms;
  };
  std::vector<CarveRow> carve;
  for (uint64_t vox : std::vector<uint64_t>{1000, 10000, 100000, 1000000, 10000000}) {
    if (opt.quick && vox > 1000000) break;
    CarveRow r{vox, 0, 0, 0, 0};
    t0 = Now();
    r.paper_v = CarveVolume(views, paper_box, vox).volume_mm3;
    r.paper_ms = (Now() - t0) * 1000;
    t0 = Now();
    r.tight_v = CarveVolume(views, tight_box, vox).volume_mm3;
    r.tight_ms = (Now() - t0) * 1000;
    carve.push_back(r);
  }
  {
    std::ofstream dat(opt.out_dir + "/carving.dat");
    dat << "# voxels paper_err_hull tight_err_hull paper_err_exact tight_err_exact\n";
    for (const CarveRow& r : carve)
      dat << r.voxels << " " << 100 * std::abs(r.paper_v / hull - 1) << " "
          << 100 * std::abs(r.tight_v / hull - 1) << " " << 100 * std::abs(r.paper_v / exact - 1)
          << " " << 100 * std::abs(r.tight_v / exact - 1) << "\n";
  }

  // N for 0.1 % relative standard error.
  log("ball: N for 0.1 %");
  const double n_plain_paper = (1 - p_paper) / (p_paper * 1e-6);
  const double n_plain_tight = (1 - p_tight) / (p_tight * 1e-6);
  double qmc_points_01 = 0, qmc_reached_01 = 0;
  const int adapt_runs = opt.quick ? 20 : 50;
  for (int r = 0; r < adapt_runs; ++r) {
    EstimatorParams p;
    p.points = 2048;
    p.seed = MixSeed(9000 + r);
    AdaptiveInfo info;
    const VolumeEstimate e = EstimateVolumeAdaptive(views, tight_box, p, 1e-3, 100000000, &info);
    qmc_points_01 += double(e.points) / adapt_runs;
    qmc_reached_01 += info.reached ? 1.0 / adapt_runs : 0;
  }
  // From the fixed-N table: the smallest N whose CV is below 0.1 %.
  uint64_t table_n_01 = 0;
  for (size_t i = 0; i < ns.size(); ++i)
    if (table[2][i].cv <= 1e-3) {
      table_n_01 = static_cast<uint64_t>(table[2][i].mean_points);
      break;
    }

  // Adaptive N.
  log("ball: adaptive");
  struct AdaptRow {
    double target;
    double mean_points, max_points, reached, mean_rel_se, rms_err, bias, bias_se;
    int batches_max;
  };
  std::vector<AdaptRow> adapt;
  for (double target : {1e-3, 5e-4, 2e-4}) {
    AdaptRow row{target, 0, 0, 0, 0, 0, 0, 0, 0};
    std::vector<double> vs;
    for (int r = 0; r < adapt_runs; ++r) {
      EstimatorParams p;
      p.points = 10000;
      p.seed = MixSeed(20000 + r);
      AdaptiveInfo info;
      const VolumeEstimate e = EstimateVolumeAdaptive(views, tight_box, p, target, 10000000, &info);
      row.mean_points += double(e.points) / adapt_runs;
      row.max_points = std::max(row.max_points, double(e.points));
      row.reached += info.reached ? 1.0 / adapt_runs : 0;
      row.mean_rel_se += e.stderr_mm3 / e.volume_mm3 / adapt_runs;
      row.batches_max = std::max(row.batches_max, info.batches);
      vs.push_back(e.volume_mm3);
    }
    double mean = 0, ss = 0, sq = 0;
    for (double x : vs) mean += x / vs.size();
    for (double x : vs) {
      ss += (x - mean) * (x - mean);
      sq += (x / hull - 1) * (x / hull - 1);
    }
    row.rms_err = std::sqrt(sq / vs.size());
    row.bias = mean / hull - 1;
    row.bias_se = std::sqrt(ss / (vs.size() - 1) / vs.size()) / hull;
    adapt.push_back(row);
  }

  // ===== Shapes =====
  log("shapes");
  struct ShapeRow {
    std::string name, cls;
    double exact, hull, hull_se, measured, se, hit_tight, box_ratio;
  };
  std::vector<ShapeRow> shape_rows;
  for (const Item& it : Shapes(opt.quick)) {
    log("  " + it.name);
    const std::vector<View> v = Render(rig, *it.shape);
    const VolumeEstimate h = DenseHull(v);
    EstimatorParams p;
    p.points = 100000;
    p.seed = 4242;
    const Box tb = TightBox(v);
    const VolumeEstimate e = EstimateVolume(v, tb, p);
    const Box pb = PaperBox(v, FindTopView(v));
    shape_rows.push_back({it.name, it.cls, it.shape->VolumeMm3(), h.volume_mm3, h.stderr_mm3,
                          e.volume_mm3, e.stderr_mm3, h.volume_mm3 / tb.VolumeMm3(),
                          tb.VolumeMm3() / pb.VolumeMm3()});
  }
  const double ball_adjust = exact / hull;

  // ===== Dev scenes =====
  std::vector<DevScene> dev;
  if (!opt.dev_dir.empty()) dev = LoadDev(opt.dev_dir);
  struct DevRow {
    std::string id;
    double exact, hull_ref, hull, hull_se;
    Stats qmc, paper;
    double hit_tight, hit_paper;
    bool seg = false;
    Stats seg_qmc;
    double seg_hull = 0, min_iou = 1;
  };
  std::vector<DevRow> dev_rows;
  for (const DevScene& s : dev) {
    log("dev: " + s.id);
    const VolumeEstimate h = DenseHull(s.views);
    const Box tb = TightBox(s.views), pb = PaperBox(s.views, FindTopView(s.views));
    DevRow row{s.id,
               s.exact,
               s.hull_ref,
               h.volume_mm3,
               h.stderr_mm3,
               {},
               {},
               h.volume_mm3 / tb.VolumeMm3(),
               h.volume_mm3 / pb.VolumeMm3()};
    row.qmc = Repeat(s.views, tb, methods[2], 100000, opt.runs, s.exact, s.hull_ref);
    row.paper = Repeat(s.views, pb, methods[0], 100000, opt.runs, s.exact, s.hull_ref);
    if (!s.segmented.empty()) {
      try {
        const Box sb = TightBox(s.segmented);
        row.seg = true;
        row.seg_hull = DenseHull(s.segmented).volume_mm3;
        row.seg_qmc = Repeat(s.segmented, sb, methods[2], 100000, opt.runs, s.exact, s.hull_ref);
        for (double x : s.iou) row.min_iou = std::min(row.min_iou, x);
      } catch (const BoundsError& e) {
        log(std::string("  segmented masks give no box: ") + e.what());
      }
    }
    dev_rows.push_back(row);
  }

  // ===== The report =====
  P("# Accuracy report");
  P("");
  P("Generated by `scripts/accuracy-report.sh` (the program `tools/mcv-accuracy.cc`); every number "
    "and plot below comes from one run of it. Do not edit by hand.");
  P("");
  P(F("Setting: the paper's simulation on our synthetic rig: the default five-camera rig "
      "(`DefaultRig()`, "
      "1280x720, f = 1000 px), the paper's ball (r = 36.8 mm, exact volume %.2f cm^3) resting on "
      "the belt, "
      "exact silhouettes from `RenderMask` (a pixel is inside when the ray through its centre hits "
      "the ball). "
      "Protocol of the paper's Table 3: %d repetitions per N with independent seeds; mean measured "
      "volume, "
      "mean absolute relative error, coefficient of variation (CV = sd / mean), mean time per "
      "estimate "
      "(box given; this machine, %d threads available).",
      exact / 1000, opt.runs, cv::getNumberOfCPUs()));
  P("");
  P("## Two references: the exact volume and the visual hull");
  P("");
  P(F("Five silhouettes do not determine a ball: every method here measures the *visual hull*, the "
      "intersection of the five silhouette cones, which is larger than the ball. Its volume, by "
      "scrambled Sobol' points (2^24 points in the tight box), is **%.3f cm^3 +- %.4f** (standard "
      "error), "
      "**%+.2f %%** above the exact volume. That excess is the method's bias, removed by the "
      "adjustment "
      "factor (here %.4f); the sampling error is what remains around the hull. So each error is "
      "given "
      "twice: against the exact volume (what the paper reports; dominated by the hull's excess) "
      "and against "
      "the dense hull (the sampling error alone).",
      hull / 1000, hull_est.stderr_mm3 / 1000, 100 * (hull / exact - 1), ball_adjust));
  P("");
  P("The paper's figures were on real images of a real ball, whose hull excess was absorbed by an "
    "adjustment "
    "they do not state; their mean volume (209.4 cm^3 at N = 1e5) is 0.3 % from the exact one. "
    "Their errors "
    "are therefore comparable to ours *against the hull* (sampling error), and their CV to our "
    "CV.");
  P("");
  P("## Boxes");
  P("");
  P("| box | x | y | z | volume (cm^3) | / ball's AABB | hit fraction (hull / box) | time to build "
    "(ms) |");
  P("| --- | --- | --- | --- | --- | --- | --- | --- |");
  auto box_row = [&](const char* name, const Box& b, double ms) {
    P(F("| %s | %.2f .. %.2f | %.2f .. %.2f | %.2f .. %.2f | %.1f | %.3f | %.3f | %.2f |", name,
        b.x_l, b.x_u, b.y_l, b.y_u, b.z_l, b.z_u, b.VolumeMm3() / 1000, b.VolumeMm3() / aabb_v,
        hull / b.VolumeMm3(), ms));
  };
  box_row("paper's (section 4)", paper_box, paper_box_ms);
  box_row("tight (convex-hull cones, certified LP)", tight_box, tight_box_ms);
  P(F("| ball's own AABB (not available to a measurement) | %.2f .. %.2f | %.2f .. %.2f | %.2f .. "
      "%.2f | %.1f | 1 | %.3f | |",
      aabb.lo[0], aabb.hi[0], aabb.lo[1], aabb.hi[1], aabb.lo[2], aabb.hi[2], aabb_v / 1000,
      hull / aabb_v));
  P("");
  P("The tight box (`TightBox`, lib/core/bounds.cc) is the axis-aligned bounding box of the "
    "intersection of "
    "the belt's half-space z >= 0 with, per view, the cone over the convex hull of the "
    "silhouette's pixel "
    "corners (every object point projects into its silhouette, so it lies in every cone: the box "
    "never cuts "
    "the object). Each of its six faces is a linear program over those half-spaces, solved by a "
    "small dual "
    "simplex in bounds.cc; the solver only *proposes* the bound: the three planes active at its "
    "optimum "
    "give a dual certificate "
    "(y >= 0 with y1 n1 + y2 n2 + y3 n3 = e, so e . x <= y . d for every point of the "
    "intersection), checked "
    "in double precision, and a face without a certificate keeps the octagon-cone bound of the "
    "previous "
    "construction (vertex enumeration). On the core tests' rig it matches the visual hull's own "
    "extent (found "
    "by a hill climb inside the hull) to 0.1 % in volume (tests/core/bounds_test.cc prints it); "
    "its top lies "
    "above the ball because the hull itself does (the side cameras look down at about 40 degrees). "
    "Under lens "
    "distortion every boundary pixel's corners are used, with a slack for curved pixel edges.");
  P("");
  P("## Table 3, reproduced");
  P("");
  P("Paper (real ball, five webcams, 2012 PC):");
  P("");
  P("| N | mean V (cm^3) | mean abs. rel. error (%) | CV (%) | mean time (s) |");
  P("| --- | --- | --- | --- | --- |");
  for (const auto& r : kPaperTable)
    P(F("| %.0f | %.2f | %.2f | %.2f | %.2f |", r[0], r[1], r[2], r[3], r[4]));
  for (size_t m = 0; m < methods.size(); ++m) {
    P("");
    P("Ours: **" + methods[m].name + "**" +
      (methods[m].sampler == SamplerKind::kSobol ? " (randomizations of 2^k points: the points "
                                                   "drawn are between N and N (1 + 1/R), shown)"
                                                 : "") +
      ":");
    P("");
    P("| N | points drawn | mean V (cm^3) | abs. rel. error vs exact (%) | abs. rel. error vs hull "
      "(%) | CV (%) | mean reported SE (%) | mean time (ms) |");
    P("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for (size_t i = 0; i < ns.size(); ++i) {
      const Stats& s = table[m][i];
      P(F("| %llu | %.0f | %.3f | %.3f | %.4f | %.4f | %.4f | %.2f |", (unsigned long long)ns[i],
          s.mean_points, s.mean_v / 1000, 100 * s.mean_abs_exact, 100 * s.mean_abs_hull, 100 * s.cv,
          100 * s.mean_se, s.mean_ms));
    }
  }
  P("");
  P("![mean absolute relative error against N](images/accuracy-error.png)");
  P("");
  P("![coefficient of variation against N](images/accuracy-cv.png)");
  P("");
  const Stats& q = table[2].back();
  const Stats& q4 = table[3].back();
  const Stats& pp = table[0].back();
  const Stats& q2 = table[4].back();
  const Stats& qs = table[5].back();
  P("### At N = 100,000");
  P("");
  P("| method | CV (%) | mean abs. error vs hull (%) | vs exact (%) | figure to reach |");
  P("| --- | --- | --- | --- | --- |");
  P("| paper's Table 3 | 0.32 | (0.36 vs exact, after their adjustment) | 0.36 | |");
  P(F("| ours, paper's method (random, paper's box) | %.3f | %.3f | %.2f | |", 100 * pp.cv,
      100 * pp.mean_abs_hull, 100 * pp.mean_abs_exact));
  P(F("| ours, Sobol' + tight box (R = 8, default) | %.4f | %.4f | %.2f | CV <= 0.05: %s; error <= "
      "0.05: %s |",
      100 * q.cv, 100 * q.mean_abs_hull, 100 * q.mean_abs_exact,
      q.cv <= 5e-4 ? "**met**" : "**not met**",
      q.mean_abs_hull <= 5e-4 ? "**met**" : "**not met**"));
  P(F("| ours, Sobol' + tight box (R = 4) | %.4f | %.4f | %.2f | CV <= 0.05: %s; error <= 0.05: %s "
      "|",
      100 * q4.cv, 100 * q4.mean_abs_hull, 100 * q4.mean_abs_exact,
      q4.cv <= 5e-4 ? "**met**" : "**not met**",
      q4.mean_abs_hull <= 5e-4 ? "**met**" : "**not met**"));
  P(F("| ours, Sobol' + tight box (R = 2; draws %.0f points) | %.4f | %.4f | %.2f | CV <= 0.05: "
      "%s; error <= 0.05: %s |",
      q2.mean_points, 100 * q2.cv, 100 * q2.mean_abs_hull, 100 * q2.mean_abs_exact,
      q2.cv <= 5e-4 ? "**met**" : "**not met**",
      q2.mean_abs_hull <= 5e-4 ? "**met**" : "**not met**"));
  P(F("| ours, `method=stratified` (Sobol', R = 8, undecided cells of the tight box; draws %.0f "
      "points) | %.4f | %.4f | %.2f | CV <= 0.05: %s; error <= 0.05: %s |",
      qs.mean_points, 100 * qs.cv, 100 * qs.mean_abs_hull, 100 * qs.mean_abs_exact,
      qs.cv <= 5e-4 ? "**met**" : "**not met**",
      qs.mean_abs_hull <= 5e-4 ? "**met**" : "**not met**"));
  P(F("| space carving, 100,000 voxels in the paper's box (paper: 12.59 %% vs exact) | 0 "
      "(deterministic) | %.3f | %.2f | |",
      100 * std::abs(carve[2].paper_v / hull - 1), 100 * std::abs(carve[2].paper_v / exact - 1)));
  P("");
  P(F("Against the exact volume every five-view method is %.1f %% high: that is the hull, not the "
      "sampling, and it "
      "is what the adjustment factor (below, cross-validated per product class) is for.",
      100 * (hull / exact - 1)));
  P("");
  P("### Points needed for 0.1 % relative standard error");
  P("");
  P(F("- plain Monte Carlo in the paper's box (binomial, hit fraction %.3f): N = (1 - p) / (p "
      "0.001^2) = **%.0f**",
      p_paper, n_plain_paper));
  P(F("- plain Monte Carlo in the tight box (hit fraction %.3f): **%.0f**", p_tight,
      n_plain_tight));
  P(F("- scrambled Sobol' in the tight box, adaptive (`target-rel-error` = 0.001, starting at 2048 "
      "points, %d runs): "
      "mean **%.0f** points (target met in %.0f %% of runs), i.e. **%.1fx fewer** than the paper's "
      "method (goal: at least 10x)",
      adapt_runs, qmc_points_01, 100 * qmc_reached_01, n_plain_paper / qmc_points_01));
  if (table_n_01)
    P(F("- from the fixed-N table: the first N whose observed CV is below 0.1 %% draws %llu points "
        "(%.1fx fewer than "
        "the paper's method); the adaptive rule draws %.1fx that, because it stops on the "
        "*estimated* SE and grows N "
        "by at least doubling",
        (unsigned long long)table_n_01, n_plain_paper / table_n_01, qmc_points_01 / table_n_01));
  P("");
  P("## How the standard error of quasi-Monte Carlo is computed");
  P("");
  P("Sobol' points are deterministic; their error cannot be read off one run. Each measurement "
    "draws R "
    "independent randomizations (at least `replicates` R, default 8) of the same 2^k-point Sobol' "
    "net (k the "
    "smallest with 2^k 2R > N, so there are between R and 2R of them and N to N (1 + 1/R) points), "
    "each scrambled afresh. Under nested "
    "uniform (Owen) scrambling every point is uniform on the box, so each randomization's hit "
    "fraction f_r is "
    "an unbiased estimate of the hull fraction, and the R of them are independent and identically "
    "distributed. "
    "The estimate is their mean and its standard error is s / sqrt(R), s the sample standard "
    "deviation of the "
    "f_r (times the box volume). The reported SE is itself an estimate with R - 1 degrees of "
    "freedom (relative "
    "noise about 1 / sqrt(2 (R - 1)), 20 % for 13 randomizations); the tables compare its mean to "
    "the observed CV.");
  P("");
  P("Why fewer randomizations help: for the indicator of a solid with a smooth surface the "
    "variance of one "
    "scrambled net of n points falls as n^(-1-2/3) (the surface discontinuity limits it; by the "
    "same theory "
    "higher-order digital nets, which need a smooth integrand, cannot help an indicator: not "
    "tried). Other "
    "direction numbers cannot help either where it counts: any valid choice makes three Sobol' "
    "coordinates a "
    "(1, 3)-sequence in base 2 (t = sum of the polynomial degrees minus one), and t = 0 is "
    "impossible for a "
    "three-dimensional base-2 sequence; a (0, m, 3)-net exists only as a fixed-size net (the index "
    "i / n as one "
    "coordinate), which the extensible Sampler interface does not offer (not tried). With N = R n "
    "fixed the variance of the mean "
    "is proportional to R^(2/3) N^(-5/3): fewer, larger randomizations give a smaller error, at "
    "the price of a "
    "noisier SE. At N = 1e5, R = 8 (the default) draws 13 randomizations of 8192 points (106,496); "
    "R = 4 draws 7 of "
    "16384 (114,688) and R = 2 draws 4 of 32768 (131,072): the tables above show each with the "
    "points it drew. "
    "Scaled to the default's points by N^(-5/6), their CVs at N = 1e5 would be " +
    F("%.4f %% (R = 8), %.4f %% (R = 4) and %.4f %% (R = 2)", 100 * table[2].back().cv,
      100 * table[3].back().cv *
          std::pow(table[3].back().mean_points / table[2].back().mean_points, 5.0 / 6),
      100 * table[4].back().cv *
          std::pow(table[4].back().mean_points / table[2].back().mean_points, 5.0 / 6)) +
    ": fewer randomizations are better per point too, at the price of a noisier reported SE.");
  P("");
  P(F("Scrambles compared (ball, tight box, the same points through the exact projection; CV over "
      "%d independent "
      "seeds, so each CV is itself uncertain by about 1 / sqrt(2 (%d - 1)) = %.0f %%):",
      opt.quick ? 20 : 100, opt.quick ? 20 : 100,
      100 / std::sqrt(2.0 * ((opt.quick ? 20 : 100) - 1))));
  P("");
  P("| randomizations x points | linear scramble + digital shift (Matousek) CV (%) | nested "
    "uniform (Owen, hash-based) CV (%) |");
  P("| --- | --- | --- |");
  for (const ScrambleRow& r : scramble_rows)
    P(F("| %u x %llu | %.4f | %.4f |", r.reps, (unsigned long long)r.per_rep, 100 * r.lin,
        100 * r.owen));
  P("");
  P("On this indicator the two scrambles are within each other's noise: the gain comes from the "
    "tight box and "
    "the number of randomizations, not from the scramble. Owen scrambling (Laine-Karras / Burley "
    "hash form: "
    "each digit flipped by a hash of the seed and the digits above it, then a random digital shift "
    "so that each "
    "point is exactly uniform) is nevertheless the default, because its variance is provably never "
    "more than a "
    "constant times plain Monte Carlo's for any square-integrable integrand (Owen 1997), which the "
    "linear "
    "scramble does not guarantee, and it costs a few integer operations per coordinate.");
  P("");
  P("## Adaptive N (`target-rel-error`, `max-points`)");
  P("");
  P(F("Starting at 10,000 points, capped at 10,000,000; %d runs per target; errors against the "
      "dense hull.",
      adapt_runs));
  P("");
  P("| target | mean points | max points | target met | mean reported rel. SE | rms rel. error vs "
    "hull | bias vs hull (+- its SE) | max batches |");
  P("| --- | --- | --- | --- | --- | --- | --- | --- |");
  for (const AdaptRow& a : adapt)
    P(F("| %.2f %% | %.0f | %.0f | %.0f %% | %.4f %% | %.4f %% | %+.4f %% +- %.4f %% | %d |",
        100 * a.target, a.mean_points, a.max_points, 100 * a.reached, 100 * a.mean_rel_se,
        100 * a.rms_err, 100 * a.bias, 100 * a.bias_se, a.batches_max));
  P("");
  P("`EstimateVolumeAdaptive` (lib/core/adaptive.cc) first runs the plain estimate with `points`; "
    "while the "
    "relative SE is above the target it adds a batch of fresh, independent randomizations (a "
    "derived seed), "
    "sized from the error so far and the sampler's rate (N^(-5/6) for Sobol', N^(-1/2) for random "
    "points), at "
    "least doubling the points, at most 8x, never past `max-points`. Nothing is thrown away: all "
    "batches are "
    "combined, with weights fixed by their sizes alone (w ~ N^(5/3), the inverse of the model "
    "variance), not by "
    "their observed errors, so a batch that happens to look precise is not favoured. Each batch is "
    "unbiased "
    "given the batches before it; the only way the stopping rule can bias the result is through a "
    "correlation between a batch's estimate and its own SE (it decides whether to stop). For an "
    "indicator that "
    "correlation is weak, and the bias column above measures it: it is compared with its own "
    "standard error.");
  P("");
  P("## Space carving");
  P("");
  P("| voxels | paper's box: V (cm^3) | vs exact (%) | vs hull (%) | time (ms) | tight box: V "
    "(cm^3) | vs exact (%) | vs hull (%) | time (ms) |");
  P("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
  for (const CarveRow& r : carve)
    P(F("| %llu | %.2f | %+.2f | %+.3f | %.1f | %.2f | %+.2f | %+.3f | %.1f |",
        (unsigned long long)r.voxels, r.paper_v / 1000, 100 * (r.paper_v / exact - 1),
        100 * (r.paper_v / hull - 1), r.paper_ms, r.tight_v / 1000, 100 * (r.tight_v / exact - 1),
        100 * (r.tight_v / hull - 1), r.tight_ms));
  P("");
  P("![carving error against voxels](images/accuracy-carving.png)");
  P("");
  P("Ours (`method=carving`, `CarveVolume`): the box is divided into about `voxels` near-cubic "
    "voxels, a voxel "
    "is counted when its *centre* projects into the silhouette in every view, and the volume is "
    "the count times "
    "the voxel volume. This is a midpoint rule on the visual hull and converges to it as the "
    "voxels shrink. The "
    "paper's comparison (Chalidabhongse et al.'s space carving, 100,000 voxels in the bounding "
    "box, 235.04 "
    "cm^3, +12.59 %) is not specified further; a carving that keeps a voxel when any part of it "
    "projects "
    "inside the silhouettes (the conservative variant, common in carving) overestimates by about "
    "the surface "
    "area times half a voxel edge: " +
    F("at 100,000 voxels in the paper's box (edge %.2f mm) that is %.1f cm^2 x %.2f mm = %.1f %% "
      "of the ball, which "
      "with the hull's own %+.1f %% gives about %+.1f %%, consistent with the paper's +12.59 %%. ",
      std::cbrt(paper_box.VolumeMm3() / 1e5), 4 * CV_PI * 36.8 * 36.8 / 100,
      std::cbrt(paper_box.VolumeMm3() / 1e5) / 2,
      100 * 4 * CV_PI * 36.8 * 36.8 * std::cbrt(paper_box.VolumeMm3() / 1e5) / 2 / exact,
      100 * (hull / exact - 1),
      100 * ((hull + 4 * CV_PI * 36.8 * 36.8 * std::cbrt(paper_box.VolumeMm3() / 1e5) / 2) / exact -
             1)) +
    "(A guess at their variant, not a reproduction.) "
    "Our centre rule has no such systematic excess, but its error is not random either: it is a "
    "deterministic function of where the grid falls, with no standard error to report.");
  P("");
  P("## Shapes that are not balls");
  P("");
  P("Each shape rests on the belt under the rig; exact masks from the renderer; measured with "
    "Sobol' + tight "
    "box, N = 100,000, one seed. 'Hull excess' is the dense hull against the exact volume: the "
    "five-view "
    "method's bias for that shape. 'Hit fraction' is hull / tight box.");
  P("");
  P("| shape | class | exact (cm^3) | dense hull (cm^3) | hull excess (%) | measured (cm^3) +- SE "
    "| measured vs exact (%) | measured vs hull (%) | hit fraction | tight / paper box |");
  P("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
  for (const ShapeRow& r : shape_rows)
    P(F("| %s | %s | %.2f | %.2f | %+.2f | %.2f +- %.3f | %+.2f | %+.3f | %.3f | %.3f |",
        r.name.c_str(), r.cls.c_str(), r.exact / 1000, r.hull / 1000, 100 * (r.hull / r.exact - 1),
        r.measured / 1000, r.se / 1000, 100 * (r.measured / r.exact - 1),
        100 * (r.measured / r.hull - 1), r.hit_tight, r.box_ratio));
  P("");
  P("### After the adjustment, cross-validated");
  P("");
  P("The adjustment of a class is fitted as `mcv-fit-adjustment` does (mean ratio exact / "
    "measured). "
    "Leave-one-out: each member is adjusted by the factor fitted on the *other* members of its "
    "class. For "
    "comparison, the error when the ball's factor is used for everything.");
  P("");
  P(F("| class | members | fitted factor | LOO mean abs. error (%%) | LOO max abs. error (%%) | "
      "unadjusted mean abs. error (%%) | with the ball's factor (%.4f): mean abs. error (%%) |",
      ball_adjust));
  P("| --- | --- | --- | --- | --- | --- | --- |");
  std::map<std::string, std::vector<const ShapeRow*>> classes;
  for (const ShapeRow& r : shape_rows) classes[r.cls].push_back(&r);
  for (const auto& [cls, rows] : classes) {
    const size_t n = rows.size();
    double all = 0, raw = 0, ballf = 0;
    for (const ShapeRow* r : rows) {
      all += r->exact / r->measured / n;
      raw += std::abs(r->measured / r->exact - 1) / n;
      ballf += std::abs(ball_adjust * r->measured / r->exact - 1) / n;
    }
    if (n < 2) {
      P(F("| %s | 1 | %.4f | (needs 2) | | %.2f | %.2f |", cls.c_str(), all, 100 * raw,
          100 * ballf));
      continue;
    }
    double loo_mean = 0, loo_max = 0;
    for (size_t i = 0; i < n; ++i) {
      double a = 0;
      for (size_t j = 0; j < n; ++j)
        if (j != i) a += rows[j]->exact / rows[j]->measured / (n - 1);
      const double err = std::abs(a * rows[i]->measured / rows[i]->exact - 1);
      loo_mean += err / n;
      loo_max = std::max(loo_max, err);
    }
    P(F("| %s | %zu | %.4f | %.2f | %.2f | %.2f | %.2f |", cls.c_str(), n, all, 100 * loo_mean,
        100 * loo_max, 100 * raw, 100 * ballf));
  }
  P("");
  P("The hull's excess depends on the shape and, for a non-convex or tilted object, on its pose: a "
    "single "
    "factor per product class is only as good as the class is uniform. The LOO column is the error "
    "to expect "
    "on a new object of the class; fit the factor on reference objects of the product "
    "(tools/mcv-fit-adjustment).");
  P("");
  P("## Development renders (data/dev)");
  P("");
  if (dev_rows.empty()) {
    P("Not found when this report was generated (pass `--dev` / set MCV_DEV_DATA).");
  } else {
    P("Blender Cycles renders with true masks and true cameras (`gt_cameras.yml`); the dense "
      "visual hull figure of "
      "`ground_truth.json` (adaptive voxel carving by the data's authors) is the hull reference "
      "here, and ours is shown beside it. "
      "N = 100,000, " +
      std::to_string(opt.runs) + " repetitions.");
    P("");
    P("| scene | exact (cm^3) | hull, ground_truth.json (cm^3) | hull, ours (cm^3) +- SE | method "
      "| mean V (cm^3) | vs exact (%) | mean abs. error vs hull (%) | CV (%) | hit fraction |");
    P("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for (const DevRow& r : dev_rows) {
      P(F("| %s | %.3f | %.3f | %.3f +- %.4f | paper (random, paper's box) | %.3f | %+.2f | %.3f | "
          "%.3f | %.3f |",
          r.id.c_str(), r.exact / 1000, r.hull_ref / 1000, r.hull / 1000, r.hull_se / 1000,
          r.paper.mean_v / 1000, 100 * (r.paper.mean_v / r.exact - 1), 100 * r.paper.mean_abs_hull,
          100 * r.paper.cv, r.hit_paper));
      P(F("| | | | | Sobol' + tight box | %.3f | %+.2f | %.4f | %.4f | %.3f |", r.qmc.mean_v / 1000,
          100 * (r.qmc.mean_v / r.exact - 1), 100 * r.qmc.mean_abs_hull, 100 * r.qmc.cv,
          r.hit_tight));
    }
    P("");
    P("The same scenes through the real segmentation (`Segmenter` with the empty-belt reference, "
      "default "
      "parameters) of the rendered frames instead of the true masks: the segmentation's error adds "
      "to the hull's.");
    P("");
    P("| scene | lowest IoU of the five masks | dense hull of the segmented masks (cm^3) | vs "
      "true-mask hull (%) | Sobol' + tight box mean V (cm^3) | vs exact (%) | CV (%) |");
    P("| --- | --- | --- | --- | --- | --- | --- |");
    for (const DevRow& r : dev_rows) {
      if (!r.seg) {
        P("| " + r.id + " | (no usable masks) | | | | | |");
        continue;
      }
      P(F("| %s | %.4f | %.3f | %+.2f | %.3f | %+.2f | %.4f |", r.id.c_str(), r.min_iou,
          r.seg_hull / 1000, 100 * (r.seg_hull / r.hull_ref - 1), r.seg_qmc.mean_v / 1000,
          100 * (r.seg_qmc.mean_v / r.exact - 1), 100 * r.seg_qmc.cv));
    }
    P("");
    P("View by view (IoU, boundary error in pixels, the volume error each view's segmentation "
      "causes), with the "
      "true cameras and with the project's own calibration: [ACCURACY-DEV.md](ACCURACY-DEV.md), "
      "regenerated by "
      "`scripts/dev-report.sh`.");
  }
  P("");
  P("## Using it on a line");
  P("");
  P("The `mcvolume` properties behind these figures: `points` (N), `sampler` (random / sobol), "
    "`bounds` "
    "(paper / tight), `method` (monte-carlo / carving / stratified), `voxels` (for carving), "
    "`cells` (for "
    "stratified), `target-rel-error` (0 = off; "
    "else N grows from `points` until the relative standard error is below it), `max-points` (the "
    "cap), "
    "`adjustment` (the product class's factor). The record's `points` says how many points were "
    "drawn, "
    "`stderr` the standard error.");
  P("");
  P("To fit the adjustment of a product class, measure reference objects of known volume (water "
    "displacement, or a calibrated solid), write their volumes as `id,true_volume_cm3` lines, and "
    "run");
  P("");
  P("```");
  P("mcv-fit-adjustment --reference refs.csv measurements.jsonl");
  P("```");
  P("");
  P("on mcvolume's JSON records (one a line as the element writes them, pretty-printed as `jq "
    ".` prints them, or in JSON arrays; matched by `object-id`, or in file order when they "
    "carry none; the raw volume is used, so an adjustment already applied does not matter). "
    "It prints a report: every object's measured and true volume, their ratio, its adjusted "
    "volume and error, also with the object left out of the fit; then the factor (mean of the "
    "ratios true / measured) with its standard error, the least-squares factor for "
    "comparison, the expected error of one new object (the ratios' scatter), and the property "
    "to set, `adjustment=...`. `--json` prints the same as one JSON object, `--value` the "
    "factor alone: `adjustment=$(mcv-fit-adjustment --value --reference refs.csv m.jsonl)`. "
    "The mean ratio is the default because a hull's excess is a fraction of the volume set by "
    "the shape: ratios of one class scatter alike at any size, and each object counts once "
    "(least squares through the origin, `--method ls`, would weight large objects by the "
    "square of their volume).");
  P("");
  P("## Not covered here");
  P("");
  P("- The real segmentation is shown on the development renders only, not on the synthetic ball "
    "of Table 3 "
    "(its renderer's frames would need the same empty-belt reference).");
  P("- Timings are of the estimator alone (box given) on this machine, which was shared with other "
    "builds while "
    "the report ran (2 cores, often loaded): read them as upper bounds. The tight box itself and "
    "the kernel's "
    "timings are in docs/PERFORMANCE.md. The stratified rows' times include classifying the "
    "cells.");
  if (q.cv > 5e-4)
    P(F("- The goal CV <= 0.05 %% at N = 1e5 (paper 0.32 %%) is not reached by the default "
        "estimator (8 "
        "randomizations, %.3f %%), whose volume is box volume x hits / points as in the paper; "
        "`method=stratified` "
        "reaches %.4f %% at the same N by sampling only the cells the silhouettes leave undecided "
        "(its record's "
        "points and hits are then those cells', docs/RECORD.md).",
        100 * q.cv, 100 * qs.cv));
  std::ofstream(opt.out_dir + "/ACCURACY.md") << md.str();
  log("written " + opt.out_dir + "/ACCURACY.md");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tool::Main("mcv-accuracy", argc, argv, ParseArgs, Run); }
