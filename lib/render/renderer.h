// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Ray-cast rendering of shapes on the belt from calibrated cameras: the
// "simulation" of the paper, with exact silhouettes for tests.
//
// Every pixel is ray-cast through Camera::WorldRayFromImg (so lens
// distortion is applied exactly). The belt is the plane z = 0; light comes
// from a disc-shaped area light above the rig. Shading is computed in linear
// light and written as 8-bit sRGB.
#pragma once

#include "core/camera.h"
#include "render/shapes.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace mcv {

enum class SceneStyle {
  kSimple,     // black belt, bright diffuse objects: the paper's lab set-up
  kRealistic,  // dark-grey belt, black side walls, soft shadow, dark undersides
};

struct Scene {
  std::vector<std::shared_ptr<const Shape>> objects;
  std::vector<cv::Vec3d> colours_bgr;  // per object, 0..1 (default orange)
  SceneStyle style = SceneStyle::kSimple;
  double belt_half_width_mm = 230;  // belt spans |y - belt_centre_y| <= half width
                                    // (230: the dev rig's belt, fitted to its images)
  double belt_centre_y_mm = -50;

  // Added: the light and the materials. Colours are linear reflectances
  // (0..1); the defaults give a belt of about sRGB 36 under the light and
  // a black (sRGB ~8) floor beyond the belt edges in kRealistic.
  cv::Vec3d light_centre_mm = cv::Vec3d(0, -110, 650);  // disc centre, facing down
  double light_radius_mm = 200;  // kRealistic: soft shadows (0 = point light)
  int light_samples = 32;        // kRealistic: shadow rays per shaded point
  double belt_albedo = 0.021;    // kRealistic belt
  double floor_albedo = 0.0025;  // kRealistic: beyond the belt edges
  // Adds an object with its colour (default orange).
  void Add(std::shared_ptr<const Shape> object,
           const cv::Vec3d& colour_bgr = cv::Vec3d(0.03, 0.20, 0.75));
};

struct RenderOptions {
  double noise_sigma = 0;  // Gaussian pixel noise, grey levels
  double blur_sigma = 0;   // Gaussian blur, px
  int supersample = 1;     // rays per pixel side (anti-aliased edges when > 1)
  uint64_t seed = 1;
};

// 8-bit BGR image of the scene as the camera sees it (distortion applied).
cv::Mat RenderBGR(const Camera& camera, const Scene& scene, const RenderOptions& options = {});
// Exact silhouette: 255 where the ray through the pixel centre hits any object.
cv::Mat RenderMask(const Camera& camera, const Scene& scene);
// The empty belt under the same options (for background references).
cv::Mat RenderBackground(const Camera& camera, const Scene& scene,
                         const RenderOptions& options = {});

// The default five-camera rig: camera 0 above the belt looking down, cameras
// 1..4 around it at 90 degrees (east, north, west, south), tilted down,
// 1280x720, webcam-like field of view, all looking at the rig centre.
// Camera 0 is 365 mm above the rig centre; cameras 1..4 are 350 mm from it,
// 40, 39, 41 and 42 degrees below horizontal; fx = fy = 1000 px (65.2
// degrees horizontal field of view), principal point at the image centre
// (639.5, 359.5), no distortion. Shipped as calibration/rig/default-rig.yml
// and calibration/rig/cam0.yml .. cam4.yml.
std::vector<Camera> DefaultRig();
// The rig centre on the belt (where the default ball rests): (80, -50, 0).
cv::Vec3d DefaultRigCentre();
// The paper's ball: radius 36.8 mm resting on the belt under the rig centre.
std::unique_ptr<Shape> PaperBall();
// Names of the default rig's cameras: "top", "east", "north", "west", "south".
const char* DefaultRigCameraName(int index);

}  // namespace mcv
