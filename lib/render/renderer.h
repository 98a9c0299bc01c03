// Ray-cast rendering of shapes on the belt from calibrated cameras: the
// "simulation" of the paper, with exact silhouettes for tests.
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
  double belt_half_width_mm = 150;     // belt spans |y - belt_centre_y| <= half width
  double belt_centre_y_mm = -50;
};

struct RenderOptions {
  double noise_sigma = 0;   // Gaussian pixel noise, grey levels
  double blur_sigma = 0;    // Gaussian blur, px
  int supersample = 1;      // rays per pixel side (anti-aliased edges when > 1)
  uint64_t seed = 1;
};

// 8-bit BGR image of the scene as the camera sees it (distortion applied).
cv::Mat RenderBGR(const Camera& camera, const Scene& scene, const RenderOptions& options = {});
// Exact silhouette: 255 where the ray through the pixel centre hits any object.
cv::Mat RenderMask(const Camera& camera, const Scene& scene);
// The empty belt under the same options (for background references).
cv::Mat RenderBackground(const Camera& camera, const Scene& scene, const RenderOptions& options = {});

// The default five-camera rig: camera 0 above the belt looking down, cameras
// 1..4 around it at 90 degrees (east, north, west, south), tilted down,
// 1280x720, webcam-like field of view, all looking at the rig centre.
std::vector<Camera> DefaultRig();
// The rig centre on the belt (where the default ball rests).
cv::Vec3d DefaultRigCentre();
// The paper's ball: radius 36.8 mm resting on the belt under the rig centre.
std::unique_ptr<Shape> PaperBall();

}  // namespace mcv
