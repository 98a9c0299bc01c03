// The pipeline scripts, run as a user runs them: the synthetic demo, and
// measure-images.sh on the independently rendered development scenes
// (../shared/data/dev, when present) against their exact visual hull.
#include <glib.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/calibration.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string Env(const char* name) {
  const char* v = g_getenv(name);
  return v ? v : "";
}

// Runs a command line; returns stdout, fills exit status and stderr.
std::string Capture(const std::vector<std::string>& argv, int* status, std::string* err) {
  std::vector<gchar*> args;
  for (const std::string& a : argv) args.push_back(const_cast<gchar*>(a.c_str()));
  args.push_back(nullptr);
  gchar* out = nullptr;
  gchar* errs = nullptr;
  GError* error = nullptr;
  gint wait = 0;
  const gboolean ok = g_spawn_sync(nullptr, args.data(), nullptr, G_SPAWN_SEARCH_PATH, nullptr,
                                   nullptr, &out, &errs, &wait, &error);
  EXPECT_TRUE(ok) << (error ? error->message : "");
  std::string result = out ? out : "";
  if (err) *err = errs ? errs : "";
  *status = ok ? (g_spawn_check_wait_status(wait, nullptr) ? 0 : 1) : -1;
  g_free(out);
  g_free(errs);
  if (error) g_error_free(error);
  return result;
}

double JsonNumber(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = json.find(k);
  if (at == std::string::npos) return NAN;
  return std::strtod(json.c_str() + at + k.size(), nullptr);
}

TEST(Scripts, SyntheticDemoPrintsMeasuredAndTrueVolume) {
  const std::string script = Env("MCV_SOURCE_ROOT") + "/pipelines/synthetic.sh";
  int status = 0;
  std::string err;
  const std::string out = Capture({"bash", script, "--points", "50000"}, &status, &err);
  ASSERT_EQ(status, 0) << err << out;
  EXPECT_NE(err.find("gst-launch-1.0"), std::string::npos) << "the script prints its launch line";
  EXPECT_NE(out.find("true volume: 208.75 cm^3"), std::string::npos) << out;
  const double volume = JsonNumber(out, "volume"), se = JsonNumber(out, "stderr");
  // The ball's five-view visual hull is larger than the ball, and the
  // estimate is far more precise than that difference.
  EXPECT_GT(volume - 3 * se, 208.75) << out;
  EXPECT_LT(se, 0.01 * volume) << out;
  EXPECT_NE(out.find("\"complete\":true"), std::string::npos) << out;
}

// The development rig's true cameras, as a rig file of ours.
std::string TrueRigFile(const std::string& dev) {
  cv::FileStorage fs(dev + "/gt_cameras.yml", cv::FileStorage::READ);
  std::vector<mcv::Camera> cams;
  for (int i = 0;; ++i) {
    const cv::FileNode n = fs["cam" + std::to_string(i)];
    if (n.empty()) break;
    mcv::Camera c;
    c.width = static_cast<int>(n["image_width"]);
    c.height = static_cast<int>(n["image_height"]);
    cv::Mat K, d, R, t;
    n["camera_matrix"] >> K;
    n["distortion_coefficients"] >> d;
    n["R"] >> R;
    n["t"] >> t;
    c.K = cv::Matx33d(K.ptr<double>());
    c.distortion.assign(d.begin<double>(), d.end<double>());
    c.R = cv::Matx33d(R.ptr<double>());
    c.t = cv::Vec3d(t.ptr<double>());
    cams.push_back(c);
  }
  const std::string path =
      std::string(g_get_tmp_dir()) + "/mcv-dev-true-rig-" + std::to_string(getpid()) + ".yml";
  mcv::SaveRig(path, cams);
  return path;
}

struct DevScene {
  std::string id;
  double visual_hull_cm3;
  double hull_error_cm3;  // the dense hull's own numerical error
};

TEST(Scripts, MeasureImagesOnDevMasksMatchesTheirVisualHull) {
  const std::string dev = Env("MCV_DEV_DATA");
  if (dev.empty() || !g_file_test((dev + "/ground_truth.json").c_str(), G_FILE_TEST_EXISTS))
    GTEST_SKIP() << "development data not present (MCV_DEV_DATA=" << dev << ")";
  const std::string rig = TrueRigFile(dev);
  // From ground_truth.json: dense visual hull of the true masks with the
  // true cameras, and its numerical error.
  std::vector<DevScene> scenes = {{"s01_ball_a", 0, 0}, {"s04_egg_a", 0, 0}};
  std::ifstream gt(dev + "/ground_truth.json");
  std::stringstream text;
  text << gt.rdbuf();
  const std::string json = text.str();
  const char* names[5] = {"top", "east", "north", "west", "south"};
  for (DevScene& scene : scenes) {
    const size_t at = json.find("\"id\": \"" + scene.id + "\"");
    ASSERT_NE(at, std::string::npos) << scene.id;
    const size_t vh = json.find("\"visual_hull\"", at);
    ASSERT_NE(vh, std::string::npos) << scene.id;
    scene.visual_hull_cm3 = JsonNumber(json.substr(vh), "volume_cm3");
    const double err_mm3 = JsonNumber(json.substr(vh), "numerical_error_mm3");
    scene.hull_error_cm3 = err_mm3 / 1000.0;

    std::vector<std::string> argv = {"bash", Env("MCV_SOURCE_ROOT") + "/pipelines/measure-images.sh",
                                     "--masks", "--points", "400000", rig};
    for (int i = 0; i < 5; ++i)
      argv.push_back(dev + "/static/" + scene.id + "/mask_cam" + std::to_string(i) + "_" +
                     names[i] + ".png");
    int status = 0;
    std::string err;
    const std::string out = Capture(argv, &status, &err);
    ASSERT_EQ(status, 0) << err;
    const double volume = JsonNumber(out, "volume"), se = JsonNumber(out, "stderr");
    const double tolerance = 3 * std::sqrt(se * se + scene.hull_error_cm3 * scene.hull_error_cm3);
    EXPECT_NEAR(volume, scene.visual_hull_cm3, tolerance) << scene.id << ": " << out;
    EXPECT_NE(out.find("\"complete\":true"), std::string::npos) << out;
  }
  std::remove(rig.c_str());
}

}  // namespace
