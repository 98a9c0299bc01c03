// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Calibration files (docs/CALIBRATION.md): one camera per file, or a rig
// file holding camera_0, camera_1, ... maps of the same keys. A camera's pose
// is spelled rotation_matrix and translation_vector (world to camera, mm),
// or R and t as the development data's gt_cameras*.yml spell it; one camera
// spells both keys the same way. Read and written through cv::FileStorage
// (YAML, or XML/JSON: read by content, written by file name). A file that
// is empty, binary, or repeats a key is refused, naming the file and key;
// writes are checked to the last byte.
#pragma once

#include "core/camera.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace mcv {

// Every failure names the file and, where there is one, the key.
class CalibrationError : public std::runtime_error {
 public:
  CalibrationError(const std::string& file, const std::string& key, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

// Checks a camera for use: image size positive, focal lengths positive,
// rotation orthonormal with det +1, distortion of a length OpenCV knows
// (0, 4, 5, 8, 12 or 14), all values finite; and values that can be a
// camera: image sides up to 32768 px, a field of view of at least 0.57
// degrees, fx and fy within ten-fold of each other, |skew| <= fx, the
// principal point within an image of the image, the camera within 1 km of
// the world origin, and a distortion that maps the image one to one
// (never folding over, moving outwards from the centre, magnifying or
// shrinking at most twenty-fold). Throws CalibrationError with `source` as
// the file name.
void ValidateCamera(const Camera& camera, const std::string& source);

Camera LoadCamera(const std::string& path);
std::vector<Camera> LoadRig(const std::string& path);
// The cameras of a file whose camera maps are named <map_prefix>0,
// <map_prefix>1, ... without gaps: LoadRig(path) is LoadRig(path, "camera_");
// the development data's gt_cameras.yml holds cam0, cam1, ... Keys that are
// no camera's (a map's name, camera_centre; the file's units) are ignored.
std::vector<Camera> LoadRig(const std::string& path, const std::string& map_prefix);

void SaveCamera(const std::string& path, const Camera& camera);
void SaveRig(const std::string& path, const std::vector<Camera>& cameras);

// A camera from inline values (the element's camera-matrix, distortion,
// rotation and translation pad properties), validated like a file. A width
// or height of 0 means the image size is not known yet (it comes from the
// caps): the checks that need it are left to ValidateInlineCamera, called
// once the size is set.
Camera CameraFromArrays(int width, int height, const std::vector<double>& camera_matrix,
                        const std::vector<double>& distortion, const std::vector<double>& rotation,
                        const std::vector<double>& translation, const std::string& source);
void ValidateInlineCamera(const Camera& camera, const std::string& source);

}  // namespace mcv
