// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
#include "render/renderer.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mcv {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGoldenAngle = 2.39996322972865332;  // pi (3 - sqrt 5)

struct StyleParams {
  double ambient;       // objects: fraction of the light that reaches every surface
  double belt_ambient;  // the same for the belt (light scattered by the hall)
  bool shadows;         // cast shadow rays (object on belt, self-shadowing)
  bool belt_edges;      // a finite grey belt with black beyond it
  double belt_albedo;   // where there are no edges, the whole plane
};

StyleParams ParamsFor(const Scene& scene) {
  if (scene.style == SceneStyle::kRealistic)
    return StyleParams{0.04, 0.3, true, true, scene.belt_albedo};
  // The paper's lab: a black belt, a bright object lit from above with a
  // generous ambient term, no visible shadow.
  return StyleParams{0.25, 0.25, false, false, 0.0012};
}

double SrgbFromLinear(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
}

class Tracer {
 public:
  Tracer(const Scene& scene) : scene_(scene), style_(ParamsFor(scene)) {
    const int n = style_.shadows ? std::max(1, scene.light_samples) : 1;
    // Points on the light disc: a Vogel (golden-angle) spiral, evenly
    // spread, the same for every shaded point (smooth penumbrae, no noise).
    for (int k = 0; k < n; ++k) {
      const double r = scene.light_radius_mm * std::sqrt((k + 0.5) / n);
      const double a = k * kGoldenAngle;
      light_points_.push_back(scene.light_centre_mm +
                              cv::Vec3d(r * std::cos(a), r * std::sin(a), 0));
    }
    for (const auto& obj : scene.objects) {
      const Aabb b = obj->Bounds();
      bounds_.push_back(b);
      cv::Vec3d c;
      double r;
      obj->BoundingSphere(&c, &r);
      sphere_centres_.push_back(c);
      sphere_radii_.push_back(r * (1 + 1e-9) + 1e-9);
    }
    double size = 1;
    for (const auto& b : bounds_) size = std::max(size, cv::norm(b.hi - b.lo));
    eps_ = 1e-6 * size;
  }

  int NumLightPoints() const { return static_cast<int>(light_points_.size()); }

  // Nearest object hit along the ray (any s > 0).
  bool HitObject(const Ray& ray, double s_max, double* s, cv::Vec3d* normal, int* which) const {
    bool hit = false;
    double best = s_max;
    for (size_t i = 0; i < scene_.objects.size(); ++i) {
      double lo = 0, hi = best;
      if (!bounds_[i].ClipRay(ray, &lo, &hi)) continue;
      double si;
      cv::Vec3d ni;
      if (scene_.objects[i]->Intersect(ray, 0, &si, &ni) && si < best) {
        best = si, *normal = ni, *which = static_cast<int>(i), hit = true;
      }
    }
    *s = best;
    return hit;
  }

  // Any object between p and the light point q?
  bool Occluded(const cv::Vec3d& p, const cv::Vec3d& q) const {
    const cv::Vec3d d = q - p;
    const double len = cv::norm(d);
    const Ray ray{p, d / len};
    for (size_t i = 0; i < scene_.objects.size(); ++i) {
      double lo = eps_, hi = len;
      if (!bounds_[i].ClipRay(ray, &lo, &hi)) continue;
      if (scene_.objects[i]->HitsSegment(ray, eps_, len)) return true;
    }
    return false;
  }

