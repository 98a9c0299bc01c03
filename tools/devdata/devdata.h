// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The development data (a folder such as data/dev; its README describes it):
// the true cameras of gt_cameras.yml and gt_cameras_seq.yml, the scenes of
// ground_truth.json, the moving-belt sequence of seq_ground_truth.json, and
// where their images lie. One reader for the tools and tests that use it;
// not product code (lib/ knows nothing of it). Lengths are millimetres.
// Every error is a DevDataError naming the file and, where there is one,
// the key; the cameras' errors are lib's CalibrationError.
#pragma once

#include "core/camera.h"

#include <opencv2/core.hpp>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcv::devdata {

class DevDataError : public std::runtime_error {
 public:
  DevDataError(const std::string& file, const std::string& key, const std::string& what);
};

// The folder MCV_DEV_DATA names, or "" when it is not set.
std::string DirFromEnv();

// One camera of gt_cameras*.yml: the map camN with its name.
struct DevCamera {
  std::string key;   // "cam2"
  std::string name;  // "north" (the key when the map has no name)
  int index = -1;    // N of camN: the calibration tool's camera_N
  Camera camera;
  // "cam2_north": how the images of this camera are named.
  std::string FileName() const { return key + "_" + name; }
};

// The cameras cam0, cam1, ... of a gt_cameras*.yml file, read and validated
// by lib's LoadRig (R and t spell the pose).
std::vector<Camera> LoadCameras(const std::string& file);
std::vector<DevCamera> LoadNamedCameras(const std::string& file);

// "static/s01_ball_a/rgb_cam2_north.png" -> "cam2" (or "" when it names no camera).
std::string CameraKeyOf(const std::string& path);

// A scene of ground_truth.json: an entry, of any top-level list, with images
// and masks (paths relative to the data folder, one per view).
struct DevScene {
  std::string id, object, list;  // list: "static_scenes"
  bool has_volume = false;       // a single exact volume_mm3
  double exact_mm3 = 0;
  double hull_mm3 = 0, hull_err_mm3 = 0;                // 0 when the file has no dense hull
  std::vector<std::string> images, masks, backgrounds;  // backgrounds: as listed, often none
  std::vector<int> mask_pixels;                         // as listed, often none
};

// Every scene of DIR/ground_truth.json, in the file's order. A scene whose
// images and masks differ in number is refused naming it.
std::vector<DevScene> LoadScenes(const std::string& dir);
// The scene `id` of DIR/ground_truth.json; refused naming the file when absent.
DevScene FindScene(const std::string& dir, const std::string& id);

// The empty belt behind image `i` of a scene: its listed background, else
// background/<the image's file name without "rgb_">. Relative to the folder.
std::string BackgroundOf(const DevScene& scene, size_t i);

// The chessboard of the calibration images (board of DIR/ground_truth.json).
struct DevBoard {
  int cols = 0, rows = 0;  // inner corners
  double square_mm = 0;
};
DevBoard LoadBoard(const std::string& dir);

// The first sequence of DIR/seq_ground_truth.json.
struct DevSequence {
  struct Object {
    std::string object;  // "egg"
    int index = 0;
    double volume_mm3 = 0;
  };
  std::string id;
  int frames = 0;
  double fps = 0;
  std::vector<Object> objects;
  std::vector<std::map<int, cv::Vec3d>> position;  // per object: frame -> t (mm)
};
DevSequence LoadSequence(const std::string& dir);

// Where a sequence's frames lie: DIR/seq/<id>/<camera>/frame_NNN.jpg, its
// label masks DIR/seq/<id>/mask_<camera>/frame_NNN.png, and the empty belt
// DIR/background_seq/<camera>.jpg; camera as DevCamera::FileName().
std::string SequenceFrame(const std::string& dir, const std::string& id, const std::string& camera,
                          int frame);
std::string SequenceMask(const std::string& dir, const std::string& id, const std::string& camera,
                         int frame);
std::string SequenceBackground(const std::string& dir, const std::string& camera);

}  // namespace mcv::devdata
