// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// tools/mcv-dev-report on one development scene (MCV_DEV_DATA): its numbers
// against ground_truth.json, against masks of known error, and against
// computations of the test's own; and silhouettesegment's defaults against
// the SegmentParams the report segments with. Exits 77 (skipped) when the
// development data is absent.
//
//   report-dev-test PATH/TO/mcv-dev-report
#include "segment/segmentation.h"
#include "devdata.h"

#include <gst/gst.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string g_tool;
std::string g_dev;

// The first scene of ground_truth.json (any list of entries with images and masks).
struct GtScene {
  std::string id;
  double exact = 0, hull = 0, hull_err = 0;
  std::vector<std::string> masks;
  std::vector<int> mask_pixels;
};

GtScene FirstScene() {
  GtScene s;
  const std::vector<mcv::devdata::DevScene> scenes = mcv::devdata::LoadScenes(g_dev);
  if (scenes.empty()) return s;
  const mcv::devdata::DevScene& first = scenes.front();
  s.id = first.id;
  s.exact = first.exact_mm3;
  s.hull = first.hull_mm3;
  s.hull_err = first.hull_err_mm3;
  for (const std::string& m : first.masks) s.masks.push_back(g_dev + "/" + m);
  s.mask_pixels = first.mask_pixels;
  return s;
}

struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/mcv-dev-report-test-XXXXXX";
    const char* p = mkdtemp(tmpl);
    if (p) path = p;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

