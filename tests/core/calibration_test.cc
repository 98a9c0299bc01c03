// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Calibration files: round trips, and every rejection naming the file and
// the key (docs/CALIBRATION.md, the file's keys). Bad files are YAML written by hand.
#include "core/calibration.h"
#include "test_rig.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <tuple>
#include <string>
#include <unistd.h>
#include <vector>

namespace mcv {
namespace {

class CalibrationFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "mcv-calib-XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    for (const std::string& f : files_) std::remove(f.c_str());
    rmdir(dir_.c_str());
  }

  std::string Path(const std::string& name) {
    files_.push_back(dir_ + "/" + name);
    return files_.back();
  }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = Path(name);
    std::ofstream(path) << text;
    return path;
  }

  std::string dir_;
  std::vector<std::string> files_;
};

// The keys of a good one-camera file, as OpenCV writes them.
std::map<std::string, std::string> GoodKeys() {
  return {
      {"image_width", "1280"},
      {"image_height", "720"},
      {"camera_matrix",
       "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 1000., 0., 639.5, 0., 1001., 359.5, 0., 0., 1. ]"},
      {"distortion_coefficients",
       "!!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
       "   data: [ -0.2, 0.05, 0.001, -0.002, 0.003 ]"},
      {"rotation_matrix",
       "!!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 0., 1., 0., 1., 0., 0., 0., 0., -1. ]"},
      {"translation_vector",
       "!!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ 50., -80., 365. ]"},
      {"rms_reprojection_error", "0.21"},
  };
}

std::string Matrix(int rows, int cols, const std::string& data) {
  return "!!opencv-matrix\n   rows: " + std::to_string(rows) +
         "\n   cols: " + std::to_string(cols) + "\n   dt: d\n   data: [ " + data + " ]";
}

// The keys as YAML, each line indented by `indent`.
std::string Body(const std::map<std::string, std::string>& keys, const std::string& indent = "") {
  std::string out;
  for (const auto& [key, value] : keys) {
    std::string v = value;
    for (size_t p = v.find('\n'); p != std::string::npos; p = v.find('\n', p + 1))
      v.insert(p + 1, indent);
    out += indent + key + ": " + v + "\n";
  }
  return out;
}

std::string OneCamera(const std::map<std::string, std::string>& keys) {
  return "%YAML:1.0\n---\n" + Body(keys);
}

std::string Rig(const std::vector<std::map<std::string, std::string>>& cameras) {
  std::string out = "%YAML:1.0\n---\n";
  for (size_t i = 0; i < cameras.size(); ++i)
    out += "camera_" + std::to_string(i) + ":\n" + Body(cameras[i], "   ");
  return out;
}

// Expects a CalibrationError that names `file` and `key`, in its fields and
// in its message.
template <typename F>
void ExpectRejected(F&& load, const std::string& file, const std::string& key,
                    const std::string& what_part = "") {
  try {
    load();
    ADD_FAILURE() << "accepted; expected a rejection naming key '" << key << "'";
  } catch (const CalibrationError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file) << what;
    EXPECT_EQ(e.key(), key) << what;
    EXPECT_NE(what.find(file), std::string::npos) << what;
    if (!key.empty()) {
      EXPECT_NE(what.find("'" + key + "'"), std::string::npos) << what;
    }
    if (!what_part.empty()) {
      EXPECT_NE(what.find(what_part), std::string::npos) << what;
    }
  }
}

void ExpectSameCamera(const Camera& a, const Camera& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a.K(r, c), b.K(r, c));
      EXPECT_EQ(a.R(r, c), b.R(r, c));
    }
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.t[i], b.t[i]);
  EXPECT_EQ(a.rms_reprojection_error, b.rms_reprojection_error);
}

