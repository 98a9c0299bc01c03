// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// mcv-calibrate: Zhang's-method calibration of one camera, or of a whole rig,
// into the calibration files of docs/CALIBRATION.md.
//
//   mcv-calibrate --board 9x6 --square 25
//       --intrinsics 'captures/cam0/board_*.png' --extrinsic captures/cam0/belt.png
//       --output calibration/rig/cam0.yml
//   mcv-calibrate --board 9x6 --square 25 --rig captures/ --output calibration/rig/
//
// Exit status: 0 on success, 1 when calibration fails, 2 on a usage error.
// Nothing is written unless every camera calibrated.

#include "calib/calibrate.h"
#include "calib/chessboard.h"
#include "core/calibration.h"
#include "tool.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <glob.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

using mcv::tool::UsageError;

struct Args {
  std::string board = "9x6";
  std::string square;
  std::vector<std::string> intrinsics;
  std::string extrinsic;
  std::string output;
  std::string rig;
  std::string annotate;
  std::string distortion = "standard";
  int min_images = 6;
  double outlier_ratio = 3.0;
  double outlier_floor = 0.5;
  bool quiet = false;
};

Args ParseArgs(int argc, char** argv) {
  Args a;
  mcv::tool::Options cli(
      "mcv-calibrate",
      {"--board COLSxROWS --square MM --intrinsics GLOB [--intrinsics GLOB ...]\n"
       "                     --extrinsic BELT_IMAGE --output CAMERA.yml [OPTION...]",
       "--board COLSxROWS --square MM --rig CAPTURES_DIR --output OUT_DIR [OPTION...]"},
      "Calibrates one camera, or every camera of a rig, with Zhang's method: the intrinsics and "
      "lens\ndistortion from hand-held chessboard images, the pose from one image of the board "
      "lying flat on\nthe belt, which defines the world frame (x along the board's rows, y "
      "across, z up; mm).",
      "Reads the board images (any format OpenCV reads); with --rig, the camera folders of "
      "CAPTURES_DIR:\ncamN/ (board images and belt.png) or camN_name/ with the belt view in "
      "flat/camN_name.png.\nWrites CAMERA.yml, or with --rig OUT_DIR/camN.yml and OUT_DIR/rig.yml "
      "(docs/CALIBRATION.md), and\nwith --annotate the images with the corners and world axes "
      "drawn. Prints the progress on stderr\nand a summary per camera on stdout. Nothing is "
      "written unless every camera calibrated.\n\nThe board is counted by inner corners, the "
      "longer side first (9x6): given the other way (6x9) the\nworld frame's x runs along the "
      "board's short side, turned by 90 degrees; mcv-calibrate warns.\n\nExit status: 0 on "
      "success, 1 when calibration fails, 2 on a usage error.");
  cli.Text("board", 0, "COLSxROWS",
           "Inner corners of the chessboard, one count odd, one even, the longer side first "
           "(default 9x6)",
           &a.board)
      .Text("square", 0, "MM", "Square size in millimetres (required)", &a.square)
      .Texts("intrinsics", 0, "GLOB", "Hand-held board images (quote the pattern; may repeat)",
             &a.intrinsics)
      .Text("extrinsic", 0, "FILE", "The board lying flat on the belt: defines the world frame",
            &a.extrinsic)
      .Text("output", 'o', "PATH",
            "One camera's YAML, or with --rig the folder for rig.yml and camN.yml", &a.output)
      .Text("rig", 0, "DIR",
            "Calibrate every camera folder in DIR: camN/ (board images and belt.png), or the "
            "layout camN_name/ with flat/camN_name.png",
            &a.rig)
      .Text("annotate", 0, "DIR",
            "Write images with the detected corners and the world axes (x red, y green, z blue) "
            "drawn on the belt",
            &a.annotate)
      .Text("distortion", 0, "MODEL",
            "none | radial | standard (k1 k2 p1 p2 k3, default) | rational", &a.distortion)
      .Value(
          "min-images", 0, "N", "Fewest usable board images (default 6, at least 3)",
          [&](const std::string& o, const std::string& v) {
            a.min_images = static_cast<int>(std::min<uint64_t>(mcv::tool::Count(o, v, 3), 1000000));
          })
      .Value("outlier-ratio", 0, "X",
             "Leave out views whose RMS is above X times the median (default 3, above 1)",
             [&](const std::string& o, const std::string& v) {
               a.outlier_ratio = mcv::tool::Number(o, v);
               if (!(a.outlier_ratio > 1)) throw UsageError(o + " " + v + ": must be above 1");
             })
      .Value("outlier-floor", 0, "PX", "... and above PX pixels (default 0.5)",
             [&](const std::string& o, const std::string& v) {
               a.outlier_floor = mcv::tool::Number(o, v);
               if (!(a.outlier_floor >= 0))
                 throw UsageError(o + " " + v + ": must not be negative");
             })
      .Flag("quiet", 'q', "No progress and no summary: errors and warnings only", &a.quiet);
  const std::vector<std::string> operands = cli.Parse(argc, argv);
  if (!operands.empty())
    throw UsageError("unexpected argument '" + operands[0] +
                     "' (quote --intrinsics patterns, or repeat --intrinsics for each)");
  if (a.square.empty()) throw UsageError("--square MM is required (the board's square size)");
  if (a.output.empty()) throw UsageError("--output is required");
  if (a.rig.empty()) {
    if (a.intrinsics.empty()) throw UsageError("--intrinsics GLOB (or --rig DIR) is required");
    if (a.extrinsic.empty()) throw UsageError("--extrinsic BELT_IMAGE is required");
  } else if (!a.intrinsics.empty() || !a.extrinsic.empty()) {
    throw UsageError("--rig takes the images from its folders; drop --intrinsics/--extrinsic");
  }
  return a;
}

