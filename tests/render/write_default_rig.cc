// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Writes the default rig's calibration files (renderer.h DefaultRig()):
//   write_default_rig OUTDIR   ->  OUTDIR/default-rig.yml, OUTDIR/cam0.yml .. cam4.yml
// The shipped calibration/rig/ files were written by this program; the
// render_rig test checks that they still load as DefaultRig().
#include "core/calibration.h"
#include "render/renderer.h"

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  try {
    const std::vector<mcv::Camera> rig = mcv::DefaultRig();
    mcv::SaveRig(dir + "/default-rig.yml", rig);
    for (size_t i = 0; i < rig.size(); ++i)
      mcv::SaveCamera(dir + "/cam" + std::to_string(i) + ".yml", rig[i]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
