// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-perturb-eval: what sensor conditions do to the volume through the
// real segmentation (docs/SEGMENTATION.md, "Noise, exposure and
// compression"). The dev scenes' frames (not their empty-belt references)
// get Gaussian noise, a gain, an offset or JPEG compression (fixed seed),
// are segmented by lib/segment against the reference as
// `silhouettesegment background=...` does, and measured with the same box
// and points as the clean frames, so each change is a paired comparison.
//
//   mcv-perturb-eval --dev DATA_DIR [--scenes s01_ball_a,s04_egg_a]
//                    [--points 1048576] [--seed 1] [--noise-aware]
//                    [--blur K] [--noise-factor F] [--dump DIR]
//                    [--perturb "noise 4,gain 0.92,jpeg 75,..."]
//
// Prints a markdown table: per scene and perturbation the volume, its
// change against the clean frames (paired, with its standard error), and
// the outline's signed shift against the exact masks (px, per view).
// --dump DIR writes each perturbed frame (SCENE_PERTURBATION_rgb_camN.png)
// and its mask (SCENE_PERTURBATION_camN.png) there.
#include "core/estimator.h"
#include "devdata.h"
#include "perturb.h"
#include "tool.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace mcv;
using devdata::Perturbation;

namespace {

struct Options {
  std::string dev;
  std::vector<std::string> scenes{"s01_ball_a", "s04_egg_a"};
  uint64_t points = 1u << 20;
  uint64_t seed = 1;
  bool noise_aware = false;
  int blur = -1;             // -1: the default
  double noise_factor = -1;  // -1: the default
  std::string dump;          // folder for the masks, or ""
  bool verbose = false;
  std::vector<Perturbation> perturbations;
};

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) {
    const size_t a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    if (a != std::string::npos) out.push_back(item.substr(a, b - a + 1));
  }
  return out;
}

Perturbation ParsePerturbation(const std::string& text) {
  Perturbation p;
  for (const std::string& part : Split(text, '+')) {
    std::istringstream in(part);
    std::string kind;
    double value = 0;
    in >> kind;
    if (kind == "clean") continue;
    if (!(in >> value)) throw tool::UsageError("--perturb: '" + part + "' has no number");
    if (kind == "noise" && value >= 0) p.noise_sigma = value;
    else if (kind == "gain" && value > 0) p.gain = value;
    else if (kind == "offset") p.offset = value;
    else if (kind == "jpeg" && value >= 1 && value <= 100) p.jpeg_quality = static_cast<int>(value);
    else
      throw tool::UsageError("--perturb: '" + part +
                             "' is not noise S>=0, gain G>0, offset O or jpeg 1-100");
  }
  return p;
}

std::vector<Perturbation> DefaultSet() {
  std::vector<Perturbation> out;
  for (const char* s :
       {"noise 2", "noise 4", "noise 6", "gain 0.90", "gain 0.92", "gain 0.95", "gain 1.05",
        "gain 1.08", "gain 1.10", "offset -8", "offset 8", "jpeg 60", "jpeg 75", "jpeg 90"})
    out.push_back(ParsePerturbation(s));
  return out;
}

Options Parse(int argc, char** argv) {
  Options o;
  tool::Options cli(
      "mcv-perturb-eval",
      {"--dev DIR [--scenes ID,...] [--points N] [--seed S] [--noise-aware] [--blur K]\n"
       "                        [--noise-factor F] [--perturb LIST] [--dump DIR] [--verbose]"},
      "What sensor noise, exposure drift and JPEG compression do to the volume through the\n"
      "real segmentation: the dev scenes' frames (not their references) are perturbed, segmented\n"
      "against the references as silhouettesegment background=... does, and measured on the same\n"
      "box and points as the clean frames (a paired comparison).",
      "Reads DIR/ground_truth.json, DIR/gt_cameras.yml and the scenes' images, masks and empty\n"
      "belts. LIST is comma-separated, of clean, noise S, gain G, offset O, jpeg Q, joined by '+'\n"
      "to combine ('gain 1.05+noise 4'); without it: noise 2, 4, 6, gain 0.90-1.10, offset +-8,\n"
      "jpeg 60, 75, 90. Prints a Markdown table on stdout: per scene and perturbation the volume,\n"
      "its change against the clean frames (%, with its standard error) and each view's signed\n"
      "outline shift against the exact masks (px, positive outwards).\n"
      "Exit status: 0 on success, 1 when the data cannot be read, 2 on a usage error.");
  std::string scenes;
  std::vector<std::string> perturb;
  cli.Text("dev", 0, "DIR", "The development data (default: $MCV_DEV_DATA)", &o.dev)
      .Text("scenes", 0, "ID,...", "The scenes (default s01_ball_a,s04_egg_a)", &scenes)
      .Value(
          "points", 0, "N", "Points of each volume estimate (default 1048576)",
          [&](const std::string& n, const std::string& v) { o.points = tool::Count(n, v, 1024); })
      .Value("seed", 0, "S", "Seed of the noise (default 1)",
             [&](const std::string& n, const std::string& v) { o.seed = tool::Count(n, v); })
      .Flag("noise-aware", 0, "Segment with noise-aware=true", &o.noise_aware)
      .Value("blur", 0, "K", "Segment with blur=K",
             [&](const std::string& n, const std::string& v) {
               o.blur = static_cast<int>(tool::Count(n, v));
               if (o.blur > 101) throw tool::UsageError(n + " " + v + ": above 101");
             })
      .Value("noise-factor", 0, "F", "Segment with noise-factor=F",
             [&](const std::string& n, const std::string& v) {
               o.noise_factor = tool::Number(n, v);
               if (o.noise_factor < 1 || o.noise_factor > 100)
                 throw tool::UsageError(n + " " + v + ": not in 1-100");
             })
      .Texts("perturb", 0, "LIST", "The perturbations (see below)", &perturb)
      .Text("dump", 0, "DIR", "Write each perturbed frame and its mask into DIR", &o.dump)
      .Flag("verbose", 0, "Print each view's noise, levels and gain on stderr", &o.verbose);
  cli.ParseOptions(argc, argv);
  if (!scenes.empty()) o.scenes = Split(scenes, ',');
  for (const std::string& list : perturb)
    for (const std::string& p : Split(list, ',')) o.perturbations.push_back(ParsePerturbation(p));
  if (o.dev.empty()) o.dev = devdata::DirFromEnv();
  if (o.dev.empty()) throw tool::UsageError("--dev (or MCV_DEV_DATA) is required");
  if (o.perturbations.empty()) o.perturbations = DefaultSet();
  return o;
}