  // Can object i shadow p from some point of the light? True unless the
  // cone from p around the light disc misses the object's bounding sphere.
  bool MayShadow(const cv::Vec3d& p, size_t i) const {
    const cv::Vec3d to_obj = sphere_centres_[i] - p;
    const double d_obj = cv::norm(to_obj);
    if (d_obj <= sphere_radii_[i]) return true;
    const cv::Vec3d to_light = scene_.light_centre_mm - p;
    const double d_light = cv::norm(to_light);
    if (d_light <= scene_.light_radius_mm) return true;
    // Cones around p -> object (half-angle a) and p -> light (half-angle
    // b) overlap iff the angle between their axes is <= a + b, i.e.
    // cos(angle) >= cos(a + b) = cos a cos b - sin a sin b.
    const double sin_a = sphere_radii_[i] / d_obj, sin_b = scene_.light_radius_mm / d_light;
    const double cos_a = std::sqrt(1 - sin_a * sin_a), cos_b = std::sqrt(1 - sin_b * sin_b);
    const double cos_sum = cos_a * cos_b - sin_a * sin_b;
    if (cos_sum <= 0) return true;  // a + b >= 90 degrees: be conservative
    return to_obj.dot(to_light) / (d_obj * d_light) >= cos_sum - 1e-12;
  }

  // Irradiance factor (0..1) at p with normal n: Lambert's cosine averaged
  // over light points first, first + stride, ... (the subsamples of a pixel
  // share out the light points), with shadows and inverse-square falloff
  // relative to the point straight below the light on the belt.
  double Irradiance(const cv::Vec3d& p, const cv::Vec3d& n, int first, int stride) const {
    const double h2 = scene_.light_centre_mm[2] * scene_.light_centre_mm[2];
    const int count = NumLightPoints();
    bool may_shadow = false;
    if (style_.shadows)
      for (size_t i = 0; i < scene_.objects.size() && !may_shadow; ++i)
        may_shadow = MayShadow(p, i);
    if (!may_shadow && count / stride > 8) {
      // Unshadowed, the irradiance is smooth: 8 of the spread-out points
      // integrate it to well under a grey level (and 4x faster).
      stride = count / 8;
      first = 0;
    }
    double sum = 0;
    int used = 0;
    for (int k = first % count; k < count; k += stride) {
      ++used;
      const cv::Vec3d& q = light_points_[k];
      cv::Vec3d l = q - p;
      const double d2 = l.dot(l);
      l /= std::sqrt(d2);
      const double cos_surface = n.dot(l);
      if (cos_surface <= 0) continue;
      const double cos_light = l[2];  // the disc faces down
      if (cos_light <= 0) continue;
      if (may_shadow && Occluded(p + eps_ * n, q)) continue;
      sum += cos_surface * cos_light * h2 / d2;
    }
    return used > 0 ? std::min(1.0, sum / used) : 0.0;
  }

  // Linear BGR radiance seen along the ray.
  cv::Vec3d Radiance(const Ray& ray, bool with_objects, int first_light, int light_stride) const {
    double s_belt = kInf;
    if (ray.direction[2] < 0 && ray.origin[2] > 0) s_belt = -ray.origin[2] / ray.direction[2];
    double s;
    cv::Vec3d n;
    int which = -1;
    if (with_objects && HitObject(ray, s_belt, &s, &n, &which)) {
      const cv::Vec3d p = ray.At(s);
      if (n.dot(ray.direction) > 0) n = -n;  // seen from inside (camera in the object)
      const double e = style_.ambient +
                       (1 - style_.ambient) * Irradiance(p, n, first_light, light_stride);
      const cv::Vec3d albedo = which < static_cast<int>(scene_.colours_bgr.size())
                                   ? scene_.colours_bgr[which]
                                   : cv::Vec3d(0.03, 0.20, 0.75);
      return albedo * e;
    }
    if (s_belt == kInf) return cv::Vec3d(0, 0, 0);  // above the horizon: dark hall
    const cv::Vec3d p = ray.At(s_belt);
    double albedo = style_.belt_albedo;
    if (style_.belt_edges && std::fabs(p[1] - scene_.belt_centre_y_mm) > scene_.belt_half_width_mm)
      albedo = scene_.floor_albedo;
    const double e = style_.belt_ambient +
                     (1 - style_.belt_ambient) *
                         Irradiance(p, cv::Vec3d(0, 0, 1), first_light, light_stride);
    return cv::Vec3d(albedo, albedo, albedo) * e;
  }

