// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/)
// from the project's own writers and renderers: the shipped rig files and
// the rig written as XML and JSON by SaveRig; meshes written by SaveMeshObj
// and SaveMeshStl; chessboards rendered by RenderBoard; frames of the
// paper's ball rendered by RenderBGR in each pixel format, with and without
// the empty belt as background; measurements of rendered silhouettes; and
// records as MeasurementRecord::ToJson prints them. Each input is encoded
// the way its target reads it (fuzz_input.h), so every seed starts the
// fuzzer on a real case.
//
//   fuzz-make-seeds SOURCE_ROOT OUTPUT_DIR     (OUTPUT_DIR: tests/fuzz/corpus)
#include "calib/board_render.h"
#include "calib/chessboard.h"
#include "core/calibration.h"
#include "core/measure.h"
#include "render/renderer.h"
#include "render/shapes.h"
#include "segment/segmentation.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace {

// The inverse of mcv::fuzz::FuzzInput: the bytes that make it return the
// given choices.
class Encoder {
 public:
  void Byte(int v) { bytes_.push_back(static_cast<uint8_t>(v)); }
  void Bool(bool b) { Byte(b ? 1 : 0); }
  void Int(int v, int lo, int hi) {
    if (v < lo || v > hi) throw std::logic_error("Encoder::Int out of range");
    const uint32_t span = static_cast<uint32_t>(hi - lo) + 1, x = static_cast<uint32_t>(v - lo);
    if (span <= 256) {
      Byte(x);
    } else if (span <= 65536) {
      Byte(x >> 8);
      Byte(x & 0xff);
    } else {
      for (int s = 24; s >= 0; s -= 8) Byte((x >> s) & 0xff);
    }
  }
  void Real(double v, double lo, double hi) {
    const long u = std::lround((v - lo) / (hi - lo) * 65535.0);
    const int x = static_cast<int>(std::min(65535L, std::max(0L, u)));
    Byte(x >> 8);
    Byte(x & 0xff);
  }
  void Raw(const uint8_t* data, size_t n) { bytes_.insert(bytes_.end(), data, data + n); }
  void Raw(const std::string& s) { Raw(reinterpret_cast<const uint8_t*>(s.data()), s.size()); }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
};

std::string g_out;

void Write(const std::string& target, const std::string& name, const std::vector<uint8_t>& bytes) {
  const std::string dir = g_out + "/" + target;
  mkdir(dir.c_str(), 0755);
  const std::string path = dir + "/" + name;
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (!out) throw std::runtime_error("cannot write " + path);
  std::printf("%s (%zu bytes)\n", path.c_str(), bytes.size());
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string TempPath(const std::string& suffix) {
  return "/tmp/mcv-make-seeds-" + std::to_string(getpid()) + suffix;
}

// A default-rig camera at a small image size (what fuzz_measure's
// SmallCamera makes with its neutral choices).
mcv::Camera Shrunk(const mcv::Camera& c, int w, int h) {
  mcv::Camera s = c;
  const double sx = double(w) / c.width, sy = double(h) / c.height;
  s.width = w;
  s.height = h;
  s.K(0, 0) *= sx;
  s.K(1, 1) *= sy;
  s.K(0, 2) = (c.K(0, 2) + 0.5) * sx - 0.5;
  s.K(1, 2) = (c.K(1, 2) + 0.5) * sy - 0.5;
  return s;
}

// ---------------------------------------------------------------- calibration
void CalibrationSeeds(const std::string& source_root) {
  const std::string rig_dir = source_root + "/calibration/rig";
  auto seed = [](int suffix, bool rig, const std::string& text) {
    std::vector<uint8_t> b{static_cast<uint8_t>(suffix | (rig ? 4 : 0))};
    b.insert(b.end(), text.begin(), text.end());
    return b;
  };
  Write("calibration", "default-rig.yml", seed(0, true, ReadFile(rig_dir + "/default-rig.yml")));
  for (int i = 0; i < 5; ++i) {
    const std::string name = "cam" + std::to_string(i) + ".yml";
    Write("calibration", name, seed(0, false, ReadFile(rig_dir + "/" + name)));
  }
  // The same rig and a distorted camera as the writer puts them in XML and JSON.
  std::vector<mcv::Camera> rig = mcv::LoadRig(rig_dir + "/default-rig.yml");
  rig[1].distortion = {-0.12, 0.03, 0.001, -0.0005, 0.002};
  rig[1].rms_reprojection_error = 0.31;
  const char* suffixes[] = {".yml", ".xml", ".json"};
  for (int s = 1; s <= 2; ++s) {
    const std::string path = TempPath(suffixes[s]);
    mcv::SaveRig(path, rig);
    Write("calibration", std::string("default-rig") + suffixes[s], seed(s, true, ReadFile(path)));
    mcv::SaveCamera(path, rig[1]);
    Write("calibration", std::string("cam1-distorted") + suffixes[s],
          seed(s, false, ReadFile(path)));
    std::remove(path.c_str());
  }
}

// ----------------------------------------------------------------------- mesh
void MeshSeeds() {
  auto file_seed = [](int suffix, const std::string& path) {
    const std::string text = ReadFile(path);
    std::vector<uint8_t> b{static_cast<uint8_t>(suffix)};
    b.insert(b.end(), text.begin(), text.end());
    std::remove(path.c_str());
    return b;
  };
  const std::string obj = TempPath(".obj"), stl = TempPath(".stl");
  mcv::SaveMeshObj(obj, mcv::MakeIcosphere(10, 1));
  Write("mesh", "icosphere.obj", file_seed(0, obj));
  mcv::SaveMeshObj(obj, mcv::MakeDumbbellMesh(20, 8, 4, 6, 6));
  Write("mesh", "dumbbell.obj", file_seed(0, obj));
  mcv::SaveMeshStl(stl, mcv::MakeIcosphere(10, 0), false);
  Write("mesh", "icosahedron-ascii.stl", file_seed(1, stl));
  mcv::SaveMeshStl(stl, mcv::MakeBumpyMesh(12, 0.25, 1, 3), true);
  Write("mesh", "potato-binary.stl", file_seed(1, stl));
  // An open mesh (one face of a tetrahedron missing): loaded, not closed.
  mcv::TriangleMesh open;
  open.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
  open.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};
  mcv::SaveMeshObj(obj, open);
  Write("mesh", "open.obj", file_seed(0, obj));
}

