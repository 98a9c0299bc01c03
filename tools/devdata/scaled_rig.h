// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The default rig (render/renderer.h's DefaultRig, 1280x720) at another
// image width, for renders of our own at the development sequence's size.
#pragma once

#include "core/camera.h"

#include <vector>

namespace mcv::devdata {

// DefaultRig() at `width` px: 1280 gives it unchanged; another width gives a
// 4:3 image (640 -> 640x480, the webcam's frame) with the focal lengths
// scaled by width / 1280 and the principal point at the image centre.
std::vector<Camera> DefaultRigAt(int width);

}  // namespace mcv::devdata
