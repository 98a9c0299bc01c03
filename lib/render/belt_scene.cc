// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "render/belt_scene.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include "core/calibration.h"

namespace mcv {

namespace {

std::shared_ptr<const Shape> BuildSolid(const BeltSceneSpec& s) {
  const Pose pose = Pose::FromYawRollPitch(s.orientation[0], s.orientation[1], s.orientation[2],
                                           cv::Vec3d(0, 0, 0));
  switch (s.solid) {
    case SolidKind::kSphere:
      if (!(s.radius > 0)) throw std::invalid_argument("property 'radius' must be positive");
      return MakeSphere(pose.t, s.radius);
    case SolidKind::kEllipsoid: return MakeEllipsoid(pose, s.semi_axes);
    case SolidKind::kSuperquadric: return MakeSuperquadric(pose, s.semi_axes, s.e1, s.e2);
    case SolidKind::kMesh:
    default: {
      if (s.mesh.empty())
        throw std::invalid_argument("shape=mesh needs the 'mesh' property (an OBJ or STL file)");
      TriangleMesh mesh = LoadMesh(s.mesh);  // names the file
      try {
        return MakeMesh(pose, std::move(mesh));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(s.mesh + ": " + e.what());
      }
    }
  }
}

}  // namespace

BeltScene::BeltScene(const BeltSceneSpec& spec) : spec_(spec), solid_(BuildSolid(spec)) {
  lowest_ = solid_->Bounds().lo[2];
}

cv::Vec3d BeltScene::Origin(double dx) const {
  if (spec_.position_set)
    return cv::Vec3d(spec_.position[0] + dx, spec_.position[1], spec_.position[2]);
  const cv::Vec3d centre = DefaultRigCentre();
  return cv::Vec3d(centre[0] + dx, centre[1], -lowest_);
}

std::shared_ptr<const Shape> BeltScene::FirstObject() const { return solid_->MovedTo(Origin(0.0)); }

cv::Mat BeltScene::Render(const Camera& camera, double seconds) const {
  Scene scene;
  scene.style = spec_.style;
  const double travel = spec_.belt_speed * seconds;
  for (int k = 0; k < spec_.count; k++)
    scene.Add(solid_->MovedTo(Origin(travel - k * spec_.spacing)));
  switch (spec_.output) {
    case SceneOutput::kMask: return RenderMask(camera, scene);
    case SceneOutput::kBackground: return RenderBackground(camera, scene, spec_.options);
    case SceneOutput::kImage:
    default: return RenderBGR(camera, scene, spec_.options);
  }
}

Camera ResolveSceneCamera(const std::string& calibration, const std::string& rig, int index) {
  if (!calibration.empty() && !rig.empty())
    throw std::invalid_argument("set either 'calibration' (" + calibration + ") or 'rig' (" + rig +
                                ") + 'camera', not both");
  if (!calibration.empty()) return LoadCamera(calibration);
  const std::vector<Camera> cameras = rig.empty() ? DefaultRig() : LoadRig(rig);
  const std::string source = rig.empty() ? "the default rig" : "rig file " + rig;
  if (index < 0 || index >= static_cast<int>(cameras.size()))
    throw std::out_of_range("property 'camera' = " + std::to_string(index) + " is out of range: " +
                            source + " has cameras 0.." + std::to_string(cameras.size() - 1));
  return cameras[index];
}

}  // namespace mcv