// ----------------------------------------------------------------- chessboard
void ChessboardSeeds() {
  struct Case {
    const char* name;
    int cols, rows, w, h;
    bool colour;
    double tilt_x, tilt_y, roll;
    mcv::Detector detector;
  };
  const Case cases[] = {
      {"board-5x4-grey.raw", 5, 4, 128, 96, false, 0, 0, 0, mcv::Detector::kClassic},
      {"board-5x4-tilted.raw", 5, 4, 128, 96, false, 20, -15, 10, mcv::Detector::kAuto},
      {"board-7x4-classic.raw", 7, 4, 160, 120, false, 0, 0, 0, mcv::Detector::kClassic},
      {"board-5x4-bgr.raw", 5, 4, 128, 96, true, 10, 0, 180, mcv::Detector::kAuto},
  };
  for (const Case& c : cases) {
    mcv::BoardSpec board;
    board.cols = c.cols;
    board.rows = c.rows;
    board.square_mm = 20;
    mcv::Camera camera;
    camera.width = c.w;
    camera.height = c.h;
    camera.K = cv::Matx33d(c.w, 0, (c.w - 1) / 2.0, 0, c.w, (c.h - 1) / 2.0, 0, 0, 1);
    const double depth = 1.25 * (c.cols + 3) * board.square_mm;
    const mcv::BoardPose pose = mcv::BoardPoseInFrontOf(camera, board, 0, 0, depth, c.tilt_x,
                                                        c.tilt_y, c.roll);
    mcv::BoardRenderOptions options;
    options.draw_belt = false;
    options.supersample = 2;
    const cv::Mat bgr = mcv::RenderBoard(camera, board, pose, options);
    cv::Mat image = bgr;
    if (!c.colour) cv::cvtColor(bgr, image, cv::COLOR_BGR2GRAY);
    const mcv::Detection d = mcv::DetectBoard(image, board, c.detector);
    if (!d.found)
      throw std::runtime_error(std::string("seed board not detected: ") + c.name + ": " + d.note);
    Encoder e;
    e.Int(c.cols, 2, 12);
    e.Int(c.rows, 2, 12);
    e.Real(board.square_mm, 1, 50);
    e.Int(static_cast<int>(c.detector), 0, 2);
    e.Int(c.w, 8, 160);
    e.Int(c.h, 8, 160);
    e.Bool(c.colour);
    e.Bool(true);  // probe the helpers, on the detected corners
    e.Raw(image.data, image.total() * image.elemSize());
    // Corners from the detection: origin, steps along a row and a column.
    const cv::Point2f o = d.corners[0];
    const cv::Point2f du = (d.corners[c.cols - 1] - o) * (1.0f / (c.cols - 1));
    const cv::Point2f dv = (d.corners[(c.rows - 1) * c.cols] - o) * (1.0f / (c.rows - 1));
    e.Real(o.x, -c.w, 2 * c.w);
    e.Real(o.y, -c.h, 2 * c.h);
    e.Real(du.x * c.cols, -c.w, c.w);
    e.Real(du.y * c.cols, -c.h, c.h);
    e.Real(dv.x * c.rows, -c.w, c.w);
    e.Real(dv.y * c.rows, -c.h, c.h);
    for (int i = 0; i < board.CornerCount(); ++i) {
      e.Real(0, -2, 2);
      e.Real(0, -2, 2);
    }
    Write("chessboard", c.name, e.bytes());
  }
}