 private:
  const Scene& scene_;
  StyleParams style_;
  std::vector<cv::Vec3d> light_points_;
  std::vector<Aabb> bounds_;
  std::vector<cv::Vec3d> sphere_centres_;  // bounding spheres of the objects
  std::vector<double> sphere_radii_;
  double eps_;
};

void CheckCamera(const Camera& camera) {
  if (camera.width <= 0 || camera.height <= 0)
    throw std::invalid_argument("render: camera has no image size");
}

cv::Mat Render(const Camera& camera, const Scene& scene, const RenderOptions& options,
               bool with_objects) {
  CheckCamera(camera);
  const int ss = std::clamp(options.supersample, 1, 16);
  const Tracer tracer(scene);
  // The ss * ss subsamples of a pixel share out the light points (each
  // pixel still averages all of them) unless there are fewer points.
  const int n_sub = ss * ss;
  const int stride = std::min(n_sub, tracer.NumLightPoints());
  cv::Mat3f linear(camera.height, camera.width);
  cv::parallel_for_(cv::Range(0, camera.height), [&](const cv::Range& rows) {
    for (int row = rows.start; row < rows.end; ++row) {
      cv::Vec3f* out = linear.ptr<cv::Vec3f>(row);
      for (int col = 0; col < camera.width; ++col) {
        cv::Vec3d sum(0, 0, 0);
        for (int i = 0; i < ss; ++i)
          for (int j = 0; j < ss; ++j) {
            const cv::Point2d px(col + (j + 0.5) / ss - 0.5, row + (i + 0.5) / ss - 0.5);
            const int sub = i * ss + j;
            // Rotate the assignment from pixel to pixel so no subsample
            // position always sees the same light points.
            const int first = (sub + col + 3 * row) % n_sub;
            sum += tracer.Radiance(camera.WorldRayFromImg(px), with_objects,
                                   stride == n_sub ? first : 0, stride == n_sub ? n_sub : 1);
          }
        sum /= static_cast<double>(ss * ss);
        for (int c = 0; c < 3; ++c)
          out[col][c] = static_cast<float>(255.0 * SrgbFromLinear(sum[c]));
      }
    }
  });
  if (options.blur_sigma > 0) cv::GaussianBlur(linear, linear, cv::Size(), options.blur_sigma);
  if (options.noise_sigma > 0) {
    cv::Mat3f noise(linear.size());
    cv::RNG rng(options.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    linear += noise;
  }
  cv::Mat bgr;
  linear.convertTo(bgr, CV_8UC3);  // rounds and saturates
  return bgr;
}

}  // namespace

void Scene::Add(std::shared_ptr<const Shape> object, const cv::Vec3d& colour_bgr) {
  colours_bgr.resize(objects.size(), cv::Vec3d(0.03, 0.20, 0.75));
  objects.push_back(std::move(object));
  colours_bgr.push_back(colour_bgr);
}

cv::Mat RenderBGR(const Camera& camera, const Scene& scene, const RenderOptions& options) {
  return Render(camera, scene, options, true);
}

cv::Mat RenderBackground(const Camera& camera, const Scene& scene, const RenderOptions& options) {
  Scene empty = scene;
  empty.objects.clear();
  empty.colours_bgr.clear();
  return Render(camera, empty, options, false);
}

cv::Mat RenderMask(const Camera& camera, const Scene& scene) {
  CheckCamera(camera);
  const Tracer tracer(scene);
  cv::Mat1b mask(camera.height, camera.width);
  cv::parallel_for_(cv::Range(0, camera.height), [&](const cv::Range& rows) {
    for (int row = rows.start; row < rows.end; ++row) {
      uint8_t* out = mask.ptr<uint8_t>(row);
      for (int col = 0; col < camera.width; ++col) {
        const Ray ray = camera.WorldRayFromImg(cv::Point2d(col, row));
        double s;
        cv::Vec3d n;
        int which;
        out[col] = tracer.HitObject(ray, kInf, &s, &n, &which) ? 255 : 0;
      }
    }
  });
  return mask;
}

}  // namespace mcv
