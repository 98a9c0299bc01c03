// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
// Solid shapes of known volume for the synthetic renderer and for tests:
// an exact inside test, a ray intersection, an axis-aligned bound, a volume.
//
// Every shape lives in the world frame (README, "Units and frames": millimetres, z up).
// Posed shapes are defined in their own object frame and placed by a rigid
// Pose (X_world = R * X_object + t), so ray parameters (distances) are the
// same in both frames.
#pragma once

#include "core/camera.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mcv {

struct Aabb {
  cv::Vec3d lo;
  cv::Vec3d hi;

  bool Contains(const cv::Vec3d& x) const {
    return x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1] && x[2] >= lo[2] &&
           x[2] <= hi[2];
  }
  // Slab test: the ray's parameter interval inside the box, clipped to
  // [*s_enter, *s_exit] on input. Returns false when it is empty.
  bool ClipRay(const Ray& ray, double* s_enter, double* s_exit) const;
};

// A rigid pose: X_world = R * X_object + t.
struct Pose {
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t = cv::Vec3d(0, 0, 0);
  // R = Rz(yaw) * Rx(roll) * Ry(pitch), angles in degrees.
  static Pose FromYawRollPitch(double yaw_deg, double roll_deg, double pitch_deg,
                               const cv::Vec3d& t);

  cv::Vec3d WorldFromObject(const cv::Vec3d& x_object) const { return R * x_object + t; }
  cv::Vec3d ObjectFromWorld(const cv::Vec3d& x_world) const { return R.t() * (x_world - t); }
  Ray ObjectFromWorld(const Ray& ray) const {
    return Ray{R.t() * (ray.origin - t), R.t() * ray.direction};
  }
};

class Shape {
 public:
  virtual ~Shape() = default;
  virtual bool Inside(const cv::Vec3d& x_world) const = 0;
  // Nearest intersection with s > s_min; fills the distance and the outward
  // unit normal at the hit (for meshes: the normal interpolated from the
  // vertex normals, for smooth shading; the face normal at creases).
  virtual bool Intersect(const Ray& ray, double s_min, double* s, cv::Vec3d* normal) const = 0;
  virtual Aabb Bounds() const = 0;
  virtual double VolumeMm3() const = 0;  // exact (closed form, or divergence theorem)
  virtual std::string Describe() const = 0;
  // A sphere containing the solid (renderer's quick rejections); by
  // default the sphere around Bounds().
  virtual void BoundingSphere(cv::Vec3d* centre, double* radius) const;
  // Any intersection with s_min < s < s_max (shadow rays); by default
  // through Intersect, meshes stop at the first triangle found.
  virtual bool HitsSegment(const Ray& ray, double s_min, double s_max) const;
  // The same solid, turned the same way, with its object origin moved to
  // `origin` (world, mm; for a sphere, its centre): bit for bit the shape
  // that Make*() builds with that translation, without rebuilding what
  // does not depend on it (a mesh's triangles and bounding volume
  // hierarchy are shared, not copied). For scenes that move every frame.
  virtual std::unique_ptr<Shape> MovedTo(const cv::Vec3d& origin) const = 0;
};

std::unique_ptr<Shape> MakeSphere(const cv::Vec3d& centre, double radius);
// Semi-axes (a, b, c) along the object axes.
std::unique_ptr<Shape> MakeEllipsoid(const Pose& pose, const cv::Vec3d& semi_axes);
// (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) <= 1 (Barr's superquadric).
// e1 = e2 = 1 is the ellipsoid, e -> 0 the box, e1 = e2 = 2 the octahedron;
// exponents above 2 give non-convex (pinched) solids. Requires 0.02 <= e <= 4.
std::unique_ptr<Shape> MakeSuperquadric(const Pose& pose, const cv::Vec3d& semi_axes, double e1,
                                        double e2);
// Barr's closed form: V = 2 a b c e1 e2 B(e1/2 + 1, e1) B(e2/2, e2/2).
// (The factor is 2, not 2/3: with e1 = e2 = 1 it gives 4/3 pi a b c.)
double SuperquadricVolumeMm3(const cv::Vec3d& semi_axes, double e1, double e2);

struct TriangleMesh {
  std::vector<cv::Vec3d> vertices;   // object frame, mm
  std::vector<cv::Vec3i> triangles;  // counter-clockwise seen from outside
  double VolumeMm3() const;          // divergence theorem
  bool IsClosed() const;             // every edge shared by exactly two triangles
};

// Reads an OBJ (v / f lines) or STL (ASCII or binary) file; throws
// std::runtime_error naming the file and line on malformed input. STL
// vertices are welded (identical coordinates become one vertex), so a closed
// STL solid gives a closed mesh.
TriangleMesh LoadMesh(const std::string& path);
// Writers, for tests and tools; throw std::runtime_error naming the file.
void SaveMeshObj(const std::string& path, const TriangleMesh& mesh);
void SaveMeshStl(const std::string& path, const TriangleMesh& mesh, bool binary);
// The mesh is placed by the pose; ray queries use a bounding volume
// hierarchy, so 100k-triangle meshes render in well under a second. Throws
// std::invalid_argument when the mesh is empty or not closed (the inside test
// and the volume need a closed surface).
std::unique_ptr<Shape> MakeMesh(const Pose& pose, TriangleMesh mesh);

// Closed test meshes (object frame, centred near the origin), all
// counter-clockwise seen from outside.
// Icosahedron subdivided `subdivisions` times, vertices on the sphere.
TriangleMesh MakeIcosphere(double radius, int subdivisions);
// A "potato": an icosphere whose radius varies with direction by smooth
// random lobes, r(u) = radius * (1 + amplitude * f(u)) with |f| <= 1, star-
// shaped (so closed and simple) and non-convex for amplitude >~ 0.15.
TriangleMesh MakeBumpyMesh(double radius, double amplitude, int subdivisions, uint32_t seed);
// A dumbbell along the object x axis: a surface of revolution of length
// 2 * half_length whose radius is end_radius near the two ends and
// neck_radius at the middle (non-convex when neck_radius < end_radius).
TriangleMesh MakeDumbbellMesh(double half_length, double end_radius, double neck_radius,
                              int rings = 96, int segments = 96);

}  // namespace mcv