// Expands one --intrinsics argument: a glob pattern, or a plain file name.
std::vector<std::string> Expand(const std::string& pattern) {
  std::vector<std::string> files;
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i)
      if (fs::is_regular_file(g.gl_pathv[i])) files.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  std::sort(files.begin(), files.end());
  if (files.empty()) throw mcv::CalibrateError("no files match '" + pattern + "'");
  return files;
}

bool IsImageName(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  static const char* kExt[] = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                               ".tiff", ".pgm", ".ppm",  ".webp"};
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* e) { return ext == e; });
}

// The cameras of a capture folder: camN/ or camN_name/ folders, numbered
// from 0 without gaps; belt image camN/belt.* or flat/<folder>.*.
std::vector<mcv::CameraInputs> DiscoverRig(const std::string& dir) {
  if (!fs::is_directory(dir)) throw mcv::CalibrateError(dir + ": not a folder");
  const std::regex cam_re("cam([0-9]+)(_.*)?");
  std::map<int, fs::path> cams;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_directory()) continue;
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!std::regex_match(name, m, cam_re)) continue;
    const int index = std::stoi(m[1]);
    if (cams.count(index))
      throw mcv::CalibrateError(dir + ": two folders for camera " + std::to_string(index) + ": " +
                                cams[index].filename().string() + " and " + name);
    cams[index] = entry.path();
  }
  if (cams.empty())
    throw mcv::CalibrateError(dir + ": no camera folders (cam0, cam1, ... or cam0_name, ...)");
  std::vector<mcv::CameraInputs> out;
  int expect = 0;
  for (const auto& [index, path] : cams) {
    if (index != expect)
      throw mcv::CalibrateError(dir + ": camera folders must be numbered from 0 without gaps; cam" +
                                std::to_string(expect) + " is missing");
    ++expect;
    mcv::CameraInputs in;
    const std::string folder = path.filename().string();
    in.label = "cam" + std::to_string(index);
    if (folder != in.label) in.label += " (" + folder.substr(folder.find('_') + 1) + ")";
    std::vector<fs::path> candidates;
    for (const auto& entry : fs::directory_iterator(path)) {
      if (!entry.is_regular_file() || !IsImageName(entry.path())) continue;
      if (entry.path().stem() == "belt") candidates.push_back(entry.path());
      else in.intrinsic_files.push_back(entry.path().string());
    }
    std::sort(in.intrinsic_files.begin(), in.intrinsic_files.end());
    for (const char* sub : {"flat", "belt"}) {
      const fs::path d = fs::path(dir) / sub;
      if (!fs::is_directory(d)) continue;
      for (const auto& entry : fs::directory_iterator(d))
        if (entry.is_regular_file() && IsImageName(entry.path()) &&
            (entry.path().stem() == folder || entry.path().stem() == "cam" + std::to_string(index)))
          candidates.push_back(entry.path());
    }
    if (candidates.empty())
      throw mcv::CalibrateError(in.label + ": no belt image (looked for " + path.string() +
                                "/belt.png and " + (fs::path(dir) / "flat" / folder).string() +
                                ".png)");
    if (candidates.size() > 1)
      throw mcv::CalibrateError(in.label + ": more than one belt image: " + candidates[0].string() +
                                " and " + candidates[1].string());
    in.extrinsic_file = candidates[0].string();
    if (in.intrinsic_files.empty())
      throw mcv::CalibrateError(in.label + ": no board images in " + path.string());
    out.push_back(std::move(in));
  }
  return out;
}

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

