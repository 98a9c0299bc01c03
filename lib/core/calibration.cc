// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "core/calibration.h"

#include <opencv2/core/persistence.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

namespace mcv {

namespace {

std::string Message(const std::string& file, const std::string& key, const std::string& what) {
  std::ostringstream out;
  out << file;
  if (!key.empty()) out << ": key '" << key << "'";
  out << ": " << what;
  return out.str();
}

// Limits of what can be a camera of a belt rig (ValidateCamera).
constexpr int kMaxImageSide = 32768;          // px
constexpr double kMinFieldOfView = 0.01;      // rad across the larger image side (0.57 deg)
constexpr double kMaxCentreDistanceMm = 1e6;  // a camera within 1 km of the world origin

std::string Num(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

bool AllFinite(const cv::Mat& m) {
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (!std::isfinite(m.at<double>(r, c))) return false;
  return true;
}

cv::Mat ReadMatrix(const cv::FileNode& parent, const std::string& key, const std::string& file,
                   const std::string& prefix, int rows, int cols) {
  const cv::FileNode node = parent[key];
  if (node.empty() || node.isNone()) {
    throw CalibrationError(file, prefix + key, "missing");
  }
  // OpenCV sizes the matrix from rows and cols before it reads the data, and
  // reads a rows or cols that is not a number as INT_MAX (a 16 GB matrix):
  // both are checked first. No key of a camera holds more than 14 values.
  constexpr int kMaxSide = 16;
  if (node.isMap()) {
    const cv::FileNode r = node["rows"], c = node["cols"], data = node["data"];
    if (!r.isInt() || !c.isInt())
      throw CalibrationError(file, prefix + key,
                             "is not a matrix (rows and cols must be whole numbers)");
    const int nr = static_cast<int>(r), nc = static_cast<int>(c);
    if (nr < 1 || nc < 1 || nr > kMaxSide || nc > kMaxSide)
      throw CalibrationError(file, prefix + key,
                             "is " + std::to_string(nr) + "x" + std::to_string(nc) +
                                 ": no calibration matrix has sides outside 1 .. 16");
    if (!data.isSeq() || data.size() != static_cast<size_t>(nr) * static_cast<size_t>(nc))
      throw CalibrationError(file, prefix + key,
                             "is not a matrix (its data must hold rows x cols = " +
                                 std::to_string(nr * nc) + " values)");
  } else if (node.isSeq() && node.size() > static_cast<size_t>(kMaxSide * kMaxSide)) {
    throw CalibrationError(
        file, prefix + key,
        "holds " + std::to_string(node.size()) + " values: more than any calibration matrix");
  }
  cv::Mat m;
  try {
    if (node.isSeq()) {
      // A plain YAML list of numbers is accepted as a row-major matrix.
      std::vector<double> values;
      node >> values;
      m = cv::Mat(values, true).reshape(1, 1);
    } else {
      node >> m;
    }
  } catch (const cv::Exception&) {
    throw CalibrationError(file, prefix + key, "is not a matrix");
  }
  if (m.empty()) throw CalibrationError(file, prefix + key, "is not a matrix");
  m.convertTo(m, CV_64F);
  if (rows > 0 && cols > 0) {
    if (m.total() != static_cast<size_t>(rows * cols) ||
        !((m.rows == rows && m.cols == cols) || m.rows == 1 || m.cols == 1)) {
      std::ostringstream what;
      what << "has shape " << m.rows << "x" << m.cols << ", expected " << rows << "x" << cols;
      throw CalibrationError(file, prefix + key, what.str());
    }
    m = m.reshape(1, rows);
  }
  if (!AllFinite(m)) throw CalibrationError(file, prefix + key, "holds a value that is not finite");
  return m;
}

int ReadInt(const cv::FileNode& parent, const std::string& key, const std::string& file,
            const std::string& prefix) {
  const cv::FileNode node = parent[key];
  if (node.empty() || node.isNone()) throw CalibrationError(file, prefix + key, "missing");
  if (!node.isInt() && !node.isReal())
    throw CalibrationError(file, prefix + key, "is not a number");
  const double v = node.real();
  if (v != std::floor(v)) throw CalibrationError(file, prefix + key, "is not a whole number");
  if (!(v >= -kMaxImageSide && v <= kMaxImageSide)) {
    std::ostringstream what;
    what << "is " << v << ", outside -" << kMaxImageSide << " .. " << kMaxImageSide;
    throw CalibrationError(file, prefix + key, what.str());
  }
  return static_cast<int>(v);
}

// Why the camera's distortion cannot be a lens over its image, or empty.
// Along rays from the principal point to points of the image's border, the
// undistorted (ideal) position is found (Camera::Undistort) and the model
// followed outwards from the centre: distorting it must give back the border
// point, move outwards all the way, keep the image's orientation, and
// magnify no more than twenty-fold nor shrink more than twenty-fold.
std::string DistortionProblem(const Camera& cam) {
  const cv::Matx33d K_inv = cam.K.inv();
  auto normalized = [&K_inv](double u, double v) {
    const cv::Vec3d x = K_inv * cv::Vec3d(u, v, 1);
    return cv::Point2d(x[0] / x[2], x[1] / x[2]);
  };
  const double w = cam.width - 1, h = cam.height - 1;
  const double fx = cam.K(0, 0);
  std::vector<cv::Point2d> border;
  constexpr int kPerSide = 8;
  for (int i = 0; i <= kPerSide; ++i) {
    const double a = double(i) / kPerSide;
    border.push_back({a * w, 0});
    border.push_back({a * w, h});
    border.push_back({0, a * h});
    border.push_back({w, a * h});
  }
  for (const cv::Point2d& px : border) {
    const cv::Point2d target = normalized(px.x, px.y);
    const cv::Point2d ideal = cam.Undistort(target);
    const cv::Point2d back = cam.Distort(ideal);
    if (!std::isfinite(ideal.x) || !std::isfinite(ideal.y) ||
        !(cv::norm(back - target) * fx < 0.01)) {
      std::ostringstream what;
      what << "does not map the image one to one: no ideal point distorts to pixel (" << px.x
           << ", " << px.y << ")";
      return what.str();
    }
    double prev_r = 0;
    constexpr int kSteps = 48;
    for (int k = 1; k <= kSteps; ++k) {
      const double s = double(k) / kSteps;
      const cv::Point2d x = s * ideal;
      const cv::Point2d d = cam.Distort(x);
      const double r = cv::norm(d - cam.Distort(cv::Point2d(0, 0)));
      // The Jacobian of the model at x, by central differences.
      const double e = 1e-6 * std::max(1e-3, cv::norm(ideal));
      const cv::Point2d dx = (cam.Distort(x + cv::Point2d(e, 0)) -
                              cam.Distort(x - cv::Point2d(e, 0))) /
                             (2 * e);
      const cv::Point2d dy = (cam.Distort(x + cv::Point2d(0, e)) -
                              cam.Distort(x - cv::Point2d(0, e))) /
                             (2 * e);
      const double det = dx.x * dy.y - dx.y * dy.x;
      std::ostringstream where;
      where << " on the way to pixel (" << px.x << ", " << px.y << ")";
      if (!(det > 0)) return "folds the image over (the lens model turns back)" + where.str();
      const double scale = std::sqrt(det);
      if (scale > 20 || scale < 1.0 / 20) {
        std::ostringstream what;
        what << "magnifies the image " << scale << "-fold" << where.str()
             << " (a lens does not: at most twenty-fold either way)";
        return what.str();
      }
      if (!(r > prev_r)) return "moves points back towards the image centre" + where.str();
      prev_r = r;
    }
  }
  return "";
}

// Validation behind ValidateCamera; `name` gives the key as the user wrote
// it: the file key with the rig file's camera map ("camera_2.rotation_matrix"),
// or the element's inline property ("rotation").
using KeyName = std::function<std::string(const std::string& file_key)>;

// Values that are numbers but cannot be a camera: each one refused names
// its key and value. The distortion model must map the image one to one
// (no fold, no point where the lens would magnify or shrink the image
// twenty-fold), or every ray the estimator follows is a guess.
void ValidatePlausible(const Camera& cam, const std::string& source, const KeyName& name) {
  if (cam.width > kMaxImageSide || cam.height > kMaxImageSide)
    throw CalibrationError(source, name(cam.width > kMaxImageSide ? "image_width" : "image_height"),
                           "is larger than " + std::to_string(kMaxImageSide) + " px");
  const double side = std::max(cam.width, cam.height);
  const double fx = cam.K(0, 0), fy = cam.K(1, 1), skew = cam.K(0, 1);
  const double f_max = side / (2 * std::tan(kMinFieldOfView / 2));
  for (double f : {fx, fy})
    if (f > f_max)
      throw CalibrationError(source, name("camera_matrix"),
                             "focal length " + Num(f) + " px is not a camera's: a " +
                                 std::to_string(static_cast<int>(side)) +
                                 " px image would see less than 0.57 degrees (at most " +
                                 Num(f_max) + " px)");
  if (fx / fy > 10 || fy / fx > 10)
    throw CalibrationError(source, name("camera_matrix"),
                           "focal lengths fx = " + Num(fx) + " and fy = " + Num(fy) +
                               " px differ more than ten-fold (pixels are not that oblong)");
  if (!(std::abs(skew) <= fx))
    throw CalibrationError(source, name("camera_matrix"),
                           "skew " + Num(skew) + " is larger than the focal length fx = " +
                               Num(fx) + " (image axes less than 45 degrees apart)");
  const double cx = cam.K(0, 2), cy = cam.K(1, 2);
  if (!(cx >= -cam.width && cx <= 2.0 * cam.width) ||
      !(cy >= -cam.height && cy <= 2.0 * cam.height))
    throw CalibrationError(source, name("camera_matrix"),
                           "principal point (" + Num(cx) + ", " + Num(cy) +
                               ") px lies more than an image away from the " +
                               std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                               " image");
  const cv::Vec3d centre = cam.Centre();
  if (!(cv::norm(centre) <= kMaxCentreDistanceMm))
    throw CalibrationError(
        source, name("translation_vector"),
        "puts the camera " + Num(cv::norm(centre)) + " mm from the world origin (at most 1 km)");
  if (cam.HasDistortion()) {
    const std::string bad = DistortionProblem(cam);
    if (!bad.empty()) throw CalibrationError(source, name("distortion_coefficients"), bad);
  }
}

// size_known false: the image size is not known yet (inline calibration
// before caps); the checks that need it wait for ValidateInlineCamera.
void ValidateKeys(const Camera& cam, const std::string& source, const KeyName& name,
                  bool size_known = true) {
  if (size_known && cam.width <= 0)
    throw CalibrationError(source, name("image_width"), "must be positive");
  if (size_known && cam.height <= 0)
    throw CalibrationError(source, name("image_height"), "must be positive");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(cam.K(r, c)))
        throw CalibrationError(source, name("camera_matrix"), "holds a value that is not finite");
      if (!std::isfinite(cam.R(r, c)))
        throw CalibrationError(source, name("rotation_matrix"), "holds a value that is not finite");
    }
  if (!(cam.K(0, 0) > 0) || !(cam.K(1, 1) > 0))
    throw CalibrationError(source, name("camera_matrix"), "focal lengths fx, fy must be positive");
  if (cam.K(1, 0) != 0 || cam.K(2, 0) != 0 || cam.K(2, 1) != 0 || cam.K(2, 2) != 1)
    throw CalibrationError(source, name("camera_matrix"),
                           "must be upper triangular with a last row of 0 0 1");
  const size_t n = cam.distortion.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
    throw CalibrationError(
        source, name("distortion_coefficients"),
        "has " + std::to_string(n) + " coefficients; OpenCV's model takes 4, 5, 8, 12 or 14");
  for (double c : cam.distortion)
    if (!std::isfinite(c))
      throw CalibrationError(source, name("distortion_coefficients"),
                             "holds a value that is not finite");
  const cv::Matx33d should_be_eye = cam.R * cam.R.t();
  double worst = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(should_be_eye(r, c) - (r == c ? 1.0 : 0.0)));
  if (worst > 1e-6) {
    std::ostringstream what;
    what << "is not orthonormal (R R^T differs from the identity by " << worst << ")";
    throw CalibrationError(source, name("rotation_matrix"), what.str());
  }
  if (cv::determinant(cam.R) < 0)
    throw CalibrationError(source, name("rotation_matrix"), "is a reflection (determinant -1)");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(cam.t[i]))
      throw CalibrationError(source, name("translation_vector"),
                             "holds a value that is not finite");
  if (size_known) ValidatePlausible(cam, source, name);
}

