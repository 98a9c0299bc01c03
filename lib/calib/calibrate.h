// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Zhang's-method calibration of one camera against the world frame
// (README, "Units and frames"): intrinsics from hand-held chessboard views (with outlier
// rejection), extrinsics from the board lying flat on the belt.
#pragma once

#include "calib/chessboard.h"
#include "core/camera.h"

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcv {

// A calibration step that cannot give a trustworthy camera: the message says
// what and, where it applies, which image.
class CalibrateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class DistortionModel {
  kNone,      // ideal pinhole (writes 5 zeros)
  kRadial,    // k1 k2
  kStandard,  // k1 k2 p1 p2 k3 (OpenCV's default)
  kRational,  // k1 k2 p1 p2 k3 k4 k5 k6
};
// "none", "radial", "standard", "rational"; throws std::invalid_argument.
DistortionModel ParseDistortionModel(const std::string& text);
const char* DistortionModelName(DistortionModel model);

struct IntrinsicOptions {
  DistortionModel model = DistortionModel::kStandard;
  // Fewer usable views than this is an error: a handful of views leaves the
  // focal length and principal point poorly constrained.
  int min_images = 6;
  // A view is an outlier when its RMS error exceeds both outlier_ratio times
  // the median of all views and outlier_floor_px (noise-level differences
  // between good views are never outliers).
  double outlier_ratio = 3.0;
  double outlier_floor_px = 0.5;
};

// One hand-held board view as it went through the calibration.
struct ViewReport {
  std::string name;  // file name, for messages
  bool found = false;
  bool used = false;
  double rms_px = -1;  // reprojection RMS in the final calibration (or when rejected)
  std::string reason;  // why left out
  Detection detection;
};

struct IntrinsicResult {
  cv::Size image_size;
  cv::Matx33d K = cv::Matx33d::eye();
  std::vector<double> distortion;  // 5 or 8 coefficients
  double rms_px = -1;              // over all corners of the used views
  int used = 0;
  std::vector<ViewReport> views;  // every input view, in input order
  int rounds = 0;                 // calibrations run (1 + outliers removed)
};

// A board view given to CalibrateIntrinsics: name and detection.
struct BoardView {
  std::string name;
  Detection detection;
};

// Calibrates from the views where a board was found, leaving out outliers
// one at a time (worst first) and redoing the calibration without them.
// Throws CalibrateError when fewer than options.min_images views remain,
// with how many were usable and why the rest were left out.
IntrinsicResult CalibrateIntrinsics(const std::vector<BoardView>& views, const BoardSpec& board,
                                    cv::Size image_size, const IntrinsicOptions& options = {});

struct ExtrinsicResult {
  cv::Matx33d R = cv::Matx33d::eye();  // cam_from_world
  cv::Vec3d t;
  double rms_px = -1;  // reprojection RMS of the flat view
  Detection detection;
};

// The world frame from the board lying flat on the belt: solvePnP with the
// intrinsics. Throws CalibrateError when the orientation of the board cannot
// be settled or the camera would sit below the belt.
ExtrinsicResult EstimateWorldFrame(const Detection& flat, const BoardSpec& board,
                                   const cv::Matx33d& K, const std::vector<double>& distortion,
                                   const std::string& name);

// RMS distance in pixels between the corners and the board's corners
// projected by the camera.
double ReprojectionRms(const Camera& camera, const BoardSpec& board,
                       const std::vector<cv::Point2f>& corners);

// Progress lines for the terminal; may be empty.
using ProgressFn = std::function<void(const std::string&)>;

struct CameraInputs {
  std::string label;  // e.g. "cam0", for messages
  std::vector<std::string> intrinsic_files;
  std::string extrinsic_file;
};

struct CameraCalibration {
  Camera camera;  // rms_reprojection_error = the intrinsic RMS
  IntrinsicResult intrinsics;
  ExtrinsicResult extrinsics;
  std::vector<cv::Mat> images;  // the intrinsic images, kept only when asked (annotation)
  cv::Mat extrinsic_image;
};

// The whole of one camera: reads the images (a file OpenCV cannot read is an
// error naming it; so is an image of another size), detects, calibrates,
// finds the world frame. keep_images keeps the images for annotation.
CameraCalibration CalibrateCameraFromFiles(const CameraInputs& inputs, const BoardSpec& board,
                                           const IntrinsicOptions& options,
                                           const ProgressFn& progress, bool keep_images = false);

// Annotation for a person checking the result: the detected corners (first
// corner ringed), and for a calibrated camera the world axes drawn on the
// belt from the origin, x red, y green, z blue, `axis_mm` long.
cv::Mat AnnotateCorners(const cv::Mat& image, const BoardSpec& board, const Detection& detection);
cv::Mat AnnotateWorldAxes(const cv::Mat& image, const BoardSpec& board, const Detection& detection,
                          const Camera& camera, double axis_mm);

}  // namespace mcv
