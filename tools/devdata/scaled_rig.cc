// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "scaled_rig.h"

#include "render/renderer.h"

namespace mcv::devdata {

std::vector<Camera> DefaultRigAt(int width) {
  std::vector<Camera> rig = DefaultRig();
  if (width == 1280) return rig;
  const double s = width / 1280.0;
  const int height = width * 3 / 4;  // 640x480: the webcam's 4:3 frame, same focal length ratio
  for (Camera& c : rig) {
    c.width = width;
    c.height = height;
    c.K(0, 0) *= s;
    c.K(1, 1) *= s;
    c.K(0, 2) = (width - 1) / 2.0;
    c.K(1, 2) = (height - 1) / 2.0;
  }
  return rig;
}

}  // namespace mcv::devdata
