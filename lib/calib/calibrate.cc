// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "calib/calibrate.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace mcv {

DistortionModel ParseDistortionModel(const std::string& text) {
  if (text == "none") return DistortionModel::kNone;
  if (text == "radial") return DistortionModel::kRadial;
  if (text == "standard") return DistortionModel::kStandard;
  if (text == "rational") return DistortionModel::kRational;
  throw std::invalid_argument("distortion model '" + text +
                              "': expected none, radial, standard or rational");
}

const char* DistortionModelName(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone: return "none";
    case DistortionModel::kRadial: return "radial";
    case DistortionModel::kStandard: return "standard";
    case DistortionModel::kRational: return "rational";
  }
  return "?";
}

namespace {

int CalibrationFlags(DistortionModel model) {
  switch (model) {
    case DistortionModel::kNone:
      return cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
    case DistortionModel::kRadial: return cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
    case DistortionModel::kStandard: return 0;
    case DistortionModel::kRational: return cv::CALIB_RATIONAL_MODEL;
  }
  return 0;
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ViewRms(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image,
               const cv::Mat& rvec, const cv::Mat& tvec, const cv::Mat& K, const cv::Mat& dist) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, K, dist, projected);
  double sum = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const cv::Point2f d = projected[i] - image[i];
    sum += static_cast<double>(d.x) * d.x + static_cast<double>(d.y) * d.y;
  }
  return std::sqrt(sum / image.size());
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

IntrinsicResult CalibrateIntrinsics(const std::vector<BoardView>& views, const BoardSpec& board,
                                    cv::Size image_size, const IntrinsicOptions& options) {
  const std::string problem = board.Problem();
  if (!problem.empty()) throw CalibrateError(problem);
  IntrinsicResult result;
  result.image_size = image_size;
  for (const BoardView& v : views) {
    ViewReport report;
    report.name = v.name;
    report.detection = v.detection;
    report.found = v.detection.found;
    report.used = report.found;
    if (!report.found)
      report.reason = v.detection.note.empty() ? "board not found" : v.detection.note;
    result.views.push_back(std::move(report));
  }
  const std::vector<cv::Point3f> object = board.ObjectPoints();
  const int flags = CalibrationFlags(options.model);
  const int min_images = std::max(options.min_images, 3);

  auto too_few = [&](int usable) {
    std::ostringstream msg;
    msg << "only " << usable << " usable board image" << (usable == 1 ? "" : "s") << " of "
        << views.size() << ", at least " << min_images << " needed";
    for (const ViewReport& r : result.views)
      if (!r.used) msg << "\n  " << r.name << ": " << r.reason;
    return CalibrateError(msg.str());
  };

  for (;;) {
    std::vector<int> index;
    for (size_t i = 0; i < result.views.size(); ++i)
      if (result.views[i].used) index.push_back(static_cast<int>(i));
    if (static_cast<int>(index.size()) < min_images) throw too_few(static_cast<int>(index.size()));

    std::vector<std::vector<cv::Point3f>> object_points(index.size(), object);
    std::vector<std::vector<cv::Point2f>> image_points;
    for (int i : index) image_points.push_back(result.views[i].detection.corners);
    cv::Mat K, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    double rms = 0;
    try {
      rms = cv::calibrateCamera(
          object_points, image_points, image_size, K, dist, rvecs, tvecs, flags,
          cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12));
    } catch (const cv::Exception& e) {
      throw CalibrateError(std::string("calibrateCamera failed: ") + e.what());
    }
    ++result.rounds;
    if (!std::isfinite(rms) || K.empty()) throw CalibrateError("calibrateCamera did not converge");

    std::vector<double> errors;
    for (size_t k = 0; k < index.size(); ++k) {
      const double e = ViewRms(object, image_points[k], rvecs[k], tvecs[k], K, dist);
      result.views[index[k]].rms_px = e;
      errors.push_back(e);
    }
    const double median = Median(errors);
    const double limit = std::max(options.outlier_ratio * median, options.outlier_floor_px);
    const auto worst = std::max_element(errors.begin(), errors.end());
    if (*worst > limit) {
      ViewReport& r = result.views[index[worst - errors.begin()]];
      r.used = false;
      r.reason = "outlier: reprojection RMS " + Fixed(*worst, 3) + " px > " + Fixed(limit, 3) +
                 " px (" + Fixed(options.outlier_ratio, 1) + " x median " + Fixed(median, 3) +
                 " px, floor " + Fixed(options.outlier_floor_px, 2) + " px)";
      continue;  // recalibrate without it
    }

    result.K = cv::Matx33d(K);
    dist = dist.reshape(1, 1);
    const int n = options.model == DistortionModel::kRational ? 8 : 5;
    result.distortion.assign(n, 0.0);
    for (int i = 0; i < n && i < static_cast<int>(dist.total()); ++i)
      result.distortion[i] = dist.at<double>(0, i);
    result.rms_px = rms;
    result.used = static_cast<int>(index.size());
    return result;
  }
}

