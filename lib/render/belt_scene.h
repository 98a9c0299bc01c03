// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// The scene a synthetic camera source renders: `count` copies of one solid
// of known volume, one behind the other along the belt, standing still or
// carried along +x by the belt. The solid is built once (a mesh file read
// and its bounding volume hierarchy built once) and only moved from frame
// to frame. Millimetres and the world frame throughout (the belt plane is
// z = 0, z up).
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "core/camera.h"
#include "render/renderer.h"
#include "render/shapes.h"

namespace mcv {

enum class SolidKind { kSphere, kEllipsoid, kSuperquadric, kMesh };

enum class SceneOutput {
  kImage,       // the camera's image (BGR)
  kMask,        // the exact silhouette: 255 where the ray through the pixel centre hits
  kBackground,  // the empty belt, under the same render options
};

struct BeltSceneSpec {
  SolidKind solid = SolidKind::kSphere;
  double radius = 36.8;             // sphere, mm
  cv::Vec3d semi_axes{40, 30, 25};  // ellipsoid, superquadric: a, b, c, mm
  double e1 = 1, e2 = 1;            // superquadric exponents
  std::string mesh;                 // mesh: OBJ or STL file, mm
  cv::Vec3d orientation{0, 0, 0};   // yaw, roll, pitch, degrees
  // Where the first object's origin is. Unset: resting on the belt (its
  // lowest point at z = 0) under the default rig centre.
  bool position_set = false;
  cv::Vec3d position{0, 0, 0};
  SceneStyle style = SceneStyle::kSimple;
  SceneOutput output = SceneOutput::kImage;
  RenderOptions options;
  double belt_speed = 0;  // mm/s along +x; 0: the scene stands still
  int count = 1;          // objects, one behind the other along -x
  double spacing = 120;   // mm between consecutive objects' origins
};

class BeltScene {
 public:
  // Builds the solid. Throws std::invalid_argument for a setting that cannot
  // make one (its message names the property: 'radius', 'mesh'), and
  // std::runtime_error for a mesh file that cannot be read or is not a
  // closed mesh (its message names the file).
  explicit BeltScene(const BeltSceneSpec& spec);

  // The image `seconds` into the stream (all objects moved by
  // belt_speed * seconds), as spec.output says.
  cv::Mat Render(const Camera& camera, double seconds) const;

  // The first object where it stands at time 0.
  std::shared_ptr<const Shape> FirstObject() const;

  const BeltSceneSpec& spec() const { return spec_; }

 private:
  cv::Vec3d Origin(double dx) const;

  BeltSceneSpec spec_;
  std::shared_ptr<const Shape> solid_;  // turned, origin at the world origin
  double lowest_ = 0;                   // its lowest point's z
};

// The camera a source renders: the one-camera file `calibration`, or camera
// `index` of the rig file `rig`, or of the default rig when neither is set.
// Throws CalibrationError (file and key), std::invalid_argument when both
// files are set, std::out_of_range when the rig has no camera `index` (the
// message names the property 'camera').
Camera ResolveSceneCamera(const std::string& calibration, const std::string& rig, int index);

}  // namespace mcv