// The element's inline property names for the file's keys.
std::string InlineKeyName(const std::string& key) {
  if (key == "camera_matrix") return "camera-matrix";
  if (key == "distortion_coefficients") return "distortion";
  if (key == "rotation_matrix") return "rotation";
  if (key == "translation_vector") return "translation";
  return key;
}

void ValidateKeys(const Camera& cam, const std::string& source, const std::string& prefix) {
  ValidateKeys(cam, source, [&prefix](const std::string& key) { return prefix + key; });
}

// The two spellings of a camera's pose keys (calibration.h): this project's,
// and the development data's gt_cameras*.yml.
struct PoseKeys {
  const char* rotation;     // 3x3, world to camera
  const char* translation;  // 3x1, mm
};
constexpr PoseKeys kOurPoseKeys = {"rotation_matrix", "translation_vector"};
constexpr PoseKeys kDevPoseKeys = {"R", "t"};

bool Has(const cv::FileNode& map, const char* key) {
  const cv::FileNode node = map[key];
  return !node.empty() && !node.isNone();
}

// The spelling a camera map uses. A map that gives one key both ways, or
// mixes the spellings, is refused naming the key: which of two rotations
// was meant cannot be guessed.
const PoseKeys& PoseSpelling(const cv::FileNode& node, const std::string& file,
                             const std::string& prefix) {
  const bool our_r = Has(node, kOurPoseKeys.rotation), our_t = Has(node, kOurPoseKeys.translation);
  const bool dev_r = Has(node, kDevPoseKeys.rotation), dev_t = Has(node, kDevPoseKeys.translation);
  const std::string one_way =
      ": a camera's pose is spelled rotation_matrix and translation_vector, or R and t";
  const struct {
    bool refused;
    const char* key;
    const char* what;
  } clashes[] = {
      {our_r && dev_r, kDevPoseKeys.rotation, "is given besides rotation_matrix"},
      {our_t && dev_t, kDevPoseKeys.translation, "is given besides translation_vector"},
      {dev_r && our_t, kDevPoseKeys.rotation, "comes with translation_vector, not t"},
      {our_r && dev_t, kDevPoseKeys.translation, "comes with rotation_matrix, not R"},
  };
  for (const auto& clash : clashes)
    if (clash.refused) throw CalibrationError(file, prefix + clash.key, clash.what + one_way);
  return dev_r || dev_t ? kDevPoseKeys : kOurPoseKeys;
}