double ReprojectionRms(const Camera& camera, const BoardSpec& board,
                       const std::vector<cv::Point2f>& corners) {
  const std::vector<cv::Point3f> object = board.ObjectPoints();
  double sum = 0;
  for (size_t i = 0; i < corners.size(); ++i) {
    cv::Point2d px;
    const cv::Vec3d X(object[i].x, object[i].y, object[i].z);
    if (!camera.ImgFromWorld(X, &px)) return std::numeric_limits<double>::infinity();
    const double dx = px.x - corners[i].x, dy = px.y - corners[i].y;
    sum += dx * dx + dy * dy;
  }
  return std::sqrt(sum / corners.size());
}

ExtrinsicResult EstimateWorldFrame(const Detection& flat, const BoardSpec& board,
                                   const cv::Matx33d& K, const std::vector<double>& distortion,
                                   const std::string& name) {
  if (!flat.found)
    throw CalibrateError(name + ": the board flat on the belt is not found (" + flat.note +
                         "); the world frame needs the whole board in this view");
  if (!flat.orientation_verified)
    throw CalibrateError(name + ": cannot tell which corner of the flat board is the origin (" +
                         flat.note + "); make sure the whole board and its margin are in view");
  const std::vector<cv::Point3f> object = board.ObjectPoints();
  const cv::Mat Km(K), dist(distortion, true);
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(object, flat.corners, Km, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE))
    throw CalibrateError(name + ": solvePnP failed on the flat board");
  cv::solvePnPRefineLM(
      object, flat.corners, Km, dist, rvec, tvec,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  cv::Mat Rm;
  cv::Rodrigues(rvec, Rm);
  ExtrinsicResult result;
  result.R = cv::Matx33d(Rm);
  result.t = cv::Vec3d(tvec.reshape(1, 3));
  result.detection = flat;
  result.rms_px = ViewRms(object, flat.corners, rvec, tvec, Km, dist);
  const cv::Vec3d centre = -(result.R.t() * result.t);
  if (!(centre[2] > 0))
    throw CalibrateError(name + ": the camera comes out below the belt (z = " +
                         Fixed(centre[2], 1) + " mm); the board must lie printed face up");
  return result;
}

CameraCalibration CalibrateCameraFromFiles(const CameraInputs& inputs, const BoardSpec& board,
                                           const IntrinsicOptions& options,
                                           const ProgressFn& progress, bool keep_images) {
  const std::string problem = board.Problem();
  if (!problem.empty()) throw CalibrateError(problem);
  const std::string& label = inputs.label;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  if (inputs.intrinsic_files.empty())
    throw CalibrateError(label + ": no board images for the intrinsics");

  // Every file must be an image before any work is done: a stray file in
  // the list is a mistake to fix, not a view to leave out.
  for (const std::string& file : inputs.intrinsic_files)
    if (!cv::haveImageReader(file)) throw CalibrateError(file + ": not an image OpenCV can read");

  CameraCalibration out;
  cv::Size size;
  std::vector<BoardView> views;
  const size_t n = inputs.intrinsic_files.size();
  for (size_t i = 0; i < n; ++i) {
    const std::string& file = inputs.intrinsic_files[i];
    cv::Mat image = cv::imread(file, cv::IMREAD_COLOR);
    if (image.empty()) throw CalibrateError(file + ": not an image OpenCV can read");
    if (size.empty()) size = image.size();
    BoardView view;
    view.name = BaseName(file);
    if (image.size() != size) {
      view.detection.note = "image is " + std::to_string(image.cols) + "x" +
                            std::to_string(image.rows) + ", the others " +
                            std::to_string(size.width) + "x" + std::to_string(size.height);
    } else {
      view.detection = DetectBoard(image, board);
    }
    std::ostringstream line;
    line << "[" << label << "] " << (i + 1) << "/" << n << " " << view.name << ": ";
    if (view.detection.found) {
      line << "board found (" << view.detection.detector;
      if (!view.detection.reordered.empty()) line << ", order " << view.detection.reordered;
      line << ")";
    } else {
      line << "left out: " << view.detection.note;
    }
    say(line.str());
    views.push_back(std::move(view));
    if (keep_images) out.images.push_back(image);
  }

  say("[" + label + "] calibrating intrinsics (" + DistortionModelName(options.model) +
      " distortion)");
  out.intrinsics = CalibrateIntrinsics(views, board, size, options);
  const IntrinsicResult& intr = out.intrinsics;
  for (const ViewReport& v : intr.views) {
    std::ostringstream line;
    line << "[" << label << "]   " << std::left << std::setw(24) << v.name << " ";
    if (v.used) line << "RMS " << Fixed(v.rms_px, 3) << " px";
    else line << "left out: " << v.reason;
    say(line.str());
  }
  {
    std::ostringstream line;
    line << "[" << label << "] intrinsics from " << intr.used << " of " << n << " images: RMS "
         << Fixed(intr.rms_px, 3) << " px, fx " << Fixed(intr.K(0, 0), 2) << " fy "
         << Fixed(intr.K(1, 1), 2) << " cx " << Fixed(intr.K(0, 2), 2) << " cy "
         << Fixed(intr.K(1, 2), 2);
    say(line.str());
  }

  if (inputs.extrinsic_file.empty())
    throw CalibrateError(label + ": no belt image for the extrinsics");
  cv::Mat flat = cv::imread(inputs.extrinsic_file, cv::IMREAD_COLOR);
  if (flat.empty()) throw CalibrateError(inputs.extrinsic_file + ": not an image OpenCV can read");
  if (flat.size() != size)
    throw CalibrateError(inputs.extrinsic_file + ": image is " + std::to_string(flat.cols) + "x" +
                         std::to_string(flat.rows) + ", the board images " +
                         std::to_string(size.width) + "x" + std::to_string(size.height));
  const Detection flat_det = DetectBoard(flat, board);
  out.extrinsics = EstimateWorldFrame(flat_det, board, intr.K, intr.distortion,
                                      inputs.extrinsic_file);
  if (keep_images) out.extrinsic_image = flat;

  Camera& cam = out.camera;
  cam.width = size.width;
  cam.height = size.height;
  cam.K = intr.K;
  cam.distortion = intr.distortion;
  cam.R = out.extrinsics.R;
  cam.t = out.extrinsics.t;
  cam.rms_reprojection_error = intr.rms_px;
  {
    const cv::Vec3d c = cam.Centre();
    std::ostringstream line;
    line << "[" << label << "] world frame from " << BaseName(inputs.extrinsic_file) << " ("
         << flat_det.detector;
    if (!flat_det.reordered.empty()) line << ", order " << flat_det.reordered;
    line << "): RMS " << Fixed(out.extrinsics.rms_px, 3) << " px, camera centre (" << Fixed(c[0], 1)
         << ", " << Fixed(c[1], 1) << ", " << Fixed(c[2], 1) << ") mm";
    say(line.str());
  }
  return out;
}