std::string FileLabel(const std::string& label) {
  // "cam1 (east)" -> "cam1"
  return label.substr(0, label.find(' '));
}

void WriteAnnotations(const std::string& dir, const mcv::CameraInputs& in,
                      const mcv::CameraCalibration& cal, const mcv::BoardSpec& board) {
  fs::create_directories(dir);
  const std::string tag = FileLabel(in.label);
  for (size_t i = 0; i < cal.images.size(); ++i) {
    const cv::Mat img = mcv::AnnotateCorners(cal.images[i], board,
                                             cal.intrinsics.views[i].detection);
    const std::string path =
        (fs::path(dir) / (tag + "_" + Stem(in.intrinsic_files[i]) + "_corners.png")).string();
    if (!cv::imwrite(path, img)) throw mcv::CalibrateError(path + ": cannot write");
  }
  const cv::Mat axes = mcv::AnnotateWorldAxes(cal.extrinsic_image, board, cal.extrinsics.detection,
                                              cal.camera, 3 * board.square_mm);
  const std::string path = (fs::path(dir) / (tag + "_belt_axes.png")).string();
  if (!cv::imwrite(path, axes)) throw mcv::CalibrateError(path + ": cannot write");
}

void PrintSummary(const std::vector<mcv::CameraInputs>& inputs,
                  const std::vector<mcv::CameraCalibration>& cals) {
  std::cout << "\n"
            << std::left << std::setw(16) << "camera" << std::right << std::setw(8) << "images"
            << std::setw(10) << "RMS px" << std::setw(10) << "belt px"
            << "   " << std::left << std::setw(30) << "centre (x, y, z) mm"
            << "viewing direction (elevation, azimuth)\n";
  for (size_t i = 0; i < cals.size(); ++i) {
    const mcv::Camera& c = cals[i].camera;
    const cv::Vec3d o = c.Centre(), d = c.ViewingDirection();
    std::ostringstream used, centre, dir;
    used << cals[i].intrinsics.used << "/" << cals[i].intrinsics.views.size();
    centre << std::fixed << std::setprecision(1) << "(" << o[0] << ", " << o[1] << ", " << o[2]
           << ")";
    const double elevation = std::asin(std::clamp(-d[2], -1.0, 1.0)) * 180 / kPi;
    const double azimuth = std::atan2(d[1], d[0]) * 180 / kPi;
    dir << std::fixed << std::setprecision(3) << "(" << d[0] << ", " << d[1] << ", " << d[2] << ")"
        << std::setprecision(1) << "  " << elevation << " deg down, az " << azimuth << " deg";
    std::cout << std::left << std::setw(16) << inputs[i].label << std::right << std::setw(8)
              << used.str() << std::setw(10) << std::fixed << std::setprecision(3)
              << cals[i].intrinsics.rms_px << std::setw(10) << cals[i].extrinsics.rms_px << "   "
              << std::left << std::setw(30) << centre.str() << dir.str() << "\n";
  }
}