// --------------------------------------------------------------- segmentation
// Plane bytes of a BGR image in a format (even sizes), rows unpadded.
std::vector<std::vector<uint8_t>> Planes(const cv::Mat& bgr, mcv::PixelFormat f) {
  const int w = bgr.cols, h = bgr.rows;
  std::vector<std::vector<uint8_t>> planes;
  auto flat = [](const cv::Mat& m) {
    cv::Mat c = m.isContinuous() ? m : m.clone();
    return std::vector<uint8_t>(c.data, c.data + c.total() * c.elemSize());
  };
  cv::Mat m;
  switch (f) {
    case mcv::PixelFormat::kGray8: cv::cvtColor(bgr, m, cv::COLOR_BGR2GRAY); return {flat(m)};
    case mcv::PixelFormat::kBGR: return {flat(bgr)};
    case mcv::PixelFormat::kRGB: cv::cvtColor(bgr, m, cv::COLOR_BGR2RGB); return {flat(m)};
    case mcv::PixelFormat::kBGRx: cv::cvtColor(bgr, m, cv::COLOR_BGR2BGRA); return {flat(m)};
    default: break;
  }
  cv::Mat i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);  // Y, then U, then V
  const uint8_t* y = i420.data;
  const uint8_t* u = y + w * h;
  const uint8_t* v = u + (w / 2) * (h / 2);
  if (f == mcv::PixelFormat::kI420)
    return {std::vector<uint8_t>(y, y + w * h), std::vector<uint8_t>(u, u + w * h / 4),
            std::vector<uint8_t>(v, v + w * h / 4)};
  if (f == mcv::PixelFormat::kNV12) {
    std::vector<uint8_t> uv(w * h / 2);
    for (int i = 0; i < w * h / 4; ++i) {
      uv[2 * i] = u[i];
      uv[2 * i + 1] = v[i];
    }
    return {std::vector<uint8_t>(y, y + w * h), uv};
  }
  // YUY2: Y0 U Y1 V, chroma of the row pair.
  std::vector<uint8_t> yuy2(2 * w * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w / 2; ++c) {
      uint8_t* p = &yuy2[r * 2 * w + 4 * c];
      p[0] = y[r * w + 2 * c];
      p[1] = u[(r / 2) * (w / 2) + c];
      p[2] = y[r * w + 2 * c + 1];
      p[3] = v[(r / 2) * (w / 2) + c];
    }
  return {yuy2};
}

