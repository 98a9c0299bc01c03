// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Writes a closed test mesh for mcvscenesrc's shape=mesh (benchmarks and
// manual checks): the "potato" of shapes.h, MakeBumpyMesh(radius, 0.25,
// subdivisions, seed 7), 20 * 4^subdivisions triangles.
//   write_test_mesh FILE.obj|FILE.stl [subdivisions = 5] [radius mm = 30]
#include "render/shapes.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s FILE.obj|FILE.stl [subdivisions] [radius]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  const int subdivisions = argc > 2 ? std::atoi(argv[2]) : 5;
  const double radius = argc > 3 ? std::atof(argv[3]) : 30.0;
  if (subdivisions < 0 || subdivisions > 8 || !(radius > 0)) {
    std::fprintf(stderr, "%s: subdivisions 0..8 and a positive radius\n", argv[0]);
    return 2;
  }
  try {
    const mcv::TriangleMesh mesh = mcv::MakeBumpyMesh(radius, 0.25, subdivisions, 7);
    const bool stl = path.size() > 4 && path.compare(path.size() - 4, 4, ".stl") == 0;
    if (stl) mcv::SaveMeshStl(path, mesh, true);
    else mcv::SaveMeshObj(path, mesh);
    std::printf("%s: %zu triangles, %.3f cm^3\n", path.c_str(), mesh.triangles.size(),
                mesh.VolumeMm3() / 1000);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
  return 0;
}