TEST_F(CalibrationFileTest, OneCameraRoundTripIsExact) {
  Camera cam = test::PaperRig({-0.2812345678901234, 0.0712, 0.00101, -0.000507, -0.00813})[2];
  cam.K(0, 1) = 0.25;
  cam.rms_reprojection_error = 0.1234567;
  const std::string path = Path("cam.yml");
  SaveCamera(path, cam);
  const Camera back = LoadCamera(path);
  ExpectSameCamera(back, cam);
  EXPECT_EQ(back.distortion, cam.distortion);
}

TEST_F(CalibrationFileTest, RigRoundTripKeepsEveryDistortionLength) {
  std::vector<Camera> rig = test::PaperRig();
  const std::vector<std::vector<double>> dists = {
      {-0.2, 0.05, 0.001, -0.002},
      {-0.2, 0.05, 0.001, -0.002, 0.003},
      {0.1, -0.05, 0.001, -0.0005, 0.01, 0.05, -0.01, 0.002},
      {-0.2, 0.04, 0.0008, 0.0004, -0.003, 0.02, -0.004, 0.001, 0.002, -0.001, 0.0015, -0.0005},
      {-0.2, 0.04, 0.0008, 0.0004, -0.003, 0.02, -0.004, 0.001, 0.002, -0.001, 0.0015, -0.0005,
       0.01, -0.015}};
  for (size_t i = 0; i < rig.size(); ++i) rig[i].distortion = dists[i];
  rig[3].rms_reprojection_error = 0.33;
  const std::string path = Path("rig.yml");
  SaveRig(path, rig);
  const std::vector<Camera> back = LoadRig(path);
  ASSERT_EQ(back.size(), rig.size());
  for (size_t i = 0; i < rig.size(); ++i) {
    SCOPED_TRACE("camera_" + std::to_string(i));
    ExpectSameCamera(back[i], rig[i]);
    EXPECT_EQ(back[i].distortion, rig[i].distortion);
  }
}

TEST_F(CalibrationFileTest, NoDistortionIsWrittenAsZeros) {
  const Camera cam = test::PaperRig()[0];
  const std::string path = Path("pinhole.yml");
  SaveCamera(path, cam);
  const Camera back = LoadCamera(path);
  ExpectSameCamera(back, cam);
  EXPECT_FALSE(back.HasDistortion());
  EXPECT_EQ(back.rms_reprojection_error, -1);  // not written, still unknown
}

TEST_F(CalibrationFileTest, HandWrittenFileLoads) {
  const Camera cam = LoadCamera(Write("good.yml", OneCamera(GoodKeys())));
  EXPECT_EQ(cam.width, 1280);
  EXPECT_EQ(cam.height, 720);
  EXPECT_EQ(cam.K(1, 1), 1001.0);
  EXPECT_EQ(cam.K(0, 2), 639.5);
  EXPECT_EQ(cam.distortion, (std::vector<double>{-0.2, 0.05, 0.001, -0.002, 0.003}));
  EXPECT_EQ(cam.R(0, 1), 1.0);
  EXPECT_EQ(cam.R(2, 2), -1.0);
  EXPECT_EQ(cam.t, cv::Vec3d(50, -80, 365));
  EXPECT_EQ(cam.rms_reprojection_error, 0.21);
  // The optional key may be absent.
  auto keys = GoodKeys();
  keys.erase("rms_reprojection_error");
  EXPECT_EQ(LoadCamera(Write("no-rms.yml", OneCamera(keys))).rms_reprojection_error, -1);
}

TEST_F(CalibrationFileTest, MissingFileIsRejected) {
  const std::string path = dir_ + "/does-not-exist.yml";
  ExpectRejected([&] { LoadCamera(path); }, path, "");
  ExpectRejected([&] { LoadRig(path); }, path, "");
}

TEST_F(CalibrationFileTest, NonFileStorageFileIsRejected) {
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"garbage.yml", "this: is: [not, yaml\n{{{\n"},
           {"garbage.txt", "just some words\nand more\n"},
           {"binary.yml", std::string("\x7f"
                                      "ELF\x02\x01\x01\0\0\0",
                                      10)},
           {"empty.yml", ""}}) {
    SCOPED_TRACE(name);
    const std::string path = Write(name, text);
    try {
      LoadCamera(path);
      ADD_FAILURE() << "accepted";
    } catch (const CalibrationError& e) {
      EXPECT_EQ(e.file(), path) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a CalibrationError: " << e.what();
    }
  }
}

