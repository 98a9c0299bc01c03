// Solid shapes of known volume for the synthetic renderer and for tests:
// an exact inside test, a ray intersection, an axis-aligned bound, a volume.
#pragma once

#include "core/camera.h"

#include <memory>
#include <string>
#include <vector>

namespace mcv {

struct Aabb {
  cv::Vec3d lo;
  cv::Vec3d hi;
};

// A rigid pose: X_world = R * X_object + t.
struct Pose {
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t = cv::Vec3d(0, 0, 0);
  // R = Rz(yaw) * Rx(roll) * Ry(pitch), angles in degrees.
  static Pose FromYawRollPitch(double yaw_deg, double roll_deg, double pitch_deg,
                               const cv::Vec3d& t);
};

class Shape {
 public:
  virtual ~Shape() = default;
  virtual bool Inside(const cv::Vec3d& x_world) const = 0;
  // Nearest intersection with s > s_min; fills the distance and the outward
  // unit normal at the hit.
  virtual bool Intersect(const Ray& ray, double s_min, double* s, cv::Vec3d* normal) const = 0;
  virtual Aabb Bounds() const = 0;
  virtual double VolumeMm3() const = 0;  // exact (closed form, or divergence theorem)
  virtual std::string Describe() const = 0;
};

std::unique_ptr<Shape> MakeSphere(const cv::Vec3d& centre, double radius);
// Semi-axes (a, b, c) along the object axes.
std::unique_ptr<Shape> MakeEllipsoid(const Pose& pose, const cv::Vec3d& semi_axes);
// |x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) <= 1 (Barr's superquadric).
std::unique_ptr<Shape> MakeSuperquadric(const Pose& pose, const cv::Vec3d& semi_axes, double e1,
                                        double e2);

struct TriangleMesh {
  std::vector<cv::Vec3d> vertices;            // object frame, mm
  std::vector<cv::Vec3i> triangles;           // counter-clockwise seen from outside
  double VolumeMm3() const;                   // divergence theorem
  bool IsClosed() const;                      // every edge shared by exactly two triangles
};

// Reads an OBJ (v / f lines) or STL (ASCII or binary) file; throws
// std::runtime_error naming the file and line on malformed input.
TriangleMesh LoadMesh(const std::string& path);
std::unique_ptr<Shape> MakeMesh(const Pose& pose, TriangleMesh mesh);

}  // namespace mcv