Camera ReadCamera(const cv::FileNode& node, const std::string& file, const std::string& prefix) {
  const PoseKeys& pose = PoseSpelling(node, file, prefix);
  Camera cam;
  cam.width = ReadInt(node, "image_width", file, prefix);
  cam.height = ReadInt(node, "image_height", file, prefix);
  const cv::Mat K = ReadMatrix(node, "camera_matrix", file, prefix, 3, 3);
  cam.K = cv::Matx33d(K.ptr<double>());
  const cv::Mat d = ReadMatrix(node, "distortion_coefficients", file, prefix, 0, 0);
  if (d.rows != 1 && d.cols != 1)
    throw CalibrationError(file, prefix + "distortion_coefficients",
                           "must be a 1xN row of coefficients");
  cam.distortion.assign(d.begin<double>(), d.end<double>());
  const cv::Mat R = ReadMatrix(node, pose.rotation, file, prefix, 3, 3);
  cam.R = cv::Matx33d(R.ptr<double>());
  const cv::Mat t = ReadMatrix(node, pose.translation, file, prefix, 3, 1);
  cam.t = cv::Vec3d(t.ptr<double>());
  const cv::FileNode rms = node["rms_reprojection_error"];
  if (!rms.empty() && !rms.isNone()) {
    if (!rms.isReal() && !rms.isInt())
      throw CalibrationError(file, prefix + "rms_reprojection_error", "is not a number");
    cam.rms_reprojection_error = rms.real();
  }
  // Errors name the keys as the file spells them.
  ValidateKeys(cam, file, [&prefix, &pose](const std::string& key) {
    if (key == kOurPoseKeys.rotation) return prefix + pose.rotation;
    if (key == kOurPoseKeys.translation) return prefix + pose.translation;
    return prefix + key;
  });
  return cam;
}