TEST_F(CalibrationFileTest, EachMissingKeyIsNamed) {
  for (const std::string key :
       {"image_width", "image_height", "camera_matrix", "distortion_coefficients",
        "rotation_matrix", "translation_vector"}) {
    SCOPED_TRACE(key);
    auto keys = GoodKeys();
    keys.erase(key);
    const std::string path = Write("no-" + key + ".yml", OneCamera(keys));
    ExpectRejected([&] { LoadCamera(path); }, path, key, "missing");
  }
}

TEST_F(CalibrationFileTest, WrongShapesAreNamed) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"camera_matrix", Matrix(2, 3, "1000., 0., 639.5, 0., 1000., 359.5")},
      {"camera_matrix", Matrix(4, 4, "1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1")},
      {"translation_vector", Matrix(4, 1, "50., -80., 365., 1.")},
      {"translation_vector", Matrix(1, 2, "50., -80.")},
      {"rotation_matrix", Matrix(3, 2, "0., 1., 1., 0., 0., 0.")},
      {"distortion_coefficients", Matrix(2, 4, "0,0,0,0, 0,0,0,0")},
      {"camera_matrix", "hello"},
      {"camera_matrix", "12.5"},
      {"rotation_matrix", "{ a: 1, b: 2 }"},
  };
  int i = 0;
  for (const auto& [key, value] : bad) {
    SCOPED_TRACE(key + " = " + value);
    auto keys = GoodKeys();
    keys[key] = value;
    const std::string path = Write("shape" + std::to_string(i++) + ".yml", OneCamera(keys));
    ExpectRejected([&] { LoadCamera(path); }, path, key);
  }
}

TEST_F(CalibrationFileTest, PlainListsAreAcceptedInRowMajorOrder) {
  auto keys = GoodKeys();
  keys["camera_matrix"] = "[ 1000., 0., 639.5, 0., 1001., 359.5, 0., 0., 1. ]";
  keys["translation_vector"] = "[ 50., -80., 365. ]";
  keys["distortion_coefficients"] = "[ -0.2, 0.05, 0.001, -0.002 ]";
  const Camera cam = LoadCamera(Write("lists.yml", OneCamera(keys)));
  EXPECT_EQ(cam.K(1, 2), 359.5);
  EXPECT_EQ(cam.t, cv::Vec3d(50, -80, 365));
  EXPECT_EQ(cam.distortion.size(), 4u);
}

TEST_F(CalibrationFileTest, BadRotationsAreNamed) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"scaled", "0., 1.01, 0., 1.01, 0., 0., 0., 0., -1."},
      {"sheared", "1., 0.01, 0., 0., 1., 0., 0., 0., 1."},
      {"reflection", "1., 0., 0., 0., 1., 0., 0., 0., -1."},
      {"zero", "0., 0., 0., 0., 0., 0., 0., 0., 0."},
      {"not finite", "1., 0., 0., 0., .nan, 0., 0., 0., 1."},
  };
  int i = 0;
  for (const auto& [name, data] : bad) {
    SCOPED_TRACE(name);
    auto keys = GoodKeys();
    keys["rotation_matrix"] = Matrix(3, 3, data);
    const std::string path = Write("rot" + std::to_string(i++) + ".yml", OneCamera(keys));
    ExpectRejected([&] { LoadCamera(path); }, path, "rotation_matrix");
  }
  // The reflection is named as one.
  auto keys = GoodKeys();
  keys["rotation_matrix"] = Matrix(3, 3, bad[2].second);
  const std::string path = Write("reflection.yml", OneCamera(keys));
  ExpectRejected([&] { LoadCamera(path); }, path, "rotation_matrix", "reflection");
}

