// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-dev-report: the accuracy report on the development renders with
// per-view diagnostics (issue #4). scripts/dev-report.sh runs it and writes
// docs/ACCURACY-DEV.md.
//
//   mcv-dev-report --dev DATA_DIR [--calib RIG.yml] [--points N] [--seed S]
//                  [--scene ID]... [--md FILE] [--json FILE]
//                  [--segmented-masks DIR] [--save-masks DIR] [--images DIR]
//   mcv-dev-report --dev DATA_DIR --board-spec      (prints "COLSxROWS SQUARE_MM")
//
// For every scene of DATA_DIR/ground_truth.json (every top-level list whose
// entries have "images" and "masks"): the frames are segmented by lib's
// Segmenter with the scene's empty-belt references and silhouettesegment's
// default parameters, and by the paper's pipeline (no reference); each view's
// mask is compared with the true mask (IoU, symmetric boundary distance,
// signed area error); the volume is estimated with the true masks, with the
// segmented masks, and with each view's segmented mask alone swapped into the
// true set, with the true cameras (gt_cameras.yml) and, given --calib, with
// the project's own calibration.
//
// --segmented-masks DIR reads the "segmented" masks from DIR/<scene>/<name of
// the true mask> instead of segmenting (for checking the report against masks
// of known error); --save-masks DIR writes the segmented masks in that layout;
// --images DIR writes DIR/dev-<scene>.png, the masks' differences per view.
#include "core/bounds.h"
#include "core/calibration.h"
#include "core/estimator.h"
#include "core/measure.h"
#include "core/subpixel.h"
#include "segment/segmentation.h"
#include "devdata.h"
#include "tool.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace mcv;

namespace {

constexpr auto F = tool::Format;

using tool::NotFoundError;
using tool::UsageError;

// ---- input ----

struct DevView {
  devdata::DevCamera cam;
  std::string image, mask, background;  // paths
};

// A scene of ground_truth.json with a single exact volume, and its views.
struct DevScene : devdata::DevScene {
  std::vector<DevView> views;
};

// Scenes the report cannot evaluate (no single exact volume, e.g. a
// multi-object sequence) are named in *skipped with the reason.
std::vector<DevScene> LoadScenes(const std::string& dir, const std::vector<std::string>& only,
                                 std::vector<std::string>* skipped) {
  const std::string gt_file = dir + "/ground_truth.json", cam_file = dir + "/gt_cameras.yml";
  const std::vector<devdata::DevScene> truth = devdata::LoadScenes(dir);
  const std::vector<devdata::DevCamera> cams = devdata::LoadNamedCameras(cam_file);
  std::vector<DevScene> out;
  for (const devdata::DevScene& s : truth) {
    if (!only.empty() && std::find(only.begin(), only.end(), s.id) == only.end()) continue;
    if (!s.has_volume) {
      skipped->push_back(s.id + " (" + s.list + "): no single exact volume_mm3");
      continue;
    }
    DevScene scene;
    static_cast<devdata::DevScene&>(scene) = s;
    for (size_t i = 0; i < s.images.size(); ++i) {
      DevView v;
      std::string key = devdata::CameraKeyOf(s.images[i]);
      if (key.empty()) key = "cam" + std::to_string(i);
      const auto cam = std::find_if(cams.begin(), cams.end(),
                                    [&key](const devdata::DevCamera& c) { return c.key == key; });
      if (cam == cams.end()) throw std::runtime_error(cam_file + ": no camera '" + key + "'");
      v.cam = *cam;
      v.image = dir + "/" + s.images[i];
      v.mask = dir + "/" + s.masks[i];
      v.background = dir + "/" + devdata::BackgroundOf(s, i);
      scene.views.push_back(v);
    }
    if (scene.views.size() < 2)
      throw std::runtime_error(gt_file + ": scene '" + scene.id + "' has fewer than two views");
    out.push_back(scene);
  }
  for (const std::string& id : only)
    if (std::none_of(out.begin(), out.end(), [&](const DevScene& s) { return s.id == id; }) &&
        std::none_of(skipped->begin(), skipped->end(),
                     [&](const std::string& s) { return s.rfind(id + " (", 0) == 0; }))
      throw NotFoundError("--scene " + id + ": no such scene in " + gt_file);
  if (out.empty())
    throw std::runtime_error(gt_file + ": no scenes with images, masks and an exact volume_mm3");
  return out;
}

cv::Mat ReadImage(const std::string& path, int flags) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error(path + ": cannot be read as an image");
  return m;
}

cv::Mat ReadMask(const std::string& path, const Camera& cam) {
  cv::Mat m = ReadImage(path, cv::IMREAD_GRAYSCALE);
  if (m.cols != cam.width || m.rows != cam.height)
    throw std::runtime_error(path + F(": mask is %dx%d, the camera's images are %dx%d", m.cols,
                                      m.rows, cam.width, cam.height));
  return m != 0;  // 0 / 255
}

// ---- per-view mask diagnostics ----

