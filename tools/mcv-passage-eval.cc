// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// mcv-passage-eval: the passage hull (core/passage.h) against the exact
// volume, object by object, on moving-belt sequences:
//   --dev DIR       the development sequence DIR/seq/d1_ball_egg_egg (JPEG
//                   640x480) through the real segmentation (Segmenter with
//                   each camera's empty-belt image, the element's defaults),
//                   or its exact label masks with --masks exact;
//   --render        renders of our own: shapes moving on the belt past the
//                   default rig at 640x480 and 1280x720, exact masks (pixel
//                   centres) or, with --masks segmented, realistic frames
//                   (dark belt, soft shadows, noise) through the same
//                   segmentation.
// Each object is separated (SeparateObjects), measured per set (Measure,
// tight box, Sobol'), followed by the ObjectTracker with combine=passage,
// and printed as one row: exact volume, the sets' median, the passage
// volume, their errors, sets and views used, the alignment residual, and
// the true alignment error where the truth is known.
#include "core/measure.h"
#include "core/objects.h"
#include "core/passage.h"
#include "core/tracker.h"
#include "render/renderer.h"
#include "render/shapes.h"
#include "segment/segmentation.h"
#include "devdata.h"
#include "tool.h"
#include "scaled_rig.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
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

struct Options {
  std::string dev;
  bool render = false;
  bool exact_masks = true;  // --masks exact|segmented
  bool soft_edges = true;   // segmented: silhouettesegment soft-edges
  std::string only;         // render: run only the cases whose name contains it
  PassageParams passage;
  uint64_t points = 100000;
  bool per_set = false;  // print each set's displacement error
  bool diag = false;     // dev: the segmentation's mean boundary offset per camera and object
  std::string widths = "both";  // render: --width 640|1280|both
};

// One sequence's truth: the object's position at each set (index = set),
// its exact volume and a name.
struct TruthObject {
  std::string name;
  // Ellipsoids (and balls): the solid {centre + R diag(axes) y : |y| <= 1}
  // at set 0's position offset, so the exact hull of any camera set can be
  // computed (a ray meets the solid when it passes within 1 of the origin
  // in y).
  bool analytic = false;
  cv::Vec3d axes, centre_offset;
  cv::Matx33d rotation = cv::Matx33d::eye();
  double volume_mm3 = 0;
  std::map<uint64_t, cv::Vec3d> position;  // set index -> object origin (world, mm)
};

struct Row {
  std::string sequence, object;
  double exact = 0, median = 0, passage = 0, passage_se = 0;
  int sets = 0, views = 0;
  double residual = -1, true_align = -1, max_align = -1;
  double seconds = 0;
  double analytic_hull = 0;  // renders of ellipsoids: the exact passage hull of the sets fused
  std::string note;
};

std::vector<Row> g_rows;

// CPU time of the calling thread (the machine may be shared: wall time is not the cost).
double ThreadSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Feeds one frame set's views through separation, per-set measurement and
// the tracker; returns the objects that left.
struct Runner {
  explicit Runner(const Options& o) : opt(o) {
    TrackerParams tp;
    tp.combine = CombineKind::kPassage;
    tp.passage = o.passage;
    tp.passage.estimator.points = o.points;
    tp.max_passage_views = o.passage.max_views;
    tracker = std::make_unique<ObjectTracker>(tp);
    mp.estimator.points = o.points;
    mp.soft_masks = false;
  }
  void Set(const std::vector<View>& views, uint64_t set, int64_t time_ns) {
    const std::vector<std::string> names = {"top", "east", "north", "west", "south"};
    std::vector<View> hard = views;  // the per-set measurement reads the hard mask (>= 128)
    for (View& v : hard) v.mask = v.mask >= 128;
    std::vector<ObjectViews> objects = SeparateObjects(hard, 0);
    std::vector<Observation> seen;
    for (ObjectViews& obj : objects) {
      Observation o;
      o.footprint_mm = obj.footprint_mm;
      o.record = MeasureObject(obj, names, mp);
      o.record.set_index = set;
      o.clear = obj.bounded && obj.clear_of_border && o.record.complete;
      {
        // The passage reads the soft masks where there are some: the
        // object's pixels of the soft mask inside its hard region's crop.
        ObjectViews soft = obj;
        for (size_t v = 0; v < soft.views.size(); ++v) {
          cv::Mat keep;
          cv::dilate(obj.views[v].mask, keep, cv::Mat(), cv::Point(-1, -1), 2);
          soft.views[v].mask = cv::Mat::zeros(views[v].mask.size(), CV_8UC1);
          views[v].mask.copyTo(soft.views[v].mask, keep);
        }
        o.passage = std::make_shared<PassageSet>(MakePassageSet(soft, set, time_ns, o.record));
      }
      seen.push_back(std::move(o));
    }
    const double t0 = ThreadSeconds();
    for (TrackedObject& t : tracker->UpdateObjects(seen)) done.push_back(std::move(t));
    seconds += ThreadSeconds() - t0;
  }
  void Finish() {
    const double t0 = ThreadSeconds();
    for (TrackedObject& t : tracker->FinishObjects()) done.push_back(std::move(t));
    seconds += ThreadSeconds() - t0;
  }
  const Options& opt;
  MeasureParams mp;
  std::unique_ptr<ObjectTracker> tracker;
  std::vector<TrackedObject> done;
  double seconds = 0;
};