void WriteCamera(cv::FileStorage& fs, const Camera& cam) {
  fs << "image_width" << cam.width;
  fs << "image_height" << cam.height;
  fs << "camera_matrix" << cv::Mat(cam.K);
  std::vector<double> d = cam.distortion;
  if (d.empty()) d.assign(5, 0.0);
  fs << "distortion_coefficients" << cv::Mat(d, true).reshape(1, 1);
  fs << "rotation_matrix" << cv::Mat(cam.R);
  fs << "translation_vector" << cv::Mat(cam.t);
  if (cam.rms_reprojection_error >= 0) fs << "rms_reprojection_error" << cam.rms_reprojection_error;
}

// The file's text, checked before OpenCV sees it: OpenCV's own messages for
// an empty or binary file are assertion texts. A UTF-8 byte order mark is
// dropped and Windows line ends are read as plain ones.
std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in.good())
    throw CalibrationError(path, "", "cannot be opened (no such file, or not readable)");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw CalibrationError(path, "", "cannot be read");
  std::string text = bytes.str();
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw CalibrationError(path, "",
                           "is empty: a calibration file is OpenCV FileStorage YAML, XML or JSON");
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0 || (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f')) {
      std::ostringstream what;
      what << "is not a text file (byte 0x" << std::hex << int(c) << std::dec << " at offset " << i
           << "): a calibration file is OpenCV FileStorage YAML, XML or JSON";
      throw CalibrationError(path, "", what.str());
    }
  }
  std::string plain;
  plain.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i)
    if (!(text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) plain += text[i];
  return plain;
}