// Runs the tool; returns its exit status, stderr into *err.
int RunTool(const std::string& args, std::string* err) {
  TempDir d;
  const std::string err_file = d.path + "/stderr";
  const std::string cmd = "'" + g_tool + "' " + args + " 2>'" + err_file + "'";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  *err = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::vector<cv::Point> BoundaryPixels(const cv::Mat& mask) {
  // A mask pixel with a 4-neighbour outside the mask (or the image).
  std::vector<cv::Point> out;
  auto in = [&](int r, int c) {
    return r >= 0 && c >= 0 && r < mask.rows && c < mask.cols && mask.at<uint8_t>(r, c);
  };
  for (int r = 0; r < mask.rows; ++r)
    for (int c = 0; c < mask.cols; ++c)
      if (in(r, c) && (!in(r - 1, c) || !in(r + 1, c) || !in(r, c - 1) || !in(r, c + 1)))
        out.push_back({c, r});
  return out;
}

// Brute-force symmetric boundary distances (the test's own computation).
std::vector<double> BoundaryDistances(const cv::Mat& a, const cv::Mat& b) {
  const std::vector<cv::Point> pa = BoundaryPixels(a), pb = BoundaryPixels(b);
  std::vector<double> d;
  auto nearest = [](const cv::Point& p, const std::vector<cv::Point>& set) {
    double best = 1e300;
    for (const cv::Point& q : set)
      best = std::min(best, double(p.x - q.x) * (p.x - q.x) + double(p.y - q.y) * (p.y - q.y));
    return std::sqrt(best);
  };
  for (const cv::Point& p : pa) d.push_back(nearest(p, pb));
  for (const cv::Point& p : pb) d.push_back(nearest(p, pa));
  return d;
}

struct ViewOut {
  int area_true, area_seg;
  double iou, area_error, edge_offset, edge_error, b_mean, b_p95;
};
struct VolOut {
  bool ok;
  double v, se;
  double delta = 0, delta_se = 0;  // swaps: the change measured directly
};
struct ReportOut {
  std::vector<ViewOut> views;
  VolOut truth, seg;
  std::vector<VolOut> swap;
  int scenes = 0;
};

VolOut ReadVol(const cv::FileNode& n) {
  return {static_cast<int>(n["ok"]) != 0, static_cast<double>(n["volume_mm3"]),
          static_cast<double>(n["stderr_mm3"])};
}

ReportOut ReadJson(const std::string& path) {
  ReportOut r;
  cv::FileStorage js(path, cv::FileStorage::READ);
  EXPECT_TRUE(js.isOpened()) << path;
  const cv::FileNode scenes = js["scenes"];
  r.scenes = static_cast<int>(scenes.size());
  if (r.scenes == 0) return r;
  const cv::FileNode s = scenes[0];
  for (auto it = s["views"].begin(); it != s["views"].end(); ++it) {
    const cv::FileNode v = *it;
    r.views.push_back(
        {static_cast<int>(v["area_true"]), static_cast<int>(v["area_seg"]),
         static_cast<double>(v["iou"]), static_cast<double>(v["area_error"]),
         static_cast<double>(v["edge_offset_px"]), static_cast<double>(v["edge_error_px"]),
         static_cast<double>(v["boundary_mean_px"]), static_cast<double>(v["boundary_p95_px"])});
  }
  const cv::FileNode cam = s["cameras"][0];
  r.truth = ReadVol(cam["true_masks"]);
  r.seg = ReadVol(cam["segmented"]);
  for (auto it = cam["swap"].begin(); it != cam["swap"].end(); ++it) {
    r.swap.push_back(ReadVol(*it));
    r.swap.back().delta = static_cast<double>((*it)["delta_mm3"]);
    r.swap.back().delta_se = static_cast<double>((*it)["delta_stderr_mm3"]);
  }
  return r;
}

constexpr int kPoints = 1 << 16;

TEST(DevReport, TrueMasksMatchGroundTruth) {
  const GtScene gt = FirstScene();
  ASSERT_FALSE(gt.id.empty());
  TempDir d;
  std::string err;
  ASSERT_EQ(RunTool("--dev '" + g_dev + "' --scene " + gt.id + " --points " +
                        std::to_string(kPoints) + " --json '" + d.path + "/r.json' --md '" +
                        d.path + "/r.md' --save-masks '" + d.path + "/seg'",
                    &err),
            0)
      << err;
  const ReportOut r = ReadJson(d.path + "/r.json");
  ASSERT_EQ(r.scenes, 1);
  ASSERT_EQ(r.views.size(), gt.masks.size());
  // The true masks are read in the file's order: their pixel counts are the file's.
  ASSERT_EQ(gt.mask_pixels.size(), gt.masks.size());
  for (size_t i = 0; i < gt.masks.size(); ++i)
    EXPECT_EQ(r.views[i].area_true, gt.mask_pixels[i]) << "view " << i;
  // True masks, true cameras: the same set the dense hull was carved from, so
  // the estimate agrees with it within its own standard error (4 sigma, with
  // the hull's stated numerical error).
  ASSERT_TRUE(r.truth.ok);
  EXPECT_GT(r.truth.se, 0);
  const double sigma = std::hypot(r.truth.se, gt.hull_err);
  EXPECT_NEAR(r.truth.v, gt.hull, 4 * sigma) << "SE " << r.truth.se;
  // The segmented masks' IoU and areas, recomputed here from the saved masks.
  for (size_t i = 0; i < gt.masks.size(); ++i) {
    const cv::Mat truth = cv::imread(gt.masks[i], cv::IMREAD_GRAYSCALE);
    const cv::Mat seg = cv::imread(
        d.path + "/seg/" + gt.id + "/" + fs::path(gt.masks[i]).filename().string(),
        cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(seg.empty());
    int both = 0, either = 0, area = 0;
    for (int y = 0; y < truth.rows; ++y)
      for (int x = 0; x < truth.cols; ++x) {
        const bool a = seg.at<uint8_t>(y, x) != 0, b = truth.at<uint8_t>(y, x) != 0;
        both += a && b;
        either += a || b;
        area += a;
      }
    EXPECT_EQ(r.views[i].area_seg, area) << "view " << i;
    EXPECT_NEAR(r.views[i].iou, double(both) / either, 1e-12) << "view " << i;
    EXPECT_NEAR(r.views[i].area_error, double(area - gt.mask_pixels[i]) / gt.mask_pixels[i], 1e-12);
  }
  // The Markdown names the scene.
  std::ifstream md(d.path + "/r.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("## " + gt.id), std::string::npos);
}

// Segmented masks of known error: the true masks, except one view grown by
// one pixel (4-neighbour dilation).
TEST(DevReport, KnownMaskErrors) {
  const GtScene gt = FirstScene();
  ASSERT_FALSE(gt.id.empty());
  TempDir d;
  const size_t grown = 1;
  ASSERT_GT(gt.masks.size(), grown);
  fs::create_directories(d.path + "/masks/" + gt.id);
  cv::Mat truth_grown, grown_mask;
  for (size_t i = 0; i < gt.masks.size(); ++i) {
    cv::Mat m = cv::imread(gt.masks[i], cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(m.empty());
    if (i == grown) {
      truth_grown = m != 0;
      cv::dilate(truth_grown, m, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
      grown_mask = m.clone();
    }
    ASSERT_TRUE(cv::imwrite(
        d.path + "/masks/" + gt.id + "/" + fs::path(gt.masks[i]).filename().string(), m));
  }
  std::string err;
  ASSERT_EQ(RunTool("--dev '" + g_dev + "' --scene " + gt.id + " --points " +
                        std::to_string(kPoints) + " --json '" + d.path + "/r.json' --md '" +
                        d.path + "/r.md' --segmented-masks '" + d.path + "/masks'",
                    &err),
            0)
      << err;
  const ReportOut r = ReadJson(d.path + "/r.json");
  ASSERT_EQ(r.views.size(), gt.masks.size());
  ASSERT_EQ(r.swap.size(), gt.masks.size());
  ASSERT_TRUE(r.truth.ok && r.seg.ok);
  for (size_t i = 0; i < gt.masks.size(); ++i) {
    const ViewOut& v = r.views[i];
    ASSERT_TRUE(r.swap[i].ok);
    if (i != grown) {
      // Identical masks: no error of any kind, and swapping the view in
      // changes nothing (the same points are counted against the same masks).
      EXPECT_EQ(v.area_seg, v.area_true);
      EXPECT_DOUBLE_EQ(v.iou, 1.0);
      EXPECT_DOUBLE_EQ(v.b_mean, 0.0);
      EXPECT_DOUBLE_EQ(v.b_p95, 0.0);
      EXPECT_DOUBLE_EQ(v.edge_error, 0.0);
      EXPECT_DOUBLE_EQ(r.swap[i].v, r.truth.v) << "view " << i;
      EXPECT_EQ(r.swap[i].delta, 0.0) << "view " << i;  // nothing gained, nothing lost
      EXPECT_EQ(r.swap[i].delta_se, 0.0) << "view " << i;
      continue;
    }
    const int a_true = cv::countNonZero(truth_grown), a_grown = cv::countNonZero(grown_mask);
    EXPECT_EQ(v.area_true, a_true);
    EXPECT_EQ(v.area_seg, a_grown);
    EXPECT_NEAR(v.iou, double(a_true) / a_grown, 1e-12);  // the true mask lies inside the grown one
    // Distances by brute force.
    std::vector<double> dist = BoundaryDistances(grown_mask, truth_grown);
    double sum = 0;
    for (double x : dist) sum += x;
    const size_t k = static_cast<size_t>(std::ceil(0.95 * dist.size())) - 1;
    std::nth_element(dist.begin(), dist.begin() + k, dist.end());
    EXPECT_NEAR(v.b_mean, sum / dist.size(), 1e-4);
    EXPECT_NEAR(v.b_p95, dist[k], 1e-4);
    // A one-pixel 4-neighbour growth moves an edge of normal n outwards by
    // max(|n_x|, |n_y|), between 1/sqrt(2) and 1 px; the outline's length
    // (pixel-centre chain) overstates the true length by at most 8.3 % (an
    // 8-connected chain at 22.5 degrees), and understates it by the half-pixel
    // inset, well under 1 % at these sizes.
    std::printf(
        "grown view %zu: IoU %.4f, boundary mean %.3f p95 %.3f px, edge offset %.3f px, volume "
        "%+.3f %% (direct %+.3f +- %.3f %%)\n",
        i, v.iou, v.b_mean, v.b_p95, v.edge_offset, 100 * (r.swap[i].v / r.truth.v - 1),
        100 * r.swap[i].delta / r.truth.v, 100 * r.swap[i].delta_se / r.truth.v);
    EXPECT_GT(v.edge_offset, std::sqrt(0.5) / 1.0824);
    EXPECT_LT(v.edge_offset, 1.01);
    // The grown mask contains the true one: the differing pixels are the added ones.
    EXPECT_DOUBLE_EQ(v.edge_error, v.edge_offset);
    // The grown view only adds points: with the same points the volume can
    // only rise, and the whole segmented set is that one swap.
    EXPECT_GT(r.swap[i].v, r.truth.v);
    EXPECT_DOUBLE_EQ(r.seg.v, r.swap[i].v);
    // The change measured directly (only gained, nothing lost) agrees with
    // the difference of the two volumes within their standard errors.
    EXPECT_GT(r.swap[i].delta, 0);
    EXPECT_GT(r.swap[i].delta_se, 0);
    EXPECT_NEAR(r.swap[i].delta, r.swap[i].v - r.truth.v,
                4 * (r.swap[i].delta_se + r.swap[i].se + r.truth.se));
  }
}

TEST(DevReport, BadInputIsNamed) {
  std::string err;
  EXPECT_EQ(RunTool("--dev '" + g_dev + "' --scene no_such_scene --points 2048", &err), 2);
  EXPECT_NE(err.find("no_such_scene"), std::string::npos) << err;
  EXPECT_EQ(RunTool("--dev '" + g_dev + "' --points many", &err), 2);
  EXPECT_NE(err.find("many"), std::string::npos) << err;
  EXPECT_EQ(RunTool("--dev /nonexistent-dev-data --points 2048", &err), 1);
  EXPECT_NE(err.find("/nonexistent-dev-data/ground_truth.json"), std::string::npos) << err;
}

// The report segments with SegmentParams' defaults and says they are
// silhouettesegment's: check the element's property defaults.
TEST(DevReport, ElementDefaultsAreSegmentParams) {
  GstElement* e = gst_element_factory_make("silhouettesegment", nullptr);
  ASSERT_NE(e, nullptr) << "silhouettesegment not found (GST_PLUGIN_PATH_1_0)";
  const mcv::SegmentParams p;
  gint method = 0, blur = 0, open = 0, close = 0;
  gdouble threshold = 0, noise_factor = 0;
  gboolean keep_largest = TRUE, fill_holes = TRUE, invert = TRUE, soft_edges = TRUE;
  g_object_get(e, "method", &method, "blur", &blur, "open", &open, "close", &close, "threshold",
               &threshold, "noise-factor", &noise_factor, "keep-largest", &keep_largest,
               "fill-holes", &fill_holes, "invert", &invert, "soft-edges", &soft_edges, nullptr);
  GParamSpec* spec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), "method");
  ASSERT_NE(spec, nullptr);
  GEnumClass* enum_class = G_ENUM_CLASS(g_type_class_ref(spec->value_type));
  const GEnumValue* value = g_enum_get_value(enum_class, method);
  ASSERT_NE(value, nullptr);
  const char* expect = p.method == mcv::ThresholdMethod::kIterative ? "iterative"
                       : p.method == mcv::ThresholdMethod::kOtsu    ? "otsu"
                                                                    : "fixed";
  EXPECT_STREQ(value->value_nick, expect);
  g_type_class_unref(enum_class);
  EXPECT_EQ(blur, p.blur);
  EXPECT_EQ(open, p.open);
  EXPECT_EQ(close, p.close);
  EXPECT_DOUBLE_EQ(threshold, p.threshold);
  EXPECT_DOUBLE_EQ(noise_factor, p.noise_factor);
  EXPECT_EQ(keep_largest != FALSE, p.keep_largest);
  EXPECT_EQ(fill_holes != FALSE, p.fill_holes);
  EXPECT_EQ(invert != FALSE, p.invert);
  EXPECT_EQ(soft_edges != FALSE, p.soft_edges);
  gst_object_unref(e);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  gst_init(&argc, &argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PATH/TO/mcv-dev-report\n", argv[0]);
    return 1;
  }
  g_tool = argv[1];
  g_dev = mcv::devdata::DirFromEnv();
  if (g_dev.empty() || !fs::exists(g_dev + "/ground_truth.json")) {
    std::printf("SKIP: no development data (MCV_DEV_DATA=%s)\n",
                g_dev.empty() ? "unset" : g_dev.c_str());
    return 77;
  }
  return RUN_ALL_TESTS();
}