TEST_F(CalibrationFileTest, NonPositiveFocalLengthIsNamed) {
  const std::vector<std::string> bad = {
      "0., 0., 639.5, 0., 1000., 359.5, 0., 0., 1.",
      "1000., 0., 639.5, 0., -1000., 359.5, 0., 0., 1.",
      "-1000., 0., 639.5, 0., -1000., 359.5, 0., 0., 1.",
  };
  for (size_t i = 0; i < bad.size(); ++i) {
    SCOPED_TRACE(bad[i]);
    auto keys = GoodKeys();
    keys["camera_matrix"] = Matrix(3, 3, bad[i]);
    const std::string path = Write("focal" + std::to_string(i) + ".yml", OneCamera(keys));
    ExpectRejected([&] { LoadCamera(path); }, path, "camera_matrix", "focal");
  }
  auto keys = GoodKeys();
  keys["camera_matrix"] = Matrix(3, 3, "1000., 0., 639.5, 0., 1000., 359.5, 0., 0., 2.");
  const std::string path = Write("lastrow.yml", OneCamera(keys));
  ExpectRejected([&] { LoadCamera(path); }, path, "camera_matrix");
}

TEST_F(CalibrationFileTest, BadImageSizeIsNamed) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"image_width", "0"},     {"image_height", "-720"},    {"image_width", "1280.5"},
      {"image_height", "tall"}, {"image_width", "[ 1280 ]"},
  };
  int i = 0;
  for (const auto& [key, value] : bad) {
    SCOPED_TRACE(key + " = " + value);
    auto keys = GoodKeys();
    keys[key] = value;
    const std::string path = Write("size" + std::to_string(i++) + ".yml", OneCamera(keys));
    ExpectRejected([&] { LoadCamera(path); }, path, key);
  }
}

TEST_F(CalibrationFileTest, DistortionLengthsOpenCvDoesNotKnowAreNamed) {
  for (int n : {1, 2, 3, 6, 7, 9, 13, 15}) {
    SCOPED_TRACE(n);
    std::string data;
    for (int i = 0; i < n; ++i) data += std::string(i ? ", " : "") + "0.001";
    auto keys = GoodKeys();
    keys["distortion_coefficients"] = Matrix(1, n, data);
    const std::string path = Write("dist" + std::to_string(n) + ".yml", OneCamera(keys));
    ExpectRejected([&] { LoadCamera(path); }, path, "distortion_coefficients",
                   std::to_string(n) + " coefficients");
  }
  for (int n : {4, 5, 8, 12, 14}) {
    std::string data;
    for (int i = 0; i < n; ++i) data += std::string(i ? ", " : "") + "0.001";
    auto keys = GoodKeys();
    keys["distortion_coefficients"] = Matrix(1, n, data);
    EXPECT_EQ(
        LoadCamera(Write("ok" + std::to_string(n) + ".yml", OneCamera(keys))).distortion.size(),
        static_cast<size_t>(n));
  }
}

TEST_F(CalibrationFileTest, RigAndOneCameraFilesAreNotConfused) {
  const std::string one = Write("one.yml", OneCamera(GoodKeys()));
  ExpectRejected([&] { LoadRig(one); }, one, "camera_0");
  const std::string rig = Write("rig.yml", Rig({GoodKeys(), GoodKeys()}));
  ExpectRejected([&] { LoadCamera(rig); }, rig, "camera_matrix", "rig file");
  EXPECT_EQ(LoadRig(rig).size(), 2u);
  // camera_0 holding a number, not a map of keys.
  const std::string scalar = Write("scalar.yml", "%YAML:1.0\n---\ncamera_0: 3\n");
  ExpectRejected([&] { LoadRig(scalar); }, scalar, "camera_0");
}