namespace {

cv::Mat ToBgr(const cv::Mat& image) {
  cv::Mat out;
  if (image.channels() == 1) cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else out = image.clone();
  return out;
}

cv::Point Fix(const cv::Point2d& p) {
  // Drawing with 4 fractional bits keeps sub-pixel positions visible.
  return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))};
}

}  // namespace

cv::Mat AnnotateCorners(const cv::Mat& image, const BoardSpec& board, const Detection& detection) {
  cv::Mat out = ToBgr(image);
  if (!detection.found) {
    cv::putText(out, "board not found", {20, 40}, cv::FONT_HERSHEY_SIMPLEX, 1.0, {0, 0, 255}, 2,
                cv::LINE_AA);
    return out;
  }
  const int scale = std::max(1, out.cols / 640);
  cv::drawChessboardCorners(out, board.PatternSize(), detection.corners, true);
  cv::circle(out, Fix(detection.corners[0]), 10 * scale * 16, {255, 255, 255}, 2 * scale,
             cv::LINE_AA, 4);
  return out;
}

cv::Mat AnnotateWorldAxes(const cv::Mat& image, const BoardSpec& board, const Detection& detection,
                          const Camera& camera, double axis_mm) {
  cv::Mat out = ToBgr(image);
  const int scale = std::max(1, out.cols / 640);
  if (detection.found) {
    for (const cv::Point2f& p : detection.corners)
      cv::circle(out, Fix(p), 3 * scale * 16, {0, 200, 255}, scale, cv::LINE_AA, 4);
  }
  // Reproject through the calibrated camera, not the detection: a wrong
  // frame shows as axes off the board's first corner or pointing wrong.
  const struct {
    cv::Vec3d end;
    cv::Scalar colour;
    const char* label;
  } axes[] = {{{axis_mm, 0, 0}, {0, 0, 255}, "x"},
              {{0, axis_mm, 0}, {0, 200, 0}, "y"},
              {{0, 0, axis_mm}, {255, 80, 0}, "z"}};
  cv::Point2d origin;
  if (!camera.ImgFromWorld({0, 0, 0}, &origin)) return out;
  for (const auto& axis : axes) {
    // Sample the axis so that lens distortion bends it as the camera does.
    std::vector<cv::Point> line;
    for (int k = 0; k <= 20; ++k) {
      cv::Point2d px;
      if (camera.ImgFromWorld(axis.end * (k / 20.0), &px)) line.push_back(Fix(px));
    }
    if (line.size() < 2) continue;
    cv::polylines(out, line, false, axis.colour, 3 * scale, cv::LINE_AA, 4);
    cv::Point2d tip;
    camera.ImgFromWorld(axis.end * 1.12, &tip);
    cv::putText(out, axis.label,
                cv::Point(static_cast<int>(tip.x) - 6 * scale, static_cast<int>(tip.y) + 6 * scale),
                cv::FONT_HERSHEY_SIMPLEX, 0.7 * scale, axis.colour, 2 * scale, cv::LINE_AA);
  }
  cv::circle(out, Fix(origin), 5 * scale * 16, {255, 255, 255}, -1, cv::LINE_AA, 4);
  (void)board;
  return out;
}

}  // namespace mcv