void SegmentationSeeds() {
  const int w = 96, h = 54;
  const mcv::Camera camera = Shrunk(mcv::DefaultRig()[0], w, h);
  mcv::Scene scene;
  scene.style = mcv::SceneStyle::kRealistic;
  scene.light_samples = 8;
  scene.Add(mcv::PaperBall());
  mcv::RenderOptions options;
  options.noise_sigma = 1.5;
  options.supersample = 2;
  const cv::Mat frame = mcv::RenderBGR(camera, scene, options);
  const cv::Mat belt = mcv::RenderBackground(camera, scene, options);

  struct Case {
    const char* name;
    mcv::PixelFormat format;
    int background;  // 0 none, 1 image, 3 learned from the first frame
    bool soft;
    int pad;  // row padding of each plane
  };
  const Case cases[] = {
      {"bgr-no-background", mcv::PixelFormat::kBGR, 0, false, 0},
      {"gray8-background", mcv::PixelFormat::kGray8, 1, false, 0},
      {"bgr-background-soft", mcv::PixelFormat::kBGR, 1, true, 0},
      {"bgrx-background-padded", mcv::PixelFormat::kBGRx, 1, false, 4},
      {"i420-background-soft", mcv::PixelFormat::kI420, 1, true, 0},
      {"nv12-learned", mcv::PixelFormat::kNV12, 3, false, 6},
      {"yuy2-background", mcv::PixelFormat::kYUY2, 1, true, 0},
  };
  for (const Case& c : cases) {
    Encoder e;
    e.Int(static_cast<int>(c.format), 0, 11);
    e.Int(1, 0, 7);  // not big
    e.Int(w, 1, 128);
    e.Int(h, 1, 128);
    e.Bool(false);   // limited range
    e.Bool(false);   // BT.601
    e.Int(0, 0, 2);  // iterative threshold
    e.Real(128, 0, 255);
    e.Int(5, 0, 15);  // blur, open, close as the element's defaults
    e.Int(5, 0, 11);
    e.Int(5, 0, 11);
    e.Byte(c.soft ? 8 : 0);
    e.Real(4, 0, 16);
    e.Int(c.background, 0, 3);
    const bool learned = c.background == 3;
    e.Int(learned ? 2 : 1, 1, 3);
    if (c.background == 1) {
      e.Bool(true);  // BGR reference
      e.Raw(belt.data, belt.total() * belt.elemSize());
    } else if (learned) {
      e.Int(1, 1, 2);
    }
    std::vector<cv::Mat> frames;
    if (learned) frames.push_back(belt);
    frames.push_back(frame);
    for (const cv::Mat& f : frames) {
      const std::vector<std::vector<uint8_t>> planes = Planes(f, c.format);
      const bool yuv = c.format == mcv::PixelFormat::kI420 || c.format == mcv::PixelFormat::kNV12;
      for (size_t p = 0; p < planes.size(); ++p) {
        e.Int(c.pad ? 1 : 0, 0, 3);
        e.Int(c.pad, 0, 7);
      }
      for (size_t p = 0; p < planes.size(); ++p) {
        const int rows = yuv && p > 0 ? h / 2 : h;
        const size_t row_bytes = planes[p].size() / rows;
        for (int r = 0; r < rows; ++r) {
          e.Raw(&planes[p][r * row_bytes], row_bytes);
          for (int k = 0; k < c.pad; ++k) e.Byte(0xee);
        }
      }
    }
    Write("segmentation", c.name, e.bytes());
  }
}

// -------------------------------------------------------------------- measure
void MeasureSeeds() {
  struct Case {
    const char* name;
    int method;  // 0 Monte Carlo, 1 carving, 2 stratified
    bool paper, soft, adaptive;
    int subpixel, views;
  };
  const Case cases[] = {
      {"monte-carlo-tight-5", 0, false, false, false, 1, 5},
      {"monte-carlo-paper-3", 0, true, false, false, 1, 3},
      {"adaptive-tight-4", 0, false, false, true, 1, 4},
      {"carving-tight-5", 1, false, false, false, 1, 5},
      {"stratified-paper-5", 2, true, false, false, 1, 5},
      {"soft-subpixel4-5", 0, false, true, false, 4, 5},
  };
  for (const Case& c : cases) {
    Encoder e;
    e.Int(c.method, 0, 2);
    e.Bool(c.paper);
    e.Bool(true);  // Sobol
    e.Int(2048, 1, 4096);
    e.Int(8, 1, 16);
    e.Byte(1);       // seed
    e.Int(1, 0, 3);  // adjustment 1
    e.Int(4096, 1, 8192);
    e.Int(256, 1, 1024);
    if (c.adaptive) {
      e.Int(0, 0, 3);
      e.Real(0.05, 0.001, 0.5);
      e.Int(16384, 1, 16384);
    } else {
      e.Int(1, 0, 3);
    }
    e.Int(1, 0, 3);  // no density
    e.Bool(c.soft);
    e.Int(c.subpixel, 1, 16);
    // The paper's ball: 36.8 mm resting on the belt at the rig centre.
    e.Real(0, -60, 60);
    e.Real(0, -60, 60);
    e.Real(36.8, 0, 60);
    e.Bool(true);
    e.Real(36.8, 1, 80);
    e.Int(c.views, 0, 5);
    for (int i = 0; i < c.views; ++i) {
      e.Int(i, 0, 4);
      e.Int(64, 8, 72);
      e.Int(36, 6, 56);
      e.Real(1, 0.5, 2.0);
      e.Real(1, 0.5, 2.0);
      e.Real(0, -4, 4);
      e.Real(0, -4, 4);
      e.Int(1, 0, 3);  // no skew
      for (int k = 0; k < 6; ++k) e.Real(0, k < 3 ? -0.15 : -30, k < 3 ? 0.15 : 30);
      e.Int(0, 0, 5);  // no distortion
      e.Int(1, 0, 3);
      e.Int(0, 0, 5);            // rendered mask
      if (c.soft) e.Bool(true);  // blurred edges
    }
    e.Int(-1, -1, c.views - 1);  // find the top view
    e.Bool(true);                // also with the extents
    Write("measure", c.name, e.bytes());
  }
}

