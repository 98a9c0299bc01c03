// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// The cameras of a rig as one canonical text, the input of the record's
// `calibration` hash (docs/RECORD.md): the same cameras give the same text
// whichever file, rig or inline matrices they were read from.
#pragma once

#include "core/camera.h"

#include <string>
#include <vector>

namespace mcv {

// The numbers a measurement uses of each camera, in order (the pads'):
//   camera N
//   size W H
//   K k00 k01 ... k22             6 decimals (pixels)
//   distortion d0 d1 ...          9 decimals, trailing zeros dropped
//   R r00 r01 ... r22             9 decimals
//   t tx ty tz                    6 decimals (mm, so a nanometre)
// each line ending in '\n'. Fixed decimals (not significant digits) so that a
// rotation read as a matrix and one made from a rotation vector, whose zero
// entries differ by 1e-17, give the same text; "-0.000..." is written
// "0.000...". A camera that is not known yet (null) is "camera N none".
// The reprojection error and where a camera came from are not part of it.
std::string CanonicalCameras(const std::vector<const Camera*>& cameras);

}  // namespace mcv