int Run(const Args& args) {
  const double square = mcv::tool::Number("--square", args.square);
  mcv::BoardSpec board;
  try {
    board = mcv::ParseBoardSize(args.board, square);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::string problem = board.Problem();
  if (!problem.empty()) throw UsageError(problem);
  // The pattern looks the same transposed, so the images cannot tell 6x9
  // from 9x6: only the order of the counts says which way x runs.
  if (board.cols < board.rows)
    std::cerr << "mcv-calibrate: warning: --board " << args.board
              << " gives the shorter side first: "
              << "the world frame's x axis will run along the board's short side (" << board.cols
              << " inner corners), turned by 90 degrees from --board " << board.rows << "x"
              << board.cols << "; count the longer side first unless that is meant\n";
  mcv::IntrinsicOptions options;
  try {
    options.model = mcv::ParseDistortionModel(args.distortion);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  options.min_images = args.min_images;
  options.outlier_ratio = args.outlier_ratio;
  options.outlier_floor_px = args.outlier_floor;

  std::vector<mcv::CameraInputs> inputs;
  if (args.rig.empty()) {
    mcv::CameraInputs in;
    in.label = Stem(args.output);
    for (const std::string& pattern : args.intrinsics) {
      const std::vector<std::string> files = Expand(pattern);
      in.intrinsic_files.insert(in.intrinsic_files.end(), files.begin(), files.end());
    }
    if (!fs::is_regular_file(args.extrinsic))
      throw mcv::CalibrateError(args.extrinsic + ": no such file (the belt image)");
    in.extrinsic_file = args.extrinsic;
    inputs.push_back(std::move(in));
  } else {
    inputs = DiscoverRig(args.rig);
  }

  const mcv::ProgressFn progress = args.quiet ? mcv::ProgressFn() : [](const std::string& line) {
    std::cerr << line << std::endl;
  };
  std::vector<mcv::CameraCalibration> cals;
  std::vector<std::string> failures;
  for (const mcv::CameraInputs& in : inputs) {
    try {
      cals.push_back(
          mcv::CalibrateCameraFromFiles(in, board, options, progress, !args.annotate.empty()));
      if (!args.annotate.empty()) {
        WriteAnnotations(args.annotate, in, cals.back(), board);
        cals.back().images.clear();
      }
    } catch (const std::exception& e) {
      failures.push_back(in.label + ": " + e.what());
      if (progress) progress("[" + in.label + "] FAILED");
    }
  }
  if (!failures.empty()) {
    for (const std::string& f : failures) std::cerr << "mcv-calibrate: error: " << f << "\n";
    if (inputs.size() > 1)
      std::cerr << "mcv-calibrate: " << failures.size() << " of " << inputs.size()
                << " cameras failed; nothing written\n";
    return 1;
  }

  std::vector<mcv::Camera> cameras;
  for (const auto& c : cals) cameras.push_back(c.camera);
  std::vector<std::string> written;
  if (args.rig.empty()) {
    const fs::path out(args.output);
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    mcv::SaveCamera(args.output, cameras[0]);
    written.push_back(args.output);
  } else {
    fs::create_directories(args.output);
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::string path =
          (fs::path(args.output) / ("cam" + std::to_string(i) + ".yml")).string();
      mcv::SaveCamera(path, cameras[i]);
      written.push_back(path);
    }
    const std::string rig = (fs::path(args.output) / "rig.yml").string();
    mcv::SaveRig(rig, cameras);
    written.push_back(rig);
  }
  if (!args.quiet) {
    PrintSummary(inputs, cals);
    std::cout << "\nwrote";
    for (const std::string& w : written) std::cout << " " << w;
    std::cout << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return mcv::tool::Main("mcv-calibrate", argc, argv, ParseArgs, Run);
}