// ------------------------------------------------------------------ fit_input
void FitInputSeeds(const std::string& source_root) {
  // Records of the paper's ball measured from silhouettes rendered at a
  // small size, as mcvolume prints them (every-set and per-object).
  std::vector<mcv::View> views;
  std::vector<std::string> names;
  mcv::Scene scene;
  scene.Add(mcv::PaperBall());
  const std::vector<mcv::Camera> rig = mcv::DefaultRig();
  for (size_t i = 0; i < rig.size(); ++i) {
    const mcv::Camera camera = Shrunk(rig[i], 160, 90);
    views.push_back({camera, mcv::RenderMask(camera, scene)});
    names.push_back(mcv::DefaultRigCameraName(static_cast<int>(i)));
  }
  mcv::MeasureParams params;
  params.estimator.points = 20000;
  params.estimator.threads = 1;
  std::string lines;
  for (int set = 0; set < 3; ++set) {
    params.estimator.seed = set;
    mcv::MeasurementRecord r = mcv::Measure(views, names, params);
    r.set_index = set;
    r.pts_ns = set * 33333333LL;
    r.running_time_ns = r.pts_ns;
    lines += r.ToJson() + "\n";
  }
  std::string per_object;
  for (int id = 0; id < 3; ++id) {
    params.estimator.seed = 10 + id;
    params.estimator.adjustment = 0.92;
    params.density_g_cm3 = 1.05;
    mcv::MeasurementRecord r = mcv::Measure(views, names, params);
    r.object_id = id;
    r.sets = {static_cast<uint64_t>(3 * id), static_cast<uint64_t>(3 * id + 1)};
    r.spread_mm3 = 150;
    per_object += r.ToJson() + "\n";
  }
  auto seed = [](int mode, const std::string& text) {
    std::vector<uint8_t> b{static_cast<uint8_t>(mode)};
    b.insert(b.end(), text.begin(), text.end());
    return b;
  };
  Write("fit_input", "every-set.jsonl", seed(0, lines));
  Write("fit_input", "per-object.jsonl", seed(0, per_object));
  views[2].mask.setTo(0);  // an empty view: volume 0, skipped by the fit
  Write("fit_input", "empty-view.jsonl",
        seed(0, mcv::Measure(views, names, params).ToJson() + "\n"));
  Write("fit_input", "refs.csv",
        seed(1, "# reference objects\nid,true_volume_cm3\n0,208.7\n1, 212.4\n2,199.0\n"));
  // A record's fields for the round trip (mode 2): arbitrary bytes.
  std::string fields = "\x02";
  for (int i = 0; i < 96; ++i) fields += static_cast<char>((i * 37 + 11) & 0xff);
  Write("fit_input", "round-trip", std::vector<uint8_t>(fields.begin(), fields.end()));
  // Golden records of the element (tests/golden): a mass (stratified), sets
  // and spread (per-object belt), a note (dev sequence).
  for (const char* golden : {"stratified", "per-object-belt", "dev-sequence"}) {
    std::ifstream in(source_root + "/tests/golden/records/" + golden + ".jsonl");
    if (!in) throw std::runtime_error(std::string("cannot read the golden ") + golden);
    std::ostringstream text;
    text << in.rdbuf();
    Write("fit_input", std::string("golden-") + golden + ".jsonl", seed(0, text.str()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SOURCE_ROOT OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  cv::setNumThreads(1);
  g_out = argv[2];
  mkdir(g_out.c_str(), 0755);
  try {
    CalibrationSeeds(argv[1]);
    MeshSeeds();
    ChessboardSeeds();
    SegmentationSeeds();
    MeasureSeeds();
    FitInputSeeds(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz-make-seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