std::vector<Camera> g_rig;  // the rig of the render being reported

// The exact visual hull of an ellipsoid seen by every camera of the rig at
// every fused set's position (Monte Carlo, 1M pseudo-random points in its box).
double AnalyticPassageHull(const TruthObject& tr, const PassageResult& p) {
  const cv::Matx33d A = tr.rotation * cv::Matx33d::diag(tr.axes);
  const cv::Matx33d Ainv = A.inv();
  std::vector<cv::Vec3d> eyes;  // camera centres in the unit-sphere frame of the object
  for (size_t k = 0; k < p.sets.size(); ++k) {
    const cv::Vec3d centre = tr.position.at(p.sets[k]) + tr.centre_offset;
    for (int v : p.set_views[k]) eyes.push_back(Ainv * (g_rig[v].Centre() - centre));
  }
  const double e = std::max({tr.axes[0], tr.axes[1], tr.axes[2]}) + 1;
  cv::RNG rng(12345);
  const int n = 1000000;
  int in = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Vec3d x(rng.uniform(-e, e), rng.uniform(-e, e), rng.uniform(-e, e));
    if (x[2] < -tr.centre_offset[2]) continue;  // below the belt
    const cv::Vec3d y = Ainv * x;
    bool inside = true;
    for (const cv::Vec3d& c : eyes) {
      const cv::Vec3d dir = y - c;
      const double s = std::max(0.0, -c.dot(dir) / dir.dot(dir));  // nearest point of the ray
      const cv::Vec3d q = c + s * dir;
      if (q.dot(q) > 1) {
        inside = false;
        break;
      }
    }
    in += inside;
  }
  return 8 * e * e * e * double(in) / n;
}

void Report(const std::string& sequence, const std::vector<TrackedObject>& done,
            const std::vector<TruthObject>& truth, double seconds, bool per_set) {
  for (size_t i = 0; i < done.size(); ++i) {
    const TrackedObject& t = done[i];
    Row r;
    r.sequence = sequence;
    r.seconds = seconds / done.size();
    const TruthObject* tr = i < truth.size() ? &truth[i] : nullptr;
    r.object = tr ? tr->name : "object " + std::to_string(t.record.object_id);
    r.exact = tr ? tr->volume_mm3 : 0;
    r.median = t.passage.set_volume_mm3;
    r.passage = t.record.estimate.volume_mm3;
    r.passage_se = t.record.estimate.stderr_mm3;
    r.sets = t.passage.sets_used;
    r.views = t.passage.views_used;
    r.residual = t.passage.alignment_residual_mm;
    r.note = t.record.note;
    if (tr && !t.passage.displacement_mm.empty() && tr->position.count(t.passage.reference_set)) {
      const cv::Vec3d ref = tr->position.at(t.passage.reference_set);
      double sq = 0, mx = 0;
      int n = 0;
      for (size_t k = 0; k < t.passage.sets.size(); ++k) {
        auto it = tr->position.find(t.passage.sets[k]);
        if (it == tr->position.end()) continue;
        const cv::Vec3d err = t.passage.displacement_mm[k] - (it->second - ref);
        if (per_set)
          std::fprintf(
              stderr,
              "  %s set %3llu: d = (%8.3f %7.3f %6.3f) error (%6.3f %6.3f %6.3f) misfit %.4f\n",
              r.object.c_str(), (unsigned long long)t.passage.sets[k],
              t.passage.displacement_mm[k][0], t.passage.displacement_mm[k][1],
              t.passage.displacement_mm[k][2], err[0], err[1], err[2],
              k < t.passage.set_misfit.size() ? t.passage.set_misfit[k] : -1.0);
        sq += err.dot(err);
        mx = std::max(mx, cv::norm(err));
        n++;
      }
      if (n) {
        r.true_align = std::sqrt(sq / n);
        r.max_align = mx;
      }
    }
    if (tr && tr->analytic && !t.passage.sets.empty())
      r.analytic_hull = AnalyticPassageHull(*tr, t.passage);
    g_rows.push_back(r);
    const double em = r.exact > 0 ? 100 * (r.median / r.exact - 1) : 0;
    const double ep = r.exact > 0 ? 100 * (r.passage / r.exact - 1) : 0;
    const std::string hull =
        r.analytic_hull > 0 ? std::to_string(100 * (r.analytic_hull / r.exact - 1)).substr(0, 5)
                            : "-";
    std::printf(
        "| %s | %s | %.2f | %.2f | %+.2f | %s | %.2f ± %.2f | %+.2f | %d | %d | %.3f | %s | %.0f "
        "|%s%s\n",
        r.sequence.c_str(), r.object.c_str(), r.exact / 1e3, r.median / 1e3, em, hull.c_str(),
        r.passage / 1e3, r.passage_se / 1e3, ep, r.sets, r.views, r.residual,
        r.true_align >= 0 ? (std::to_string(r.true_align).substr(0, 5) + " / " +
                             std::to_string(r.max_align).substr(0, 5))
                                .c_str()
                          : "-",
        1e3 * r.seconds, r.note.empty() ? "" : " ", r.note.c_str());
    std::fflush(stdout);
  }
}

