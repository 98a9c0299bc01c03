// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Sub-pixel silhouettes: a soft mask (per-pixel object coverage 0..255, as
// silhouettesegment soft-edges=true writes it) read as the issue-4 point
// test "interpolate the soft mask bilinearly at the projected point, inside
// where it is at least one half", turned into an ordinary hard View on an
// f-times finer pixel grid so the fast kernel (core/kernel.h) runs on it
// unchanged.
#pragma once

#include "core/view.h"

namespace mcv {

// The camera seen through an f-times finer pixel grid: with pixel centres at
// integers (README, "Units and frames"), a point at (u, v) on the original grid is at
// u' = f (u + 0.5) - 0.5, v' = f (v + 0.5) - 0.5 on the fine one, so
// fx' = f fx, fy' = f fy, skew' = f skew, cx' = f cx + (f - 1) / 2 (the same
// for cy); the image is f times wider and taller; distortion (which acts on
// normalised coordinates) and the pose are unchanged. Throws
// std::invalid_argument when factor < 1.
Camera FinerGridCamera(const Camera& camera, int factor);

// The equivalent hard View of a soft-mask View: the mask is interpolated
// bilinearly between pixel centres (replicating the outermost pixels beyond
// them) at every fine pixel centre and kept where the coverage is at least
// 128 (one half); the camera is FinerGridCamera(view.camera, factor). A point
// is then inside the returned View exactly when the bilinear interpolation of
// the soft mask at its projection, evaluated at the centre of the fine pixel
// it falls in, is at least one half: the boundary is located to 1/factor px.
// A hard (0/255) mask gives back the same silhouette up to its corners.
// factor = 1 returns the soft mask thresholded at 128. Throws
// std::invalid_argument when the mask is not CV_8UC1 of the camera's size or
// factor is outside 1..16.
View SubpixelView(const View& soft_view, int factor);

}  // namespace mcv
