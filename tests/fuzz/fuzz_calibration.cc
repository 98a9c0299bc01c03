// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The calibration and rig loader (core/calibration.h) on any file bytes:
// the input's first byte picks the file's suffix (.yml, .xml, .json; the
// reader follows the name) and whether it is read as a rig or as one
// camera; the rest is the file. The loader either returns cameras that pass
// ValidateCamera, or throws CalibrationError naming the file: any other
// exception, or a crash, is a finding.
#include "core/calibration.h"
#include "fuzz_input.h"
#include "fuzz_target.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <exception>
#include <string>
#include <vector>

MCV_FUZZ_OPENCV_ONE_THREAD()

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const mcv::fuzz::ScratchFile file = mcv::fuzz::WriteScratchFile(
      data, size, {".yml", ".xml", ".json", ".yaml"});
  const std::string& path = file.path;
  const bool rig = (file.choice >> 2) & 1;
  try {
    std::vector<mcv::Camera> cameras;
    if (rig) {
      cameras = mcv::LoadRig(path);
      MCV_FUZZ_CHECK(!cameras.empty(), "LoadRig returned no camera without an error");
    } else {
      cameras.push_back(mcv::LoadCamera(path));
    }
    for (const mcv::Camera& camera : cameras) {
      // What the loader returns must be usable as it is.
      try {
        mcv::ValidateCamera(camera, path);
      } catch (const mcv::CalibrationError& e) {
        MCV_FUZZ_CHECK(false, "a loaded camera fails ValidateCamera: %s", e.what());
      }
      // Project the image centre's ray and back: finite for a valid camera.
      const mcv::Ray ray = camera.WorldRayFromImg({camera.width / 2.0, camera.height / 2.0});
      MCV_FUZZ_CHECK(std::isfinite(ray.origin[0]) && std::isfinite(ray.direction[2]),
                     "non-finite ray from a validated camera");
    }
  } catch (const mcv::CalibrationError& e) {
    MCV_FUZZ_CHECK(e.file() == path, "CalibrationError names %s, not the file", e.file().c_str());
  } catch (const std::exception& e) {
    MCV_FUZZ_CHECK(false, "the loader threw something else than CalibrationError: %s", e.what());
  }
  std::remove(path.c_str());
  return 0;
}