// ---- the development sequence ----

cv::Mat Read(const std::string& path, int flags) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error(path + ": cannot be read");
  return m;
}

void RunDev(const Options& opt) {
  const std::string dir = opt.dev;
  const std::vector<devdata::DevCamera> cams = devdata::LoadNamedCameras(dir +
                                                                         "/gt_cameras_seq.yml");
  if (cams.size() < 5)
    throw std::runtime_error(dir + "/gt_cameras_seq.yml: no camera cam" +
                             std::to_string(cams.size()));
  std::vector<std::string> names;  // "cam0_top": how the frames are filed
  std::vector<Camera> rig;
  std::vector<Segmenter> seg;
  for (int i = 0; i < 5; ++i) {
    names.push_back(cams[i].FileName());
    rig.push_back(cams[i].camera);
    SegmentParams sp;
    sp.soft_edges = opt.soft_edges;
    seg.emplace_back(sp);
    seg.back().SetBackground(Read(devdata::SequenceBackground(dir, names[i]), cv::IMREAD_COLOR));
  }
  const devdata::DevSequence seq = devdata::LoadSequence(dir);
  const std::string id = seq.id;
  const int frames = seq.frames;
  const double fps = seq.fps;
  std::vector<TruthObject> truth;
  for (size_t j = 0; j < seq.objects.size(); ++j) {
    TruthObject t;
    t.name = seq.objects[j].object + " " + std::to_string(seq.objects[j].index);
    t.volume_mm3 = seq.objects[j].volume_mm3;
    for (const auto& [frame, position] : seq.position[j]) t.position[frame] = position;
    truth.push_back(t);
  }
  Runner run(opt);
  // --diag: (segmented area - exact area) / exact outline length, px, per object and camera.
  std::vector<std::vector<double>> offset_sum(truth.size(), std::vector<double>(5, 0));
  std::vector<std::vector<int>> offset_n(truth.size(), std::vector<int>(5, 0));
  for (int f = 0; f < frames; ++f) {
    std::vector<View> views(5);
    for (int i = 0; i < 5; ++i) {
      views[i].camera = rig[i];
      if (opt.diag) {
        const cv::Mat label = Read(devdata::SequenceMask(dir, id, names[i], f),
                                   cv::IMREAD_UNCHANGED);
        const cv::Mat rgb = Read(devdata::SequenceFrame(dir, id, names[i], f), cv::IMREAD_COLOR);
        const cv::Mat s = seg[i].Segment(ImageView::FromMat(rgb)).mask >= 128;
        for (size_t j = 0; j < truth.size(); ++j) {
          const cv::Mat own = (label & (1 << j)) != 0;
          const cv::Mat others = (label & ~(1 << j)) != 0;
          const cv::Rect r = cv::boundingRect(own);
          if (r.area() == 0 || r.x < 8 || r.y < 8 || r.br().x > label.cols - 8 ||
              r.br().y > label.rows - 8)
            continue;
          cv::Mat region;
          cv::dilate(own, region, cv::Mat(), cv::Point(-1, -1), 12);
          cv::Mat near_other;
          cv::dilate(others, near_other, cv::Mat(), cv::Point(-1, -1), 14);
          if (cv::countNonZero(region & near_other) > 0) continue;
          cv::Mat seg_own = s & region;
          std::vector<std::vector<cv::Point>> contours;
          cv::findContours(own.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
          double perimeter = 0;
          for (auto& c : contours) perimeter += cv::arcLength(c, true);
          offset_sum[j][i] += -cv::countNonZero(own & ~seg_own) / std::max(perimeter, 1.0);
          offset_n[j][i]++;
        }
        continue;
      }
      if (opt.exact_masks) {
        const cv::Mat label = Read(devdata::SequenceMask(dir, id, names[i], f),
                                   cv::IMREAD_UNCHANGED);
        views[i].mask = label != 0;
      } else {
        const cv::Mat rgb = Read(devdata::SequenceFrame(dir, id, names[i], f), cv::IMREAD_COLOR);
        views[i].mask = seg[i].Segment(ImageView::FromMat(rgb)).mask.clone();
      }
    }
    if (opt.diag) continue;
    run.Set(views, f, static_cast<int64_t>(std::llround(f * 1e9 / fps)));
  }
  if (opt.diag) {
    for (size_t j = 0; j < truth.size(); ++j) {
      std::printf("%s: missed exact pixels / outline length, px, per camera:",
                  truth[j].name.c_str());
      for (int i = 0; i < 5; ++i)
        std::printf(" %s %+.3f (%d)", names[i].c_str(),
                    offset_n[j][i] ? offset_sum[j][i] / offset_n[j][i] : 0.0, offset_n[j][i]);
      std::printf("\n");
    }
    return;
  }
  run.Finish();
  Report(id + (opt.exact_masks ? " (exact masks)" : " (segmented)"), run.done, truth, run.seconds,
         opt.per_set);
}

// ---- renders of our own ----

struct RenderCase {
  std::string name;
  // The shape with its origin at `position` (and rotated by `angle_deg` of
  // rolling about the belt's y axis, 0 for objects fixed on the belt).
  std::function<std::shared_ptr<const Shape>(const cv::Vec3d& position, double roll_deg)> make;
  double y_mm = 0;      // offset across the belt from the rig centre
  double step_mm = 10;  // belt travel per set
  double roll_deg_per_mm = 0;
  cv::Vec3d colour = cv::Vec3d(0.03, 0.20, 0.75);
  // Ellipsoids: semi-axes, yaw (degrees); the solid rests on the belt.
  bool analytic = false;
  cv::Vec3d axes;
  double yaw_deg = 0;
};

void RunRender(const Options& opt, const RenderCase& rc, int width) {
  const std::vector<Camera> rig = devdata::DefaultRigAt(width);
  const cv::Vec3d centre = DefaultRigCentre();
  TruthObject truth;
  truth.name = rc.name;
  std::vector<Segmenter> seg;
  RenderOptions ro;
  ro.noise_sigma = 1.5;
  ro.supersample = 3;
  Scene empty;
  empty.style = SceneStyle::kRealistic;
  empty.light_samples = 8;
  if (!opt.exact_masks)
    for (const Camera& cam : rig) {
      SegmentParams sp;
      sp.soft_edges = opt.soft_edges;
      seg.emplace_back(sp);
      seg.back().SetBackground(RenderBackground(cam, empty, ro));
    }
  truth.analytic = rc.analytic && rc.roll_deg_per_mm == 0;
  truth.axes = rc.axes;
  truth.centre_offset = cv::Vec3d(0, 0, rc.axes[2]);
  truth.rotation = Pose::FromYawRollPitch(rc.yaw_deg, 0, 0, {0, 0, 0}).R;
  g_rig = rig;
  Runner run(opt);
  const double span =
      200;  // travel from -span to +span around the rig centre (beyond: out of view)
  uint64_t set = 0;
  for (double x = -span; x <= span + 1e-9; x += rc.step_mm, ++set) {
    const cv::Vec3d pos = centre + cv::Vec3d(x, rc.y_mm, 0);
    const double roll = rc.roll_deg_per_mm * (x + span);
    std::shared_ptr<const Shape> shape = rc.make(pos, roll);
    truth.volume_mm3 = shape->VolumeMm3();
    truth.position[set] = pos;
    // Quick skip of sets where the object is far outside every view.
    Scene scene = empty;
    scene.style = opt.exact_masks ? SceneStyle::kSimple : SceneStyle::kRealistic;
    scene.objects.clear();
    scene.colours_bgr.clear();
    scene.Add(shape, rc.colour);
    std::vector<View> views(rig.size());
    ro.seed = 1 + set;
    for (size_t i = 0; i < rig.size(); ++i) {
      views[i].camera = rig[i];
      if (opt.exact_masks) {
        views[i].mask = RenderMask(rig[i], scene);
      } else {
        const cv::Mat bgr = RenderBGR(rig[i], scene, ro);
        views[i].mask = seg[i].Segment(ImageView::FromMat(bgr)).mask.clone();
      }
    }
    run.Set(views, set, -1);
  }
  run.Finish();
  // The rendered sequence holds one object: keep only the first record
  // (a second one would be a segmentation fragment, reported as such).
  Report(rc.name + " " + std::to_string(width) + (opt.exact_masks ? " exact" : " rendered"),
         run.done, {truth}, run.seconds, opt.per_set);
}

std::vector<RenderCase> RenderCases() {
  std::vector<RenderCase> cases;
  auto ball = [](double r) {
    return [r](const cv::Vec3d& p, double) -> std::shared_ptr<const Shape> {
      return MakeSphere(p + cv::Vec3d(0, 0, r), r);
    };
  };
  auto ellipsoid = [](cv::Vec3d axes, double yaw) {
    return [axes, yaw](const cv::Vec3d& p, double roll) -> std::shared_ptr<const Shape> {
      return MakeEllipsoid(Pose::FromYawRollPitch(yaw, 0, roll, p + cv::Vec3d(0, 0, axes[2])),
                           axes);
    };
  };
  RenderCase c;
  c = {"ball r36.8", ball(36.8), 0, 10};
  c.analytic = true, c.axes = {36.8, 36.8, 36.8};
  cases.push_back(c);
  c = {"ellipsoid 40x28x22", ellipsoid({40, 28, 22}, 30), 0, 10};
  c.analytic = true, c.axes = {40, 28, 22}, c.yaw_deg = 30;
  cases.push_back(c);
  c = {"ball r25 y+40 fast", ball(25), 40, 20};
  c.analytic = true, c.axes = {25, 25, 25};
  cases.push_back(c);
  cases.push_back({"superquadric",
                   [](const cv::Vec3d& p, double) -> std::shared_ptr<const Shape> {
                     return MakeSuperquadric(
                         Pose::FromYawRollPitch(20, 0, 0, p + cv::Vec3d(0, 0, 20)), {32, 24, 20},
                         0.6, 0.8);
                   },
                   -30, 12});
  cases.push_back({"potato mesh",
                   [](const cv::Vec3d& p, double) -> std::shared_ptr<const Shape> {
                     static const TriangleMesh mesh = MakeBumpyMesh(30, 0.18, 4, 7);
                     double zmin = 1e9;
                     for (const cv::Vec3d& v : mesh.vertices) zmin = std::min(zmin, v[2]);
                     return MakeMesh(Pose::FromYawRollPitch(0, 0, 0, p + cv::Vec3d(0, 0, -zmin)),
                                     mesh);
                   },
                   20, 10});
  cases.push_back({"rolling ellipsoid", ellipsoid({40, 28, 22}, 0), 0, 10, 1.2});
  return cases;
}

using tool::UsageError;

Options ParseArgs(int argc, char** argv) {
  Options opt;
  tool::Options cli(
      "mcv-passage-eval",
      {"(--dev DIR | --render) [--masks exact|segmented] [--hard] [--only NAME] [--points N]\n"
       "                        [--max-outside M] [--blur SIGMA] [--rounds R] [--width "
       "640|1280|both]\n"
       "                        [--per-set] [--known-motion MM] [--diag]"},
      "The passage hull (all the sets of one object's passage fused) against the exact volume, "
      "object by\nobject, on moving-belt sequences: the development sequence (--dev) and renders "
      "of our own (--render).\nEach object is separated, measured per set, tracked with "
      "combine=passage and printed as one row.",
      "Reads DIR/seq/d1_ball_egg_egg (JPEG 640x480), its label masks, DIR/gt_cameras_seq.yml "
      "and\nDIR/seq_ground_truth.json. Prints a Markdown table on stdout: exact volume, the "
      "sets' median, the\npassage volume, their errors, sets and views used, the alignment "
      "residual, the true alignment error\nwhere known, CPU time; then the mean absolute "
      "passage error.\nExit status: 0 on success, 1 when the data cannot be read, 2 on a usage "
      "error.");
  auto integer = [](int* out, uint64_t min) {
    return [out, min](const std::string& o, const std::string& v) {
      const uint64_t n = tool::Count(o, v, min);
      if (n > 1000000) throw UsageError(o + " " + v + ": too large");
      *out = static_cast<int>(n);
    };
  };
  bool hard = false;
  cli.Text("dev", 0, "DIR", "The development data: measure its moving-belt sequence", &opt.dev)
      .Flag("render", 0, "Measure renders of our own (shapes moving past the default rig)",
            &opt.render)
      .Value("masks", 0, "exact|segmented",
             "The silhouettes: exact label masks / pixel centres (default), or the frames "
             "through the real segmentation",
             [&](const std::string& o, const std::string& v) {
               if (v != "exact" && v != "segmented")
                 throw UsageError(o + " '" + v + "': must be exact or segmented");
               opt.exact_masks = v == "exact";
             })
      .Flag("hard", 0, "Segmented masks without soft edges (silhouettesegment soft-edges=false)",
            &hard)
      .Text("only", 0, "NAME", "Renders: only the cases whose name contains NAME", &opt.only)
      .Value("points", 0, "N", "Points per set's estimate (default 100000)",
             [&](const std::string& o, const std::string& v) { opt.points = tool::Count(o, v, 1); })
      .Value("max-outside", 0, "M",
             "Views that may see a point outside before it is carved (default 2)",
             integer(&opt.passage.max_outside, 0))
      .Value("blur", 0, "SIGMA",
             "Gaussian sigma of the coverage maps, pixels (default 1; 0 = none)",
             [&](const std::string& o, const std::string& v) {
               opt.passage.blur_sigma_px = tool::Number(o, v);
               if (opt.passage.blur_sigma_px < 0)
                 throw UsageError(o + " " + v + ": must not be negative");
             })
      .Value("rounds", 0, "R", "Alignment refinement rounds (default 3; 0 = the uniform fit only)",
             integer(&opt.passage.refine_rounds, 0))
      .Value("width", 0, "640|1280|both", "Renders: the image width(s) (default both)",
             [&](const std::string& o, const std::string& v) {
               if (v != "640" && v != "1280" && v != "both")
                 throw UsageError(o + " '" + v + "': must be 640, 1280 or both");
               opt.widths = v;
             })
      .Flag("per-set", 0, "Print each set's displacement error", &opt.per_set)
      .Value("known-motion", 0, "MM",
             "Renders: the belt's motion is known, MM per set along x (not estimated)",
             [&](const std::string& o, const std::string& v) {
               opt.passage.known_motion = true;
               opt.passage.belt_velocity = cv::Vec3d(tool::Number(o, v), 0, 0);
             })
      .Flag("diag", 0,
            "Dev: print the segmentation's mean boundary offset per camera and object instead",
            &opt.diag);
  cli.ParseOptions(argc, argv);
  opt.soft_edges = !hard;
  if (opt.dev.empty() && !opt.render) throw UsageError("--dev DIR or --render is required");
  return opt;
}

// The table on stdout: the development sequence, then the renders.
int Run(const Options& opt) {
  std::printf(
      "| sequence | object | exact cm³ | set median cm³ | median error %% | exact passage hull %% "
      "| passage cm³ | passage error %% | sets | views | alignment residual mm | true alignment "
      "error rms / max mm | CPU ms | note\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  if (!opt.dev.empty()) RunDev(opt);
  if (opt.render)
    for (const RenderCase& rc : RenderCases()) {
      if (!opt.only.empty() && rc.name.find(opt.only) == std::string::npos) continue;
      if (opt.widths == "both" || opt.widths == "640") RunRender(opt, rc, 640);
      if (opt.widths == "both" || opt.widths == "1280") RunRender(opt, rc, 1280);
    }
  double sum_abs = 0;
  int n = 0;
  for (const Row& r : g_rows)
    if (r.exact > 0 && r.sets > 0) {
      sum_abs += std::abs(100 * (r.passage / r.exact - 1));
      n++;
    }
  if (n) std::printf("\nmean absolute passage error: %.2f %% over %d objects\n", sum_abs / n, n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return tool::Main("mcv-passage-eval", argc, argv, ParseArgs, Run);
}