TEST_F(CalibrationFileTest, RigCameraErrorsNameTheFullKey) {
  {
    auto bad = GoodKeys();
    bad["rotation_matrix"] = Matrix(3, 3, "1., 0.2, 0., 0., 1., 0., 0., 0., 1.");
    const std::string path = Write("rig-rot.yml", Rig({GoodKeys(), bad, GoodKeys()}));
    ExpectRejected([&] { LoadRig(path); }, path, "camera_1.rotation_matrix");
  }
  {
    auto bad = GoodKeys();
    bad.erase("translation_vector");
    const std::string path = Write("rig-t.yml", Rig({GoodKeys(), GoodKeys(), bad}));
    ExpectRejected([&] { LoadRig(path); }, path, "camera_2.translation_vector", "missing");
  }
  {
    auto bad = GoodKeys();
    bad["distortion_coefficients"] = Matrix(1, 6, "0, 0, 0, 0, 0, 0");
    const std::string path = Write("rig-d.yml", Rig({bad}));
    ExpectRejected([&] { LoadRig(path); }, path, "camera_0.distortion_coefficients");
  }
  {
    auto bad = GoodKeys();
    bad["image_height"] = "0";
    const std::string path = Write("rig-h.yml", Rig({GoodKeys(), bad}));
    ExpectRejected([&] { LoadRig(path); }, path, "camera_1.image_height");
  }
}

TEST_F(CalibrationFileTest, SavingAnInvalidCameraIsRefused) {
  Camera cam = test::PaperRig()[1];
  cam.R(0, 1) *= 1.1;  // row 0 of this camera is (0, 1, 0)
  const std::string path = Path("refused.yml");
  ExpectRejected([&] { SaveCamera(path, cam); }, path, "rotation_matrix");
  std::vector<Camera> rig = test::PaperRig();
  rig[1].distortion = {0.1, 0.2, 0.3};
  const std::string rig_path = Path("refused-rig.yml");
  ExpectRejected([&] { SaveRig(rig_path, rig); }, rig_path, "camera_1.distortion_coefficients");
  // Nothing half-written is left to be loaded by mistake.
  EXPECT_THROW(LoadRig(rig_path), CalibrationError);
}

TEST(CameraFromArraysTest, BuildsAValidatedCamera) {
  const Camera cam = CameraFromArrays(1280, 720, {1000, 0, 639.5, 0, 1001, 359.5, 0, 0, 1},
                                      {-0.2, 0.05, 0, 0}, {0, 1, 0, 1, 0, 0, 0, 0, -1},
                                      {50, -80, 365}, "pad sink_0");
  EXPECT_EQ(cam.width, 1280);
  EXPECT_EQ(cam.K(1, 1), 1001.0);
  EXPECT_EQ(cam.K(0, 2), 639.5);  // row-major
  EXPECT_EQ(cam.R(1, 0), 1.0);
  EXPECT_EQ(cam.t, cv::Vec3d(50, -80, 365));
  EXPECT_EQ(cam.distortion.size(), 4u);
  EXPECT_NEAR(cv::norm(cam.Centre() - cv::Vec3d(80, -50, 365)), 0, 1e-12);
}

TEST(CameraFromArraysTest, ErrorsNameThePropertyThatWasSet) {
  const std::string src = "pad sink_3";
  const std::vector<double> K = {1000, 0, 639.5, 0, 1000, 359.5, 0, 0, 1};
  const std::vector<double> R = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  const std::vector<double> t = {0, 0, 300};
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, {1000, 0, 0, 1000, 0, 0, 1, 0}, {}, R, t, src);
      },
      src, "camera-matrix", "9 values");
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, K, {}, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, t, src);
      },
      src, "rotation", "9 values");
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, K, {}, R, {0, 0}, src);
      },
      src, "translation", "3 values");
  // Values of the right count but wrong content name the same properties.
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, K, {0.1, 0.2, 0.3}, R, t, src);
      },
      src, "distortion");
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, K, {}, {1, 0, 0, 0, 2, 0, 0, 0, 1}, t, src);
      },
      src, "rotation");
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, K, {}, {1, 0, 0, 0, 1, 0, 0, 0, -1}, t, src);
      },
      src, "rotation", "reflection");
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, {0, 0, 320, 0, 1000, 240, 0, 0, 1}, {}, R, t, src);
      },
      src, "camera-matrix", "focal");
  ExpectRejected(
      [&] {
        CameraFromArrays(640, 480, K, {}, R, {0, 0, NAN}, src);
      },
      src, "translation");
}