int Run(const Options& o) {
  SegmentParams params;
  params.noise_aware = o.noise_aware;
  if (o.blur >= 0) params.blur = o.blur;
  if (o.noise_factor > 0) params.noise_factor = o.noise_factor;
  EstimatorParams est;
  est.points = o.points;
  est.seed = 4;
  EstimatorParams paired = est;
  paired.points = o.points / 4;
  paired.sampler = SamplerKind::kRandom;
  std::printf("| scene | frames | volume mm^3 | change %% (SE) | outline shift px, per view |\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  for (const std::string& id : o.scenes) {
    const devdata::SceneViews scene = devdata::LoadSceneViews(o.dev, id);
    const Box box = devdata::StudyBox(scene);
    Perturbation clean;
    const devdata::PerturbedResult base = devdata::SegmentAndMeasure(scene, clean, params, box,
                                                                     est);
    std::vector<View> base_views;
    for (size_t i = 0; i < base.masks.size(); ++i)
      base_views.push_back({scene.cameras[i], base.masks[i] >= 128});
    auto row = [&](const Perturbation& p, const devdata::PerturbedResult& r, double change,
                   double se) {
      for (size_t i = 0; i < r.masks.size() && !o.dump.empty(); ++i) {
        std::string name = p.Name();
        for (char& ch : name)
          if (ch == ' ' || ch == '+') ch = '_';
        const std::string file = tool::Format("%s/%s_%s_cam%zu.png", o.dump.c_str(), id.c_str(),
                                              name.c_str(), i);
        if (!cv::imwrite(file, r.masks[i])) throw std::runtime_error("cannot write " + file);
        const std::string frame = tool::Format("%s/%s_%s_rgb_cam%zu.png", o.dump.c_str(),
                                               id.c_str(), name.c_str(), i);
        if (!cv::imwrite(frame, r.frames[i])) throw std::runtime_error("cannot write " + frame);
      }
      std::string shifts;
      for (double s : r.shift_px) shifts += tool::Format("%s%+.3f", shifts.empty() ? "" : " ", s);
      std::printf("| %s | %s | %.1f | %+.3f (%.3f) | %s |\n", id.c_str(), p.Name().c_str(),
                  r.volume_mm3, change, se, shifts.c_str());
      if (o.verbose)
        for (const SegmentResult& s : r.segment)
          std::fprintf(stderr, "  noise %.3f weak %.2f strong %.2f gain %.4f area %d\n",
                       s.noise_sigma, s.weak_threshold, s.threshold, s.belt_gain, s.area);
      std::fflush(stdout);
    };
    if (o.noise_aware || o.blur >= 0 || o.noise_factor > 0) {
      // Today's clean result (default properties) against this one's.
      const devdata::PerturbedResult today = devdata::SegmentAndMeasure(scene, clean,
                                                                        SegmentParams(), box, est);
      std::printf("| %s | clean, default properties | %.1f | %+.3f | |\n", id.c_str(),
                  today.volume_mm3, 100 * (base.volume_mm3 / today.volume_mm3 - 1));
    }
    row(clean, base, 0, 0);
    for (Perturbation p : o.perturbations) {
      if (p.Clean()) continue;
      p.seed = o.seed;
      const devdata::PerturbedResult r = devdata::SegmentAndMeasure(scene, p, params, box, est);
      std::vector<View> views;
      for (size_t i = 0; i < r.masks.size(); ++i)
        views.push_back({scene.cameras[i], r.masks[i] >= 128});
      const devdata::PairedDifference d = devdata::PairedVolumeDifference(views, base_views, box,
                                                                          paired);
      row(p, r, 100 * (r.volume_mm3 / base.volume_mm3 - 1), 100 * d.stderr_mm3 / base.volume_mm3);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return tool::Main("mcv-perturb-eval", argc, argv, Parse, Run); }