// The format by content, as OpenCV decides it for text in memory.
const char* FormatName(const std::string& text) {
  const size_t at = text.find_first_not_of(" \t\r\n");
  if (text[at] == '<') return "XML";
  if (text[at] == '{') return "JSON";
  return "YAML";
}

// A key written twice in one map: OpenCV keeps the first and the other is
// silently lost, so a rig edited by hand could measure with a camera nobody
// meant. Refused, naming the key, in the file and in its camera maps (named
// <map_prefix>N).
void RefuseRepeatedKeys(const cv::FileNode& map, const std::string& file, const std::string& prefix,
                        const std::string& map_prefix) {
  std::vector<std::string> seen;
  for (cv::FileNodeIterator it = map.begin(); it != map.end(); ++it) {
    const cv::FileNode node = *it;
    const std::string key = node.name();
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw CalibrationError(file, prefix + key,
                             "appears more than once (each key may be given once)");
    seen.push_back(key);
    if (node.isMap() && prefix.empty() && key.compare(0, map_prefix.size(), map_prefix) == 0)
      RefuseRepeatedKeys(node, file, key + ".", map_prefix);
  }
}

bool IsGzip(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  return in.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

cv::FileStorage OpenRead(const std::string& path, const std::string& map_prefix = "camera_") {
  if (IsGzip(path)) {  // OpenCV reads compressed storage from the file itself
    cv::FileStorage fs;
    try {
      if (!fs.open(path, cv::FileStorage::READ) || !fs.isOpened())
        throw CalibrationError(path, "", "is not a readable compressed OpenCV FileStorage file");
    } catch (const cv::Exception& e) {
      throw CalibrationError(
          path, "", "is not a readable compressed OpenCV FileStorage file (" + e.err + ")");
    }
    if (!fs.root().isMap()) throw CalibrationError(path, "", "holds no map of calibration keys");
    RefuseRepeatedKeys(fs.root(), path, "", map_prefix);
    return fs;
  }
  const std::string text = ReadText(path);
  cv::FileStorage fs;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY) || !fs.isOpened())
      throw CalibrationError(
          path, "",
          std::string("is not an OpenCV FileStorage file (read as ") + FormatName(text) + ")");
  } catch (const cv::Exception& e) {
    throw CalibrationError(path, "",
                           std::string("is not a readable OpenCV FileStorage ") + FormatName(text) +
                               " file (" + e.err + ")");
  } catch (const CalibrationError&) {
    throw;
  } catch (const std::exception& e) {
    // OpenCV's parsers also fail with standard exceptions on some malformed text.
    throw CalibrationError(path, "",
                           std::string("is not a readable OpenCV FileStorage ") + FormatName(text) +
                               " file (" + e.what() + ")");
  }
  if (!fs.root().isMap()) throw CalibrationError(path, "", "holds no map of calibration keys");
  RefuseRepeatedKeys(fs.root(), path, "", map_prefix);
  return fs;
}

