// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "devdata.h"

#include "core/calibration.h"

#include <opencv2/core/persistence.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>

namespace mcv::devdata {

namespace {

std::string Message(const std::string& file, const std::string& key, const std::string& what) {
  return file + (key.empty() ? "" : ": key '" + key + "'") + ": " + what;
}

cv::FileStorage Open(const std::string& file) {
  cv::FileStorage fs;
  try {
    if (fs.open(file, cv::FileStorage::READ) && fs.isOpened()) return fs;
  } catch (const cv::Exception& e) {
    throw DevDataError(file, "", "cannot be read (" + e.err + ")");
  }
  throw DevDataError(file, "", "cannot be read");
}

std::vector<std::string> Strings(const cv::FileNode& n) {
  std::vector<std::string> out;
  for (auto it = n.begin(); it != n.end(); ++it) out.push_back(static_cast<std::string>(*it));
  return out;
}

double Number(const cv::FileNode& parent, const char* key, const std::string& file,
              const std::string& where) {
  const cv::FileNode n = parent[key];
  if (!n.isReal() && !n.isInt()) throw DevDataError(file, where + key, "missing or not a number");
  return static_cast<double>(n);
}

}  // namespace

DevDataError::DevDataError(const std::string& file, const std::string& key, const std::string& what)
    : std::runtime_error(Message(file, key, what)) {}

std::string DirFromEnv() {
  const char* dir = std::getenv("MCV_DEV_DATA");
  return dir ? dir : "";
}

std::vector<Camera> LoadCameras(const std::string& file) { return LoadRig(file, "cam"); }

std::vector<DevCamera> LoadNamedCameras(const std::string& file) {
  const std::vector<Camera> cams = LoadCameras(file);
  const cv::FileStorage fs = Open(file);
  std::vector<DevCamera> out;
  for (size_t i = 0; i < cams.size(); ++i) {
    DevCamera d;
    d.key = "cam" + std::to_string(i);
    d.index = static_cast<int>(i);
    const cv::FileNode name = fs[d.key]["name"];
    d.name = name.isString() ? static_cast<std::string>(name) : d.key;
    d.camera = cams[i];
    out.push_back(d);
  }
  return out;
}

std::string CameraKeyOf(const std::string& path) {
  static const std::regex re("(^|[_/])(cam[0-9]+)(_|\\.|$)");
  std::smatch m;
  const std::string base = std::filesystem::path(path).filename().string();
  return std::regex_search(base, m, re) ? m[2].str() : "";
}

std::vector<DevScene> LoadScenes(const std::string& dir) {
  const std::string file = dir + "/ground_truth.json";
  const cv::FileStorage gt = Open(file);
  std::vector<DevScene> out;
  const cv::FileNode root = gt.root();
  for (auto top = root.begin(); top != root.end(); ++top) {
    const cv::FileNode list = *top;
    if (!list.isSeq()) continue;
    for (auto it = list.begin(); it != list.end(); ++it) {
      const cv::FileNode s = *it;
      if (!s.isMap() || !s["images"].isSeq() || !s["masks"].isSeq()) continue;
      DevScene scene;
      scene.list = list.name();
      scene.id = static_cast<std::string>(s["id"]);
      const std::string where = scene.list + "[" + scene.id + "].";
      scene.object = s["object"].empty() ? "" : static_cast<std::string>(s["object"]);
      scene.has_volume = !s["volume_mm3"].empty() && s["volume_mm3"].isReal();
      if (scene.has_volume) scene.exact_mm3 = static_cast<double>(s["volume_mm3"]);
      const cv::FileNode hull = s["visual_hull"];
      if (!hull.empty()) {
        scene.hull_mm3 = Number(hull, "volume_mm3", file, where + "visual_hull.");
        if (!hull["numerical_error_mm3"].empty())
          scene.hull_err_mm3 = Number(hull, "numerical_error_mm3", file, where + "visual_hull.");
      }
      scene.images = Strings(s["images"]);
      scene.masks = Strings(s["masks"]);
      if (scene.images.size() != scene.masks.size())
        throw DevDataError(file, where + "masks",
                           "scene '" + scene.id + "' lists " + std::to_string(scene.images.size()) +
                               " images but " + std::to_string(scene.masks.size()) + " masks");
      if (s["backgrounds"].isSeq()) scene.backgrounds = Strings(s["backgrounds"]);
      for (auto m = s["mask_pixels"].begin(); m != s["mask_pixels"].end(); ++m)
        scene.mask_pixels.push_back(static_cast<int>(*m));
      out.push_back(scene);
    }
  }
  return out;
}

DevScene FindScene(const std::string& dir, const std::string& id) {
  for (const DevScene& s : LoadScenes(dir))
    if (s.id == id) return s;
  throw DevDataError(dir + "/ground_truth.json", "", "holds no scene '" + id + "'");
}

std::string BackgroundOf(const DevScene& scene, size_t i) {
  if (i < scene.backgrounds.size()) return scene.backgrounds[i];
  std::string base = std::filesystem::path(scene.images.at(i)).filename().string();
  if (base.rfind("rgb_", 0) == 0) base = base.substr(4);
  return "background/" + base;
}

DevBoard LoadBoard(const std::string& dir) {
  const std::string file = dir + "/ground_truth.json";
  const cv::FileStorage gt = Open(file);
  const cv::FileNode b = gt["board"];
  if (b.empty() || b["inner_corners"].size() != 2 || b["square_mm"].empty())
    throw DevDataError(file, "", "no board.inner_corners / board.square_mm");
  DevBoard board;
  board.cols = static_cast<int>(b["inner_corners"][0]);
  board.rows = static_cast<int>(b["inner_corners"][1]);
  board.square_mm = static_cast<double>(b["square_mm"]);
  return board;
}

DevSequence LoadSequence(const std::string& dir) {
  const std::string file = dir + "/seq_ground_truth.json";
  const cv::FileStorage gt = Open(file);
  const cv::FileNode seq = gt["sequences"][0];
  if (!seq.isMap()) throw DevDataError(file, "sequences", "holds no sequence");
  DevSequence out;
  out.id = static_cast<std::string>(seq["id"]);
  out.frames = static_cast<int>(Number(seq, "n_frames", file, "sequences[0]."));
  out.fps = Number(seq, "fps", file, "sequences[0].");
  for (auto it = seq["objects"].begin(); it != seq["objects"].end(); ++it) {
    DevSequence::Object o;
    o.object = static_cast<std::string>((*it)["object"]);
    o.index = static_cast<int>((*it)["index"]);
    o.volume_mm3 = Number(*it, "volume_mm3", file, "sequences[0].objects[].");
    out.objects.push_back(o);
  }
  out.position.resize(out.objects.size());
  const cv::FileNode frames = seq["frames"];
  for (auto it = frames.begin(); it != frames.end(); ++it) {
    const int f = static_cast<int>((*it)["index"]);
    const cv::FileNode objects = (*it)["objects"];
    for (auto o = objects.begin(); o != objects.end(); ++o) {
      const int j = static_cast<int>((*o)["index"]);
      std::vector<double> t;
      (*o)["t"] >> t;
      const std::string key = "sequences[0].frames[" + std::to_string(f) + "].objects[" +
                              std::to_string(j) + "]";
      if (j < 0 || j >= static_cast<int>(out.objects.size()))
        throw DevDataError(file, key + ".index", "names no object of the sequence");
      if (t.size() != 3) throw DevDataError(file, key + ".t", "is not a position (x, y, z)");
      out.position[j][f] = cv::Vec3d(t[0], t[1], t[2]);
    }
  }
  return out;
}

namespace {

std::string Frame(int frame, const char* ext) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%03d.%s", frame, ext);
  return name;
}

}  // namespace

std::string SequenceFrame(const std::string& dir, const std::string& id, const std::string& camera,
                          int frame) {
  return dir + "/seq/" + id + "/" + camera + "/" + Frame(frame, "jpg");
}

std::string SequenceMask(const std::string& dir, const std::string& id, const std::string& camera,
                         int frame) {
  return dir + "/seq/" + id + "/mask_" + camera + "/" + Frame(frame, "png");
}

std::string SequenceBackground(const std::string& dir, const std::string& camera) {
  return dir + "/background_seq/" + camera + ".jpg";
}

}  // namespace mcv::devdata