// Pixels of the mask with a 4-neighbour outside it (the image border counts as outside).
cv::Mat Boundary(const cv::Mat& mask) {
  cv::Mat eroded;
  cv::erode(mask, eroded, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  return mask & ~eroded;
}

struct MaskStats {
  int area_true = 0, area_seg = 0;
  double iou = 0;
  double area_error = 0;  // (seg - true) / true
  // Mean edge offset (px, + outwards): the area difference spread over the
  // true outline's length.
  double edge_offset = 0;
  // Mean absolute edge error (px): the pixels where the masks differ, spread
  // over the true outline's length.
  double edge_error = 0;
  // Symmetric boundary distance (px): the distance of every boundary pixel of
  // one mask to the nearest boundary pixel of the other, both ways, pooled.
  double boundary_mean = -1, boundary_p95 = -1, boundary_max = -1;  // < 0: a mask is empty
};

void DistancesFrom(const cv::Mat& from_boundary, const cv::Mat& to_boundary,
                   std::vector<float>* out) {
  cv::Mat dist;
  // Distance to the nearest zero pixel: zeros on to_boundary.
  const cv::Mat not_boundary = ~to_boundary;
  cv::distanceTransform(not_boundary, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  for (int r = 0; r < from_boundary.rows; ++r) {
    const uint8_t* b = from_boundary.ptr<uint8_t>(r);
    const float* d = dist.ptr<float>(r);
    for (int c = 0; c < from_boundary.cols; ++c)
      if (b[c]) out->push_back(d[c]);
  }
}

MaskStats CompareMasks(const cv::Mat& seg, const cv::Mat& truth) {
  MaskStats s;
  s.area_true = cv::countNonZero(truth);
  s.area_seg = cv::countNonZero(seg);
  s.iou = MaskIoU(seg, truth);
  s.area_error = s.area_true ? double(s.area_seg - s.area_true) / s.area_true : 0;
  if (s.area_true == 0 || s.area_seg == 0) return s;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(truth.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  double perimeter = 0;
  for (const auto& c : contours) perimeter += cv::arcLength(c, true);
  if (perimeter > 0) {
    s.edge_offset = (s.area_seg - s.area_true) / perimeter;
    s.edge_error = cv::countNonZero(seg != truth) / perimeter;
  }
  const cv::Mat bs = Boundary(seg), bt = Boundary(truth);
  std::vector<float> d;
  DistancesFrom(bs, bt, &d);
  DistancesFrom(bt, bs, &d);
  double sum = 0;
  for (float x : d) sum += x;
  s.boundary_mean = sum / d.size();
  // Nearest-rank 95th percentile.
  const size_t k = static_cast<size_t>(std::ceil(0.95 * d.size())) - 1;
  std::nth_element(d.begin(), d.begin() + k, d.end());
  s.boundary_p95 = d[k];
  s.boundary_max = *std::max_element(d.begin(), d.end());
  return s;
}

// ---- volumes ----

struct Volume {
  bool ok = false;
  std::string note;  // why there is no volume
  double v = 0, se = 0, hit_fraction = 0;
  uint64_t points = 0;
};

std::vector<View> MakeViews(const std::vector<Camera>& cams, const std::vector<cv::Mat>& masks) {
  std::vector<View> v;
  for (size_t i = 0; i < cams.size(); ++i) v.push_back({cams[i], masks[i]});
  return v;
}

Box Union(const Box& a, const Box& b) {
  if (a.Empty()) return b;
  if (b.Empty()) return a;
  return {std::min(a.x_l, b.x_l), std::max(a.x_u, b.x_u), std::min(a.y_l, b.y_l),
          std::max(a.y_u, b.y_u), std::min(a.z_l, b.z_l), std::max(a.z_u, b.z_u)};
}

Volume Estimate(const std::vector<View>& views, const Box& box, const EstimatorParams& p) {
  Volume out;
  if (box.Empty()) {
    out.note = "the silhouette cones do not meet";
    return out;
  }
  const VolumeEstimate e = EstimateVolume(views, box, p);
  out.ok = true;
  out.v = e.volume_mm3;
  out.se = e.stderr_mm3;
  out.points = e.points;
  out.hit_fraction = e.hit_fraction();
  return out;
}

// The volume change from replacing view i's true mask by `seg_i`: the region
// inside every true silhouette but outside seg_i is lost, the region inside
// seg_i and every other true silhouette but outside true mask i is gained.
Volume SwapDelta(const std::vector<Camera>& cams, const std::vector<cv::Mat>& truth,
                 const cv::Mat& seg_i, size_t i, const Box& box, const EstimatorParams& p) {
  Volume out;
  if (box.Empty()) {
    out.note = "no box";
    return out;
  }
  const std::vector<View> tv = MakeViews(cams, truth);
  const View sv{cams[i], seg_i};
  auto others = [&](const cv::Vec3d& x) {
    for (size_t j = 0; j < tv.size(); ++j)
      if (j != i && !InsideSilhouette(tv[j], x)) return false;
    return true;
  };
  const VolumeEstimate lost = EstimateVolume(
      [&](const cv::Vec3d& x) {
        return InsideSilhouette(tv[i], x) && !InsideSilhouette(sv, x) && others(x);
      },
      box, p);
  const VolumeEstimate gained = EstimateVolume(
      [&](const cv::Vec3d& x) {
        return InsideSilhouette(sv, x) && !InsideSilhouette(tv[i], x) && others(x);
      },
      box, p);
  out.ok = true;
  out.v = gained.volume_mm3 - lost.volume_mm3;
  out.se = gained.stderr_mm3 + lost.stderr_mm3;
  out.points = gained.points;
  return out;
}

// Volumes of one scene with one set of cameras. The true, segmented and
// swapped sets share one box (the union of their tight boxes, which contains
// every one of their hulls) and one seed: the same points, so a difference
// between two of them comes from the points where the masks differ.
struct CameraRun {
  std::string label;
  Volume truth, seg, paper;
  Volume element;  // segmented masks through Measure at mcvolume's defaults (100,000 points, tight
                   // box)
  Volume soft;     // soft-edged masks read through SubpixelView (sub-pixel point test)
  std::vector<Volume> swap;  // view i's segmented mask in the true set
  // The change swap[i] - truth measured directly: the volume the swap gains
  // minus the volume it loses, each estimated on its own (v = change, se = the
  // sum of the two SEs), so its SE is that of two small regions.
  std::vector<Volume> swap_delta;
  std::vector<Volume> grow;  // view i's true mask grown by one pixel (4-neighbour dilation)
  Box box;
};

constexpr int kSubpixelFactor = 4;

CameraRun RunCameras(const std::string& label, const std::vector<Camera>& cams,
                     const std::vector<cv::Mat>& truth, const std::vector<cv::Mat>& seg,
                     const std::vector<cv::Mat>& paper, const std::vector<cv::Mat>& soft,
                     const EstimatorParams& p) {
  CameraRun run;
  run.label = label;
  std::vector<std::vector<cv::Mat>> sets = {truth, seg};
  for (size_t i = 0; i < truth.size(); ++i) {
    sets.push_back(truth);
    sets.back()[i] = seg[i];
  }
  for (size_t i = 0; i < truth.size(); ++i) {
    cv::Mat grown;  // a new image: the sets' cv::Mat copies share the true masks' pixels
    cv::dilate(truth[i], grown, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
    sets.push_back(truth);
    sets.back()[i] = grown;
  }
  std::vector<std::string> notes(sets.size());
  Box box;
  for (size_t k = 0; k < sets.size(); ++k) {
    try {
      if (std::any_of(sets[k].begin(), sets[k].end(),
                      [](const cv::Mat& m) { return cv::countNonZero(m) == 0; }))
        notes[k] = "an empty silhouette";
      else box = Union(box, TightBox(MakeViews(cams, sets[k])));
    } catch (const BoundsError& e) {
      notes[k] = e.what();
    }
  }
  run.box = box;
  std::vector<Volume> v(sets.size());
  for (size_t k = 0; k < sets.size(); ++k) {
    if (!notes[k].empty()) {
      v[k].note = notes[k];
      continue;
    }
    v[k] = Estimate(MakeViews(cams, sets[k]), box, p);
  }
  run.truth = v[0];
  run.seg = v[1];
  run.swap.assign(v.begin() + 2, v.begin() + 2 + truth.size());
  for (size_t i = 0; i < truth.size(); ++i)
    run.swap_delta.push_back(SwapDelta(cams, truth, seg[i], i, box, p));
  run.grow.assign(v.begin() + 2 + truth.size(), v.end());
  {
    MeasureParams mp;  // mcvolume's defaults: Sobol', tight box, 100,000 points
    mp.estimator.seed = p.seed;
    std::vector<std::string> names;
    const MeasurementRecord rec = Measure(MakeViews(cams, seg), names, mp);
    run.element.ok = rec.note.empty();
    run.element.note = rec.note;
    run.element.v = rec.estimate.volume_mm3;
    run.element.se = rec.estimate.stderr_mm3;
    run.element.points = rec.estimate.points;
    run.element.hit_fraction = rec.estimate.hit_fraction();
  }
  // Soft edges through the sub-pixel point test, in their own tight box.
  if (soft.empty()) {
    run.soft.note = "not segmented here";
  } else {
    try {
      std::vector<View> sv;
      for (size_t i = 0; i < cams.size(); ++i)
        sv.push_back(SubpixelView(View{cams[i], soft[i]}, kSubpixelFactor));
      run.soft = Estimate(sv, TightBox(sv), p);
    } catch (const BoundsError& e) {
      run.soft.note = e.what();
    }
  }
  // The paper's pipeline gets its own box (its masks may bound a far larger region).
  try {
    if (std::any_of(paper.begin(), paper.end(),
                    [](const cv::Mat& m) { return cv::countNonZero(m) == 0; })) {
      run.paper.note = "an empty silhouette";
    } else {
      const std::vector<View> pv = MakeViews(cams, paper);
      run.paper = Estimate(pv, TightBox(pv), p);
    }
  } catch (const BoundsError& e) {
    run.paper.note = e.what();
  }
  return run;
}

// ---- calibration against the true cameras ----

double RotationAngleDeg(const cv::Matx33d& a, const cv::Matx33d& b) {
  const cv::Matx33d d = a * b.t();
  const double c = std::clamp((cv::trace(d) - 1) / 2, -1.0, 1.0);
  return std::acos(c) * 180 / CV_PI;
}

// ---- pictures ----

// One view's panel: the frame around the object with the segmented-only
// pixels in red and the true-only pixels in blue (top: whole object; bottom:
// a 4x zoom where the two masks disagree most), labelled.
cv::Mat ViewPanel(const cv::Mat& rgb, const cv::Mat& seg, const cv::Mat& truth,
                  const std::string& label) {
  const int kHeight = 240, kZoomWindow = 60, kZoom = 4;
  cv::Mat tinted;
  rgb.copyTo(tinted);
  tinted.setTo(cv::Scalar(0, 0, 255), seg & ~truth);
  tinted.setTo(cv::Scalar(255, 64, 0), truth & ~seg);
  cv::Rect box = cv::boundingRect(truth) | cv::boundingRect(seg);
  box = cv::Rect(box.x - 8, box.y - 8, box.width + 16, box.height + 16) &
        cv::Rect(0, 0, rgb.cols, rgb.rows);
  if (box.empty()) box = cv::Rect(0, 0, rgb.cols, rgb.rows);
  const int side = std::max(box.width, box.height);
  const double scale = double(kHeight) / side;
  cv::Mat top(kHeight, kHeight, CV_8UC3, cv::Scalar(0, 0, 0)), crop;
  cv::resize(tinted(box), crop, cv::Size(), scale, scale, cv::INTER_AREA);
  crop.copyTo(top(cv::Rect(0, 0, std::min(crop.cols, kHeight), std::min(crop.rows, kHeight)) &
                  cv::Rect(0, 0, crop.cols, crop.rows)));
  // Where the masks disagree most (density of differing pixels).
  cv::Mat diff = (seg != truth) / 255, density;
  diff.convertTo(diff, CV_32F);
  cv::boxFilter(diff, density, -1, cv::Size(kZoomWindow, kZoomWindow), cv::Point(-1, -1), false);
  cv::Point worst;
  double most = 0;
  cv::minMaxLoc(density, nullptr, &most, nullptr, &worst);
  if (most == 0) {  // identical masks: zoom on the boundary's top
    const cv::Rect t = cv::boundingRect(truth);
    worst = cv::Point(t.x + t.width / 2, t.y);
  }
  cv::Rect zoom(worst.x - kZoomWindow / 2, worst.y - kZoomWindow / 2, kZoomWindow, kZoomWindow);
  zoom.x = std::clamp(zoom.x, 0, rgb.cols - kZoomWindow);
  zoom.y = std::clamp(zoom.y, 0, rgb.rows - kZoomWindow);
  cv::Mat bottom;
  cv::resize(tinted(zoom), bottom, cv::Size(), kZoom, kZoom, cv::INTER_NEAREST);
  cv::Mat panel;
  cv::vconcat(top, bottom, panel);
  cv::rectangle(panel, cv::Rect(0, kHeight, panel.cols, panel.rows - kHeight),
                cv::Scalar(255, 255, 255), 1);
  cv::putText(panel, label, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return panel;
}

// ---- output ----

struct SceneResult {
  DevScene scene;
  std::vector<MaskStats> seg_stats, paper_stats;
  std::vector<double> seg_thresholds, paper_thresholds, noise_sigma;
  std::vector<CameraRun> runs;  // true cameras, then own calibration
  std::string image;            // file name of its picture under --images, or empty
};

std::string Pct(double x, int digits = 2) { return F("%+.*f", digits, 100 * x); }

std::string VolCell(const Volume& v) {
  if (!v.ok) return "n/a (" + v.note + ")";
  return F("%.3f +- %.3f", v.v / 1000, v.se / 1000);
}

std::string Rel(const Volume& v, double ref) {
  if (!v.ok || ref <= 0) return "n/a";
  return Pct(v.v / ref - 1);
}

std::string ViewLabel(const DevView& v) { return v.cam.key + " " + v.cam.name; }

struct Options {
  std::string dev, calib, md_path, json_path, seg_dir, save_dir, image_dir;
  std::vector<std::string> only;  // --scene
  uint64_t points = 1u << 22;
  uint64_t seed = 20261214;
  bool board_spec = false;
};

Options ParseArgs(int argc, char** argv) {
  Options opt;
  tool::Options cli(
      "mcv-dev-report",
      {"--dev DATA_DIR [--calib RIG.yml] [--points N] [--seed S] [--scene ID]... [--md FILE]\n"
       "                      [--json FILE] [--segmented-masks DIR] [--save-masks DIR] [--images "
       "DIR]",
       "--dev DATA_DIR --board-spec"},
      "The accuracy report on the development renders with per-view diagnostics: every scene's "
      "views segmented\n(lib's Segmenter with the empty-belt references, and the paper's "
      "pipeline), compared with the true masks\n(IoU, boundary distance, area error), and "
      "measured with the true masks, the segmented masks and each\nview swapped in alone, with "
      "the true cameras and, given --calib, the project's own calibration.",
      "Reads DATA_DIR/ground_truth.json, its images and masks, DATA_DIR/gt_cameras.yml and "
      "the --calib rig.\nWrites the Markdown body (--md, else stdout), the figures as JSON "
      "(--json), masks and images\nwhere asked; scripts/dev-report.sh runs it for "
      "docs/ACCURACY-DEV.md. --board-spec prints the\ncalibration board of the data, "
      "\"COLSxROWS SQUARE_MM\", and nothing else.\nExit status: 0 on success, 1 when the data "
      "cannot be read or measured, 2 on a usage error or\na --scene that is not in the data.");
  auto whole = [](uint64_t* out, uint64_t min) {
    return
        [out, min](const std::string& o, const std::string& v) { *out = tool::Count(o, v, min); };
  };
  cli.Text("dev", 0, "DATA_DIR", "The development renders (required)", &opt.dev)
      .Text("calib", 0, "RIG.yml",
            "Also measure with this calibration (mcv-calibrate --rig's rig.yml)", &opt.calib)
      .Value("points", 0, "N", "Points per volume estimate, at least 1024 (default 4194304)",
             whole(&opt.points, 1024))
      .Value("seed", 0, "S", "Seed of the estimator's points (default 20261214)",
             whole(&opt.seed, 0))
      .Texts("scene", 0, "ID", "Only this scene of ground_truth.json (may repeat; default all)",
             &opt.only)
      .Text("md", 0, "FILE", "Write the Markdown body to FILE instead of stdout", &opt.md_path)
      .Text("json", 0, "FILE", "Write every figure as JSON to FILE", &opt.json_path)
      .Text("segmented-masks", 0, "DIR",
            "Read the segmented masks from DIR/<scene>/<true mask's name> instead of segmenting",
            &opt.seg_dir)
      .Text("save-masks", 0, "DIR", "Write the segmented masks in that layout", &opt.save_dir)
      .Text("images", 0, "DIR", "Write DIR/dev-<scene>.png: each view's mask differences",
            &opt.image_dir)
      .Flag("board-spec", 0, "Print the data's chessboard, \"COLSxROWS SQUARE_MM\", and exit",
            &opt.board_spec);
  cli.ParseOptions(argc, argv);
  if (opt.dev.empty()) throw UsageError("--dev DATA_DIR is required");
  return opt;
}

// --board-spec: the chessboard of the data's calibration images, "COLSxROWS SQUARE_MM".
int PrintBoardSpec(const Options& opt) {
  const devdata::DevBoard board = devdata::LoadBoard(opt.dev);
  std::printf("%dx%d %g\n", board.cols, board.rows, board.square_mm);
  return 0;
}

// One scene: its views segmented (or read from --segmented-masks), compared
// with the true masks, and measured with the true cameras and with `own`.
SceneResult EvaluateScene(const DevScene& scene, const Options& opt, const std::vector<Camera>& own,
                          const SegmentParams& element_params, const EstimatorParams& est) {
  std::fprintf(stderr, "mcv-dev-report: %s (%zu views)\n", scene.id.c_str(), scene.views.size());
  SceneResult r;
  r.scene = scene;
  std::vector<cv::Mat> truth, seg, paper, soft;
  std::vector<Camera> true_cams, own_cams;
  std::vector<cv::Mat> panels;
  for (const DevView& v : scene.views) {
    true_cams.push_back(v.cam.camera);
    truth.push_back(ReadMask(v.mask, v.cam.camera));
    const cv::Mat rgb = ReadImage(v.image, cv::IMREAD_COLOR);
    if (rgb.cols != v.cam.camera.width || rgb.rows != v.cam.camera.height)
      throw std::runtime_error(v.image + F(": image is %dx%d, the camera's are %dx%d", rgb.cols,
                                           rgb.rows, v.cam.camera.width, v.cam.camera.height));
    if (!opt.seg_dir.empty()) {
      seg.push_back(ReadMask(
          opt.seg_dir + "/" + scene.id + "/" + fs::path(v.mask).filename().string(), v.cam.camera));
      r.seg_thresholds.push_back(-1);
      r.noise_sigma.push_back(-1);
    } else {
      Segmenter segmenter(element_params);
      segmenter.SetBackground(ReadImage(v.background, cv::IMREAD_COLOR));
      const SegmentResult s = segmenter.Segment(ImageView::FromMat(rgb));
      seg.push_back(s.mask >= 128);
      SegmentParams soft_params = element_params;  // silhouettesegment soft-edges=true
      soft_params.soft_edges = true;
      segmenter.set_params(soft_params);
      soft.push_back(segmenter.Segment(ImageView::FromMat(rgb))
                         .mask);  // the hard mask (0/255; of a soft mask, its pixels >= 128)
      r.seg_thresholds.push_back(s.threshold);
      r.noise_sigma.push_back(s.noise_sigma);
    }
    Segmenter paper_segmenter(element_params);  // no reference: the paper's grey pipeline
    const SegmentResult ps = paper_segmenter.Segment(ImageView::FromMat(rgb));
    paper.push_back(ps.mask >= 128);
    r.paper_thresholds.push_back(ps.threshold);
    r.seg_stats.push_back(CompareMasks(seg.back(), truth.back()));
    r.paper_stats.push_back(CompareMasks(paper.back(), truth.back()));
    if (!own.empty()) {
      if (v.cam.index < 0 || v.cam.index >= static_cast<int>(own.size()))
        throw std::runtime_error(opt.calib + ": no camera_" + std::to_string(v.cam.index) +
                                 " for " + v.image);
      own_cams.push_back(own[v.cam.index]);
    }
    if (!opt.image_dir.empty())
      panels.push_back(ViewPanel(
          rgb, seg.back(), truth.back(),
          F("%s %s IoU %.4f", v.cam.key.c_str(), v.cam.name.c_str(), r.seg_stats.back().iou)));
    if (!opt.save_dir.empty()) {
      const fs::path d = fs::path(opt.save_dir) / scene.id;
      fs::create_directories(d);
      const std::string out = (d / fs::path(v.mask).filename()).string();
      if (!cv::imwrite(out, seg.back())) throw std::runtime_error(out + ": cannot be written");
    }
  }
  if (!opt.image_dir.empty()) {
    fs::create_directories(opt.image_dir);
    cv::Mat tiled;
    cv::hconcat(panels, tiled);
    const std::string out = (fs::path(opt.image_dir) / ("dev-" + scene.id + ".png")).string();
    if (!cv::imwrite(out, tiled)) throw std::runtime_error(out + ": cannot be written");
    r.image = "dev-" + scene.id + ".png";
  }
  r.runs.push_back(RunCameras("true cameras", true_cams, truth, seg, paper, soft, est));
  if (!own_cams.empty())
    r.runs.push_back(RunCameras("own calibration", own_cams, truth, seg, paper, soft, est));
  return r;
}

// --json: the numbers, for tests and scripts.
void WriteJson(const Options& opt, const std::vector<SceneResult>& results) {
  cv::FileStorage js(opt.json_path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
  if (!js.isOpened()) throw std::runtime_error(opt.json_path + ": cannot be written");
  js << "points" << static_cast<double>(opt.points) << "seed" << static_cast<double>(opt.seed);
  js << "scenes"
     << "[";
  for (const SceneResult& r : results) {
    js << "{"
       << "id" << r.scene.id << "exact_mm3" << r.scene.exact_mm3 << "hull_mm3" << r.scene.hull_mm3;
    js << "views"
       << "[";
    for (size_t i = 0; i < r.scene.views.size(); ++i) {
      const MaskStats& s = r.seg_stats[i];
      const MaskStats& p = r.paper_stats[i];
      js << "{"
         << "camera" << r.scene.views[i].cam.key << "name" << r.scene.views[i].cam.name
         << "area_true" << s.area_true << "area_seg" << s.area_seg << "iou" << s.iou << "area_error"
         << s.area_error << "edge_offset_px" << s.edge_offset << "edge_error_px" << s.edge_error
         << "boundary_mean_px" << s.boundary_mean << "boundary_p95_px" << s.boundary_p95
         << "boundary_max_px" << s.boundary_max << "paper_area" << p.area_seg << "paper_iou"
         << p.iou << "}";
    }
    js << "]";
    js << "cameras"
       << "[";
    for (const CameraRun& run : r.runs) {
      auto put = [&](const char* key, const Volume& v) {
        js << key << "{"
           << "ok" << static_cast<int>(v.ok) << "volume_mm3" << v.v << "stderr_mm3" << v.se
           << "points" << static_cast<double>(v.points) << "hit_fraction" << v.hit_fraction
           << "note" << v.note << "}";
      };
      js << "{"
         << "label" << run.label;
      put("true_masks", run.truth);
      put("segmented", run.seg);
      put("paper", run.paper);
      put("element", run.element);
      put("soft", run.soft);
      js << "swap"
         << "[";
      for (size_t i = 0; i < run.swap.size(); ++i)
        js << "{"
           << "ok" << static_cast<int>(run.swap[i].ok) << "volume_mm3" << run.swap[i].v
           << "stderr_mm3" << run.swap[i].se << "delta_mm3" << run.swap_delta[i].v
           << "delta_stderr_mm3" << run.swap_delta[i].se << "}";
      js << "]";
      js << "grow"
         << "[";
      for (const Volume& v : run.grow)
        js << "{"
           << "ok" << static_cast<int>(v.ok) << "volume_mm3" << v.v << "stderr_mm3" << v.se << "}";
      js << "]"
         << "}";
    }
    js << "]"
       << "}";
  }
  js << "]";
}

// The report's Markdown (docs/ACCURACY-DEV.md).
std::string Markdown(const Options& opt, const std::vector<SceneResult>& results,
                     const std::vector<std::string>& skipped, const std::vector<Camera>& own,
                     const SegmentParams& element_params) {
  std::ostringstream md;
  auto P = [&](const std::string& s) { md << s << "\n"; };
  const double rel_se_hint = [&] {
    double worst = 0;
    for (const SceneResult& r : results)
      for (const CameraRun& run : r.runs)
        for (const Volume* v : {&run.truth, &run.seg})
          if (v->ok && v->v > 0) worst = std::max(worst, v->se / v->v);
    return worst;
  }();
  P("## Setting");
  P("");
  P(F("- Scenes: every entry of `ground_truth.json` with images and masks (%zu here); cameras "
      "matched to "
      "images by the `camN` in the image name.",
      results.size()));
  if (!skipped.empty()) {
    std::string list;
    for (const std::string& s : skipped) list += (list.empty() ? "" : "; ") + s;
    P("- Not evaluated: " + list + ".");
  }
  P(opt.seg_dir.empty()
        ? F("- Segmentation: lib's `Segmenter` on the BGR frames with the scene camera's "
            "empty-belt image as "
            "reference, at silhouettesegment's defaults (method iterative, blur %d, open %d, close "
            "%d, "
            "noise-factor %g, keep-largest %s, fill-holes %s): what `silhouettesegment "
            "background=...` does.",
            element_params.blur, element_params.open, element_params.close,
            element_params.noise_factor, element_params.keep_largest ? "true" : "false",
            element_params.fill_holes ? "true" : "false")
        : "- Segmentation: masks read from `" + opt.seg_dir + "` (`--segmented-masks`).");
  P(F("- Soft edges (comparison): the same segmentation with `soft-edges=true`, each mask read "
      "through "
      "`SubpixelView` (bilinear coverage at the projected point, inside from one half) on a %dx "
      "finer grid, in "
      "its own tight box. The dense hull of ground_truth.json is carved from pixel-centre masks, "
      "so it is the "
      "reference of the hard masks; a sub-pixel outline aims at the object's own cones instead.",
      kSubpixelFactor));
  P("- Paper's pipeline (comparison): the same `Segmenter` without a reference: grey, Gaussian, "
    "isodata "
    "threshold, opening then closing.");
  P("- Per view: IoU with the true mask; boundary distance = distance (px, Euclidean) from each "
    "boundary "
    "pixel (a mask pixel with a 4-neighbour outside) of one mask to the nearest boundary pixel of "
    "the other, "
    "both ways, pooled: mean and 95th percentile; signed area error (segmented - true) / true, and "
    "the same as a mean edge offset: the area difference "
    "divided by the true outline's length (px, + = outwards); edge error: the pixels where the "
    "masks differ divided "
    "by that length (px), the mean absolute displacement of the outline below the pixel grid's 1 "
    "px steps.");
  P(F("- Volumes: `EstimateVolume`, Sobol' points with Owen scrambling, 8 randomizations, %llu "
      "points, seed "
      "%llu. The true, segmented and swapped sets of one scene and one camera set share one box "
      "(the union of "
      "their tight boxes) and the same points, so their differences come only from the pixels "
      "where the masks "
      "differ. Largest relative standard error of any volume below: %.4f %%; a difference between "
      "two volumes "
      "has at most the sum of their SEs.",
      static_cast<unsigned long long>(opt.points), static_cast<unsigned long long>(opt.seed),
      100 * rel_se_hint));
  P("- \"swap\": the true set with that one view's segmented mask: the volume error that view's "
    "segmentation causes on its own, estimated directly as the volume it gains minus the volume it "
    "loses "
    "(each region counted on its own in the same box, +- the sum of their SEs). \"1 px growth\": "
    "the true set with that view's true mask grown by one "
    "pixel (4-neighbour dilation, an edge offset of about 0.9 px): the volume's sensitivity to "
    "that view's "
    "boundary, to read an edge offset as a volume error.");
  P("- References: `visual_hull.volume_mm3` of ground_truth.json (dense carving of the true masks "
    "with the "
    "true cameras) and the exact volume of the object.");
  P(own.empty() ? "- Own calibration: not run (no `--calib`)."
                : "- Own calibration: `" + fs::path(opt.calib).filename().string() +
                      "` from `mcv-calibrate --rig` on the data's `calib/` folder.");
  P("");

  // Summary.
  P("## Summary");
  P("");
  P("Volume error of the segmented masks (the product's measurement before adjustment), and of the "
    "true masks "
    "(the floor of five-view silhouettes):");
  P("");
  P("| scene | exact (cm^3) | hull (cm^3) | cameras | true masks vs hull (%) | segmented (cm^3) | "
    "vs hull (%) | "
    "vs exact (%) | paper's pipeline vs hull (%) |");
  P("| --- | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: |");
  std::vector<double> sum_abs(2, 0), sum_abs_exact(2, 0);
  std::vector<int> count(2, 0);
  for (const SceneResult& r : results) {
    for (size_t k = 0; k < r.runs.size(); ++k) {
      const CameraRun& run = r.runs[k];
      const double hull = r.scene.hull_mm3;
      P("| " + r.scene.id + " | " + F("%.3f", r.scene.exact_mm3 / 1000) + " | " +
        (hull > 0 ? F("%.3f", hull / 1000) : "n/a") + " | " + run.label + " | " +
        Rel(run.truth, hull) + " | " + (run.seg.ok ? F("%.3f", run.seg.v / 1000) : "n/a") + " | " +
        Rel(run.seg, hull) + " | " + Rel(run.seg, r.scene.exact_mm3) + " | " +
        Rel(run.paper, hull) + " |");
      if (run.seg.ok && hull > 0) {
        sum_abs[k] += std::fabs(run.seg.v / hull - 1);
        sum_abs_exact[k] += std::fabs(run.seg.v / r.scene.exact_mm3 - 1);
        ++count[k];
      }
    }
  }
  P("");
  for (size_t k = 0; k < 2; ++k) {
    if (count[k] == 0) continue;
    P(F("- Mean absolute error of the segmented masks against the dense hull, %s: **%.2f %%** over "
        "%d scenes "
        "(issue #4: at most 2 %%, goal 0.5 %%); against the exact volume %.2f %%.",
        k == 0 ? "true cameras" : "own calibration", 100 * sum_abs[k] / count[k], count[k],
        100 * sum_abs_exact[k] / count[k]));
  }
  P("");

  for (const SceneResult& r : results) {
    const DevScene& s = r.scene;
    P("## " + s.id + (s.object.empty() ? "" : " (" + s.object + ")"));
    P("");
    P(F("Exact volume %.3f cm^3; dense hull %s.", s.exact_mm3 / 1000,
        s.hull_mm3 > 0 ? F("%.3f cm^3 (%s %% over exact)", s.hull_mm3 / 1000,
                           Pct(s.hull_mm3 / s.exact_mm3 - 1).c_str())
                             .c_str()
                       : "not given"));
    P("");
    if (!r.image.empty()) {
      P("![" + s.id + ": segmented-only pixels red, true-only blue](images/" + r.image + ")");
      P("");
      P("Segmented-only pixels red, true-only pixels blue; below each view, a 4x zoom of the 60 x "
        "60 px window "
        "where the two masks differ most.");
      P("");
    }
    P("Per view (segmented masks; the volume columns: swap that view's segmented mask alone into "
      "the true "
      "set, change against the true set):");
    P("");
    std::string head =
        "| view | true px | segmented px | area error (%) | edge offset (px) | edge error (px) | "
        "IoU | "
        "boundary mean (px) | boundary p95 (px) | threshold |";
    std::string rule = "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |";
    for (const CameraRun& run : r.runs) {
      head += " swap, " + run.label + " (%) |";
      rule += " ---: |";
    }
    head += " 1 px growth, " + r.runs.front().label + " (%) |";
    rule += " ---: |";
    P(head);
    P(rule);
    for (size_t i = 0; i < s.views.size(); ++i) {
      const MaskStats& m = r.seg_stats[i];
      std::string row = "| " + ViewLabel(s.views[i]) + F(" | %d | %d | ", m.area_true, m.area_seg) +
                        Pct(m.area_error) +
                        F(" | %+.3f | %.3f | %.4f | ", m.edge_offset, m.edge_error, m.iou) +
                        (m.boundary_mean >= 0 ? F("%.3f | %.2f", m.boundary_mean, m.boundary_p95)
                                              : "n/a | n/a") +
                        " | " + (r.seg_thresholds[i] >= 0 ? F("%.1f", r.seg_thresholds[i]) : "-") +
                        " |";
      for (const CameraRun& run : r.runs)
        row += " " +
               (run.swap_delta[i].ok && run.truth.ok
                    ? Pct(run.swap_delta[i].v / run.truth.v, 3) + " +- " +
                          F("%.3f", 100 * run.swap_delta[i].se / run.truth.v)
                    : "n/a") +
               " |";
      const CameraRun& first = r.runs.front();
      row += " " +
             (first.grow[i].ok && first.truth.ok ? Pct(first.grow[i].v / first.truth.v - 1, 3)
                                                 : "n/a") +
             " |";
      P(row);
    }
    // Sum of the swaps against the whole effect.
    for (const CameraRun& run : r.runs) {
      if (!run.truth.ok || !run.seg.ok) continue;
      double sum = 0;
      bool all = true;
      for (const Volume& v : run.swap_delta) {
        all = all && v.ok;
        sum += v.v / run.truth.v;
      }
      if (all)
        P(F("\n%s: the single-view effects add up to %s %%; all segmented masks together give %s "
            "%% "
            "against the true masks.",
            run.label.c_str(), Pct(sum, 3).c_str(), Pct(run.seg.v / run.truth.v - 1, 3).c_str()));
    }
    P("");
    P("Volumes:");
    P("");
    P("| masks | cameras | volume (cm^3) +- SE | vs hull (%) | vs exact (%) | hit fraction |");
    P("| --- | --- | ---: | ---: | ---: | ---: |");
    for (const CameraRun& run : r.runs) {
      const std::pair<const char*, const Volume*> rows[] = {
          {"true", &run.truth},
          {"segmented", &run.seg},
          {"segmented, `Measure` at mcvolume's defaults (100,000 points)", &run.element},
          {"segmented with soft-edges=true, sub-pixel test (`SubpixelView` x4)", &run.soft},
          {"paper's pipeline", &run.paper}};
      for (const auto& [name, v] : rows)
        P(std::string("| ") + name + " | " + run.label + " | " + VolCell(*v) + " | " +
          Rel(*v, s.hull_mm3) + " | " + Rel(*v, s.exact_mm3) + " | " +
          (v->ok ? F("%.3f", v->hit_fraction) : "n/a") + " |");
    }
    P("");
    P("Paper's pipeline per view:");
    P("");
    P("| view | threshold (grey) | pixels | area error (%) | IoU | boundary mean (px) | boundary "
      "p95 (px) |");
    P("| --- | ---: | ---: | ---: | ---: | ---: | ---: |");
    for (size_t i = 0; i < s.views.size(); ++i) {
      const MaskStats& m = r.paper_stats[i];
      P("| " + ViewLabel(s.views[i]) + F(" | %.1f | %d | ", r.paper_thresholds[i], m.area_seg) +
        Pct(m.area_error) + F(" | %.4f | ", m.iou) +
        (m.boundary_mean >= 0 ? F("%.2f | %.2f", m.boundary_mean, m.boundary_p95) : "n/a | n/a") +
        " |");
    }
    P("");
  }

  if (!own.empty() && !results.empty()) {
    P("## Own calibration against the true cameras");
    P("");
    P("| camera | focal length (%) | principal point (px) | centre (mm) | rotation (deg) | RMS "
      "(px) |");
    P("| --- | ---: | ---: | ---: | ---: | ---: |");
    for (const DevView& v : results.front().scene.views) {
      const Camera& t = v.cam.camera;
      const Camera& o = own[v.cam.index];
      const double df = std::max(std::fabs(o.K(0, 0) / t.K(0, 0) - 1),
                                 std::fabs(o.K(1, 1) / t.K(1, 1) - 1));
      const double dc = std::hypot(o.K(0, 2) - t.K(0, 2), o.K(1, 2) - t.K(1, 2));
      P("| " + v.cam.key + " " + v.cam.name +
        F(" | %.3f | %.2f | %.2f | %.3f | %.3f |", 100 * df, dc, cv::norm(o.Centre() - t.Centre()),
          RotationAngleDeg(o.R, t.R), o.rms_reprojection_error));
    }
    P("");
  }
  return md.str();
}

int Run(const Options& opt) {
  if (opt.board_spec) return PrintBoardSpec(opt);

  std::vector<std::string> skipped;
  const std::vector<DevScene> scenes = LoadScenes(opt.dev, opt.only, &skipped);
  for (const std::string& s : skipped)
    std::fprintf(stderr, "mcv-dev-report: skipped %s\n", s.c_str());
  std::vector<Camera> own;
  if (!opt.calib.empty()) own = LoadRig(opt.calib);

  // silhouettesegment's defaults are SegmentParams' defaults (the element
  // copies every property into SegmentParams; tests/report checks the two
  // agree). With a reference: the element's background= property.
  const SegmentParams element_params;
  EstimatorParams est;  // Sobol' (Owen-scrambled), 8 randomizations: the element's default sampler
  est.points = opt.points;
  est.seed = opt.seed;

  std::vector<SceneResult> results;
  for (const DevScene& scene : scenes)
    results.push_back(EvaluateScene(scene, opt, own, element_params, est));
  if (!opt.json_path.empty()) WriteJson(opt, results);
  const std::string md = Markdown(opt, results, skipped, own, element_params);
  if (opt.md_path.empty()) {
    std::cout << md;
  } else {
    std::ofstream out(opt.md_path);
    out << md;
    if (!out) throw std::runtime_error(opt.md_path + ": cannot be written");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tool::Main("mcv-dev-report", argc, argv, ParseArgs, Run); }