// Every byte reaches the file, or the error says which file could not be
// written: a calibration tool that reports success over a full disk would
// leave a line without its rig.
void WriteText(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f)
    throw CalibrationError(path, "", std::string("cannot be written: ") + std::strerror(errno));
  const size_t wrote = std::fwrite(text.data(), 1, text.size(), f);
  int err = wrote == text.size() ? 0 : errno;
  if (std::fflush(f) != 0 && !err) err = errno;
  if (std::fclose(f) != 0 && !err) err = errno;
  if (wrote != text.size() || err)
    throw CalibrationError(path, "",
                           std::string("cannot be written: ") + std::strerror(err ? err : EIO));
}

bool EndsWith(const std::string& path, const char* suffix) {
  const size_t n = std::strlen(suffix);
  if (path.size() < n) return false;
  std::string tail = path.substr(path.size() - n);
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == suffix;
}

// A storage in memory, in the format the file name asks for (.xml, .json,
// else YAML), for WriteText; compressed (.gz) storage is written by OpenCV
// to the file itself, and checked by reading it back (Finish).
cv::FileStorage OpenWrite(const std::string& path) {
  const bool gz = EndsWith(path, ".gz");
  const std::string name = gz ? path.substr(0, path.size() - 3) : path;
  int format = cv::FileStorage::FORMAT_YAML;
  if (EndsWith(name, ".xml")) format = cv::FileStorage::FORMAT_XML;
  if (EndsWith(name, ".json")) format = cv::FileStorage::FORMAT_JSON;
  cv::FileStorage fs;
  try {
    const bool opened = gz ? fs.open(path, cv::FileStorage::WRITE)
                           : fs.open(path,
                                     cv::FileStorage::WRITE | cv::FileStorage::MEMORY | format);
    if (!opened || !fs.isOpened()) throw CalibrationError(path, "", "cannot be written");
  } catch (const cv::Exception& e) {
    throw CalibrationError(path, "", "cannot be written (" + e.err + ")");
  }
  return fs;
}

// Ends a write begun by OpenWrite; `cameras` is how many the file must hold.
void FinishWrite(const std::string& path, cv::FileStorage& fs, size_t cameras, bool rig);

}  // namespace

CalibrationError::CalibrationError(const std::string& file, const std::string& key,
                                   const std::string& what)
    : std::runtime_error(Message(file, key, what)), file_(file), key_(key) {}

void ValidateCamera(const Camera& cam, const std::string& source) { ValidateKeys(cam, source, ""); }

static Camera LoadCameraUnguarded(const std::string& path);
static std::vector<Camera> LoadRigUnguarded(const std::string& path, const std::string& map_prefix);

namespace {

// Runs a reader, turning what OpenCV may throw while nodes are read into a
// CalibrationError that names the file.
template <typename Read>
auto Guarded(const std::string& path, const Read& read) -> decltype(read()) {
  try {
    return read();
  } catch (const CalibrationError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw CalibrationError(path, "", "cannot be read as a calibration file (" + e.err + ")");
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw CalibrationError(path, "",
                           std::string("cannot be read as a calibration file (") + e.what() + ")");
  }
}

}  // namespace

Camera LoadCamera(const std::string& path) {
  return Guarded(path, [&path] { return LoadCameraUnguarded(path); });
}

std::vector<Camera> LoadRig(const std::string& path) { return LoadRig(path, "camera_"); }

std::vector<Camera> LoadRig(const std::string& path, const std::string& map_prefix) {
  return Guarded(path, [&path, &map_prefix] { return LoadRigUnguarded(path, map_prefix); });
}

static Camera LoadCameraUnguarded(const std::string& path) {
  cv::FileStorage fs = OpenRead(path);
  const cv::FileNode root = fs.root();
  if (root["camera_matrix"].empty() && !root["camera_0"].empty())
    throw CalibrationError(path, "camera_matrix",
                           "missing: this is a rig file (camera_0, ...), not a one-camera file");
  return ReadCamera(root, path, "");
}

