#include "core/calibration.h"

#include <opencv2/core/persistence.hpp>

#include <cmath>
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
  if (!node.isInt() && !node.isReal()) throw CalibrationError(file, prefix + key, "is not a number");
  const double v = node.real();
  if (v != std::floor(v)) throw CalibrationError(file, prefix + key, "is not a whole number");
  return static_cast<int>(v);
}

// Validation behind ValidateCamera; `name` gives the key as the user wrote
// it: the file key with the rig file's camera map ("camera_2.rotation_matrix"),
// or the element's inline property ("rotation").
using KeyName = std::function<std::string(const std::string& file_key)>;

void ValidateKeys(const Camera& cam, const std::string& source, const KeyName& name) {
  if (cam.width <= 0) throw CalibrationError(source, name("image_width"), "must be positive");
  if (cam.height <= 0) throw CalibrationError(source, name("image_height"), "must be positive");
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
    throw CalibrationError(source, name("distortion_coefficients"),
                           "has " + std::to_string(n) +
                               " coefficients; OpenCV's model takes 4, 5, 8, 12 or 14");
  for (double c : cam.distortion)
    if (!std::isfinite(c))
      throw CalibrationError(source, name("distortion_coefficients"), "holds a value that is not finite");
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
      throw CalibrationError(source, name("translation_vector"), "holds a value that is not finite");
}

void ValidateKeys(const Camera& cam, const std::string& source, const std::string& prefix) {
  ValidateKeys(cam, source, [&prefix](const std::string& key) { return prefix + key; });
}

Camera ReadCamera(const cv::FileNode& node, const std::string& file, const std::string& prefix) {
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
  const cv::Mat R = ReadMatrix(node, "rotation_matrix", file, prefix, 3, 3);
  cam.R = cv::Matx33d(R.ptr<double>());
  const cv::Mat t = ReadMatrix(node, "translation_vector", file, prefix, 3, 1);
  cam.t = cv::Vec3d(t.ptr<double>());
  const cv::FileNode rms = node["rms_reprojection_error"];
  if (!rms.empty() && !rms.isNone()) {
    if (!rms.isReal() && !rms.isInt())
      throw CalibrationError(file, prefix + "rms_reprojection_error", "is not a number");
    cam.rms_reprojection_error = rms.real();
  }
  ValidateKeys(cam, file, prefix);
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

cv::FileStorage OpenRead(const std::string& path) {
  if (!std::ifstream(path).good())
    throw CalibrationError(path, "", "cannot be opened (no such file, or not readable)");
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ) || !fs.isOpened())
      throw CalibrationError(path, "", "cannot be opened or is not an OpenCV FileStorage file");
  } catch (const cv::Exception& e) {
    throw CalibrationError(path, "", "is not a readable calibration file (" + e.msg + ")");
  }
  return fs;
}

cv::FileStorage OpenWrite(const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE) || !fs.isOpened())
      throw CalibrationError(path, "", "cannot be written");
  } catch (const cv::Exception& e) {
    throw CalibrationError(path, "", "cannot be written (" + e.msg + ")");
  }
  return fs;
}

}  // namespace

CalibrationError::CalibrationError(const std::string& file, const std::string& key,
                                   const std::string& what)
    : std::runtime_error(Message(file, key, what)), file_(file), key_(key) {}

void ValidateCamera(const Camera& cam, const std::string& source) {
  ValidateKeys(cam, source, "");
}

Camera LoadCamera(const std::string& path) {
  cv::FileStorage fs = OpenRead(path);
  const cv::FileNode root = fs.root();
  if (root["camera_matrix"].empty() && !root["camera_0"].empty())
    throw CalibrationError(path, "camera_matrix",
                           "missing: this is a rig file (camera_0, ...), not a one-camera file");
  return ReadCamera(root, path, "");
}

std::vector<Camera> LoadRig(const std::string& path) {
  cv::FileStorage fs = OpenRead(path);
  std::vector<Camera> cams;
  for (int i = 0;; ++i) {
    const std::string key = "camera_" + std::to_string(i);
    const cv::FileNode node = fs[key];
    if (node.empty() || node.isNone()) break;
    if (!node.isMap()) throw CalibrationError(path, key, "is not a map of calibration keys");
    cams.push_back(ReadCamera(node, path, key + "."));
  }
  if (cams.empty()) throw CalibrationError(path, "camera_0", "missing: a rig file holds camera_0, camera_1, ...");
  // A camera past a gap in the numbering would otherwise be dropped silently.
  const std::string missing = "camera_" + std::to_string(cams.size());
  for (const std::string& key : fs.root().keys()) {
    if (key.size() <= 7 || key.compare(0, 7, "camera_") != 0 ||
        key.find_first_not_of("0123456789", 7) != std::string::npos ||
        std::stoull(key.substr(7, 18)) < cams.size())
      continue;
    throw CalibrationError(path, missing,
                           "missing, but the file holds " + key +
                               ": camera maps must be numbered camera_0, camera_1, ... without gaps");
  }
  return cams;
}

void SaveCamera(const std::string& path, const Camera& camera) {
  ValidateCamera(camera, path);
  cv::FileStorage fs = OpenWrite(path);
  WriteCamera(fs, camera);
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
}

Camera CameraFromArrays(int width, int height, const std::vector<double>& camera_matrix,
                        const std::vector<double>& distortion,
                        const std::vector<double>& rotation,
                        const std::vector<double>& translation, const std::string& source) {
  if (camera_matrix.size() != 9)
    throw CalibrationError(source, "camera-matrix",
                           "needs 9 values (3x3, row-major), has " + std::to_string(camera_matrix.size()));
  if (rotation.size() != 9)
    throw CalibrationError(source, "rotation",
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
  ValidateKeys(cam, source, [](const std::string& key) -> std::string {
    if (key == "camera_matrix") return "camera-matrix";
    if (key == "distortion_coefficients") return "distortion";
    if (key == "rotation_matrix") return "rotation";
    if (key == "translation_vector") return "translation";
    return key;
  });
  return cam;
}

}  // namespace mcv
