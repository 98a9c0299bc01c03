// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The mesh loader (render/shapes.h LoadMesh) on any file bytes: the first
// byte picks the suffix (.obj or .stl; STL ASCII or binary is told by the
// content), the rest is the file. LoadMesh either returns a mesh whose
// triangles index its vertices and whose coordinates are finite, or throws
// std::runtime_error naming the file. A closed mesh of moderate size is also
// built into a Shape (the bounding volume hierarchy), and its inside test,
// ray intersection and volume are queried.
#include "fuzz_input.h"
#include "fuzz_target.h"
#include "render/shapes.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

MCV_FUZZ_OPENCV_ONE_THREAD()

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string path =
      mcv::fuzz::WriteScratchFile(data, size, {".obj", ".stl", ".OBJ", ".STL"}).path;
  mcv::TriangleMesh mesh;
  bool loaded = false;
  try {
    mesh = mcv::LoadMesh(path);
    loaded = true;
  } catch (const std::runtime_error& e) {
    MCV_FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos,
                   "the error does not name the file: %s", e.what());
  } catch (const std::exception& e) {
    MCV_FUZZ_CHECK(false, "LoadMesh threw something else than runtime_error: %s", e.what());
  }
  std::remove(path.c_str());
  if (!loaded) return 0;

  const int n = static_cast<int>(mesh.vertices.size());
  for (const cv::Vec3d& v : mesh.vertices)
    MCV_FUZZ_CHECK(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]),
                   "a vertex with a non-finite coordinate");
  for (const cv::Vec3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      MCV_FUZZ_CHECK(t[k] >= 0 && t[k] < n, "triangle index %d of %d vertices", t[k], n);

  if (mesh.triangles.size() > 4096 || !mesh.IsClosed()) return 0;
  const double volume = mesh.VolumeMm3();
  MCV_FUZZ_CHECK(!std::isnan(volume), "NaN volume of a closed mesh of finite vertices");
  try {
    std::unique_ptr<mcv::Shape> shape = mcv::MakeMesh(mcv::Pose(), mesh);
    const mcv::Aabb box = shape->Bounds();
    const cv::Vec3d centre = (box.lo + box.hi) * 0.5;
    shape->Inside(centre);
    double s = 0;
    cv::Vec3d normal;
    const mcv::Ray ray{centre + cv::Vec3d(0, 0, 1e3 + std::abs(box.hi[2] - box.lo[2])),
                       cv::Vec3d(0, 0, -1)};
    if (shape->Intersect(ray, 0, &s, &normal)) {
      MCV_FUZZ_CHECK(std::isfinite(s), "non-finite hit distance");
    }
    shape->HitsSegment(ray, 0, 1e9);
    cv::Vec3d c;
    double r = 0;
    shape->BoundingSphere(&c, &r);
  } catch (const std::invalid_argument&) {
    // MakeMesh refuses a mesh it cannot use (documented).
  }
  return 0;
}