static std::vector<Camera> LoadRigUnguarded(const std::string& path,
                                            const std::string& map_prefix) {
  cv::FileStorage fs = OpenRead(path, map_prefix);
  const std::string& m = map_prefix;
  std::vector<Camera> cams;
  for (int i = 0;; ++i) {
    const std::string key = m + std::to_string(i);
    const cv::FileNode node = fs[key];
    if (node.empty() || node.isNone()) break;
    if (!node.isMap()) throw CalibrationError(path, key, "is not a map of calibration keys");
    cams.push_back(ReadCamera(node, path, key + "."));
  }
  if (cams.empty())
    throw CalibrationError(path, m + "0", "missing: a rig file holds " + m + "0, " + m + "1, ...");
  // A camera past a gap in the numbering would otherwise be dropped silently.
  const std::string missing = m + std::to_string(cams.size());
  for (const std::string& key : fs.root().keys()) {
    if (key.size() <= m.size() || key.compare(0, m.size(), m) != 0 ||
        key.find_first_not_of("0123456789", m.size()) != std::string::npos ||
        std::stoull(key.substr(m.size(), 18)) < cams.size())
      continue;
    throw CalibrationError(path, missing,
                           "missing, but the file holds " + key +
                               ": camera maps must be numbered " + m + "0, " + m +
                               "1, ... without gaps");
  }
  return cams;
}

void SaveCamera(const std::string& path, const Camera& camera) {
  ValidateCamera(camera, path);
  cv::FileStorage fs = OpenWrite(path);
  WriteCamera(fs, camera);
  FinishWrite(path, fs, 1, false);
}

void SaveRig(const std::string& path, const std::vector<Camera>& cameras) {
  // Every camera is checked before the file is opened, so a refused rig never
  // leaves a truncated file behind that loads as a smaller rig.
  for (size_t i = 0; i < cameras.size(); ++i)
    ValidateKeys(cameras[i], path, "camera_" + std::to_string(i) + ".");
  cv::FileStorage fs = OpenWrite(path);
  for (size_t i = 0; i < cameras.size(); ++i) {
    fs << ("camera_" + std::to_string(i)) << "{";
    WriteCamera(fs, cameras[i]);
    fs << "}";
  }
  FinishWrite(path, fs, cameras.size(), true);
}

namespace {

void FinishWrite(const std::string& path, cv::FileStorage& fs, size_t cameras, bool rig) {
  if (!EndsWith(path, ".gz")) {
    WriteText(path, fs.releaseAndGetString());
    return;
  }
  fs.release();
  size_t back = 0;
  try {
    back = rig ? LoadRig(path).size() : (LoadCamera(path), 1);
  } catch (const CalibrationError& e) {
    throw CalibrationError(path, "", std::string("was not written whole: ") + e.what());
  }
  if (back != cameras)
    throw CalibrationError(path, "",
                           "was not written whole: " + std::to_string(back) + " of " +
                               std::to_string(cameras) + " cameras read back");
}

}  // namespace

Camera CameraFromArrays(int width, int height, const std::vector<double>& camera_matrix,
                        const std::vector<double>& distortion, const std::vector<double>& rotation,
                        const std::vector<double>& translation, const std::string& source) {
  if (camera_matrix.size() != 9)
    throw CalibrationError(
        source, "camera-matrix",
        "needs 9 values (3x3, row-major), has " + std::to_string(camera_matrix.size()));
  if (rotation.size() != 9)
    throw CalibrationError(
        source, "rotation",
        "needs 9 values (3x3, row-major), has " + std::to_string(rotation.size()));
  if (translation.size() != 3)
    throw CalibrationError(source, "translation",
                           "needs 3 values (mm), has " + std::to_string(translation.size()));
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.K = cv::Matx33d(camera_matrix.data());
  cam.distortion = distortion;
  cam.R = cv::Matx33d(rotation.data());
  cam.t = cv::Vec3d(translation[0], translation[1], translation[2]);
  // Errors name the property that was set, as the count checks above do.
  ValidateKeys(cam, source, InlineKeyName, width > 0 && height > 0);
  return cam;
}

void ValidateInlineCamera(const Camera& camera, const std::string& source) {
  ValidateKeys(camera, source, InlineKeyName);
}

}  // namespace mcv