TEST(ValidateCameraTest, RejectsNonPositiveImageSize) {
  Camera cam = test::PaperRig()[0];
  cam.width = 0;
  ExpectRejected([&] { ValidateCamera(cam, "mine"); }, "mine", "image_width");
  cam.width = 1280;
  cam.height = -1;
  ExpectRejected([&] { ValidateCamera(cam, "mine"); }, "mine", "image_height");
  cam.height = 720;
  EXPECT_NO_THROW(ValidateCamera(cam, "mine"));
}

}  // namespace
}  // namespace mcv

namespace mcv {
namespace {

TEST_F(CalibrationFileTest, XmlAndJsonRoundTrip) {
  const Camera cam = test::PaperRig({-0.2, 0.05, 0.001, -0.002, 0.003})[4];
  for (const std::string ext : {"xml", "json", "yaml", "yml.gz"}) {
    SCOPED_TRACE(ext);
    const std::string path = Path("cam." + ext);
    SaveCamera(path, cam);
    const Camera back = LoadCamera(path);
    ExpectSameCamera(back, cam);
    EXPECT_EQ(back.distortion, cam.distortion);
    const std::string rig_path = Path("rig." + ext);
    SaveRig(rig_path, test::PaperRig());
    EXPECT_EQ(LoadRig(rig_path).size(), 5u);
  }
}

// The keys as the development data's gt_cameras*.yml spell the pose.
std::map<std::string, std::string> DevSpelling(std::map<std::string, std::string> keys) {
  keys["R"] = keys.at("rotation_matrix");
  keys["t"] = keys.at("translation_vector");
  keys.erase("rotation_matrix");
  keys.erase("translation_vector");
  return keys;
}

// R and t read as rotation_matrix and translation_vector: the same camera,
// in a one-camera file, a rig file, and a file of cam0, cam1, ... maps with
// keys no camera has (name, camera_centre, units).
TEST_F(CalibrationFileTest, BothPoseSpellingsGiveTheSameCamera) {
  const Camera ours = LoadCamera(Write("ours.yml", OneCamera(GoodKeys())));
  ExpectSameCamera(LoadCamera(Write("dev.yml", OneCamera(DevSpelling(GoodKeys())))), ours);
  const std::vector<Camera> rig = LoadRig(
      Write("dev-rig.yml", Rig({GoodKeys(), DevSpelling(GoodKeys())})));
  ASSERT_EQ(rig.size(), 2u);
  ExpectSameCamera(rig[0], ours);
  ExpectSameCamera(rig[1], ours);
  auto dev = DevSpelling(GoodKeys());
  dev["name"] = "top";
  dev["camera_centre"] = Matrix(3, 1, "0., 0., 0.");
  const std::string path = Write("gt.yml", "%YAML:1.0\n---\nunits: mm\ncam0:\n" + Body(dev, "   ") +
                                               "cam1:\n" + Body(dev, "   "));
  const std::vector<Camera> cams = LoadRig(path, "cam");
  ASSERT_EQ(cams.size(), 2u);
  ExpectSameCamera(cams[1], ours);
  ExpectRejected([&] { LoadRig(path); }, path, "camera_0", "missing");
}

// A map that mixes the spellings, gives one key both ways, or misses one of
// a spelling's keys: refused, naming the key.
TEST_F(CalibrationFileTest, MixedOrMissingPoseKeysAreNamed) {
  const auto dev = DevSpelling(GoodKeys());
  auto mixed_r = dev;
  mixed_r.erase("t");
  mixed_r["translation_vector"] = GoodKeys().at("translation_vector");
  const std::string a = Write("mixed-r.yml", OneCamera(mixed_r));
  ExpectRejected([&] { LoadCamera(a); }, a, "R", "translation_vector");
  auto mixed_t = dev;
  mixed_t.erase("R");
  mixed_t["rotation_matrix"] = GoodKeys().at("rotation_matrix");
  const std::string b = Write("mixed-t.yml", Rig({GoodKeys(), mixed_t}));
  ExpectRejected([&] { LoadRig(b); }, b, "camera_1.t", "rotation_matrix");
  auto both = GoodKeys();
  both["R"] = both.at("rotation_matrix");
  const std::string c = Write("both.yml", OneCamera(both));
  ExpectRejected([&] { LoadCamera(c); }, c, "R", "besides rotation_matrix");
  auto no_t = dev;
  no_t.erase("t");
  const std::string d = Write("no-t.yml", "%YAML:1.0\n---\ncam0:\n" + Body(no_t, "   "));
  ExpectRejected([&] { LoadRig(d, "cam"); }, d, "cam0.t", "missing");
  auto no_r = dev;
  no_r.erase("R");
  const std::string e = Write("no-r.yml", OneCamera(no_r));
  ExpectRejected([&] { LoadCamera(e); }, e, "R", "missing");
  // Validation names the key as the file spells it.
  auto bent = dev;
  bent["R"] = Matrix(3, 3, "1., 0.2, 0., 0., 1., 0., 0., 0., 1.");
  const std::string f = Write("bent.yml", "%YAML:1.0\n---\ncam0:\n" + Body(bent, "   "));
  ExpectRejected([&] { LoadRig(f, "cam"); }, f, "cam0.R", "orthonormal");
}

TEST_F(CalibrationFileTest, RigWithAGapIsRejected) {
  // camera_0, camera_1, camera_3: camera_3 would be silently dropped.
  const std::string path = Write(
      "gap.yml", "%YAML:1.0\n---\ncamera_0:\n" + Body(GoodKeys(), "   ") + "camera_1:\n" +
                     Body(GoodKeys(), "   ") + "camera_3:\n" + Body(GoodKeys(), "   "));
  ExpectRejected([&] { LoadRig(path); }, path, "camera_2", "missing");
}

// Files in the forms users give them: Windows line ends, a byte order mark,
// a path with spaces and non-ASCII letters: all read as the plain file.
TEST_F(CalibrationFileTest, LineEndsByteOrderMarkAndPathsAreRead) {
  const std::string text = OneCamera(GoodKeys());
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const Camera plain = LoadCamera(Write("plain.yml", text));
  ExpectSameCamera(LoadCamera(Write("crlf.yml", crlf)), plain);
  ExpectSameCamera(LoadCamera(Write("bom.yml", "\xEF\xBB\xBF" + text)), plain);
  ExpectSameCamera(LoadCamera(Write("caméra du tapis 1.yml", text)), plain);
}

// Empty and binary files are named as such, never with OpenCV's assertion
// texts.
TEST_F(CalibrationFileTest, EmptyAndBinaryFilesAreNamed) {
  for (const auto& [name, bytes, what] :
       {std::tuple<std::string, std::string, std::string>{"empty.yml", "", "is empty"},
        {"blank.yml", "  \n\n", "is empty"},
        {"png.yml", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "is not a text file"},
        {"zero.xml", std::string(64, '\0'), "is not a text file"}}) {
    const std::string path = Write(name, bytes);
    for (int rig = 0; rig < 2; ++rig) {
      try {
        rig ? (void)LoadRig(path) : (void)LoadCamera(path);
        ADD_FAILURE() << name << " accepted";
      } catch (const CalibrationError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
        EXPECT_EQ(msg.find("Assertion"), std::string::npos) << msg;
      }
    }
  }
}

// A key given twice: OpenCV would keep the first silently.
TEST_F(CalibrationFileTest, RepeatedKeysAreRefused) {
  std::vector<std::map<std::string, std::string>> cams(3, GoodKeys());
  const std::string rig = Rig(cams);
  const std::string twice = Write("twice.yml", rig + "camera_2:\n" + Body(GoodKeys(), "   "));
  ExpectRejected([&] { LoadRig(twice); }, twice, "camera_2", "more than once");
  const std::string inner = Write("inner.yml", OneCamera(GoodKeys()) + "image_width: 640\n");
  ExpectRejected([&] { LoadCamera(inner); }, inner, "image_width", "more than once");
  const std::string in_map = Write(
      "in-map.yml", Rig(cams) + "camera_3:\n" + Body(GoodKeys(), "   ") + "   image_height: 480\n");
  ExpectRejected([&] { LoadRig(in_map); }, in_map, "camera_3.image_height", "more than once");
}

// Numbers that cannot be a camera, each refused naming its key and value.
TEST_F(CalibrationFileTest, ValuesNoCameraCanHaveAreRefused) {
  struct Case {
    std::string key, value, what;
  } cases[] = {
      {"camera_matrix", Matrix(3, 3, "1e300, 0, 639.5, 0, 1e300, 359.5, 0, 0, 1"), "1e+300"},
      {"camera_matrix", Matrix(3, 3, "1000, 1e300, 639.5, 0, 1000, 359.5, 0, 0, 1"), "skew"},
      {"camera_matrix", Matrix(3, 3, "1000, 0, 1e5, 0, 1000, 359.5, 0, 0, 1"), "principal point"},
      {"camera_matrix", Matrix(3, 3, "1000, 0, 639.5, 0, 50, 359.5, 0, 0, 1"), "ten-fold"},
      {"distortion_coefficients", Matrix(1, 5, "1e6, 0, 0, 0, 0"), "magnifies"},
      {"distortion_coefficients", Matrix(1, 5, "-0.9, 0, 0, 0, 0"), "one to one"},
      {"translation_vector", Matrix(3, 1, "0, 0, 1e7"), "1 km"},
      {"image_width", "1e300", "outside"},
      {"image_width", "100000", "32768"},
  };
  int i = 0;
  for (const Case& c : cases) {
    auto keys = GoodKeys();
    keys[c.key] = c.value;
    const std::string path = Write("implausible" + std::to_string(i++) + ".yml", OneCamera(keys));
    SCOPED_TRACE(c.value);
    ExpectRejected([&] { LoadCamera(path); }, path, c.key, c.what);
  }
  // A strong but real barrel distortion (a wide-angle lens) is accepted.
  auto keys = GoodKeys();
  keys["distortion_coefficients"] = Matrix(1, 5, "-0.35, 0.12, 0.001, -0.001, -0.02");
  EXPECT_NO_THROW(LoadCamera(Write("wide.yml", OneCamera(keys))));
}

// A write that cannot complete is an error naming the file, never a
// success over a full disk.
TEST_F(CalibrationFileTest, FailedWritesAreErrors) {
  const std::vector<Camera> rig = test::PaperRig();
  ExpectRejected([&] { SaveRig("/dev/full", rig); }, "/dev/full", "", "cannot be written");
  ExpectRejected([&] { SaveCamera("/dev/full", rig[0]); }, "/dev/full", "", "cannot be written");
  const std::string nowhere = dir_ + "/no-such-folder/rig.yml";
  ExpectRejected([&] { SaveRig(nowhere, rig); }, nowhere, "", "cannot be written");
}

// OpenCV's YAML parser throws a std::length_error on this malformed map
// (found by the calibration fuzz target): a CalibrationError naming the file.
TEST_F(CalibrationFileTest, ParserFailuresNameTheFile) {
  auto keys = GoodKeys();
  keys["camera_matrix"] =
      "!!opencv-matrix\n   rows: 3\n   :loc3 s\n   dt: d\n"
      "   data: [ 1000., 0., 639.5, 0., 1001., 359.5, 0., 0., 1. ]";
  const std::string path = Write("mangled.yml", OneCamera(keys));
  try {
    LoadCamera(path);
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a CalibrationError: " << e.what();
  }
}

}  // namespace
}  // namespace mcv
