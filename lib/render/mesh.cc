// SPDX-License-Identifier: LGPL-2.1-or-later
// Copyright (C) 2026 gst-mcvolume developers
//
// Closed triangle meshes: the ray-query structure (MeshBvh) and the posed
// shape that shares it, OBJ and STL files, and the generated test meshes.
#include "render/shapes.h"

#include "render/shape_util.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace mcv {
namespace {

// --------------------------------------------------------------------- mesh

struct BvhNode {
  Aabb box;
  int left = -1, right = -1;  // children (inner node)
  int first = 0, count = 0;   // triangle range (leaf when count > 0)
};

struct TriangleHit {
  double t, u, v;
  bool degenerate;  // near an edge or vertex, or nearly parallel
};

// A closed mesh in its object frame, ready for ray queries: each
// triangle's vertex and edges, the vertex normals, and a bounding volume
// hierarchy over the triangles. Built once per mesh; MeshShape places it by
// a pose, and the shapes moved from it share it.
class MeshBvh {
 public:
  explicit MeshBvh(TriangleMesh mesh) : mesh_(std::move(mesh)) {
    if (mesh_.triangles.empty()) throw std::invalid_argument("mesh has no triangles");
    const int nv = static_cast<int>(mesh_.vertices.size());
    for (const auto& tri : mesh_.triangles)
      for (int k = 0; k < 3; ++k)
        if (tri[k] < 0 || tri[k] >= nv)
          throw std::invalid_argument("mesh triangle index out of range");
    if (!mesh_.IsClosed())
      throw std::invalid_argument(
          "mesh is not closed (an edge is not shared by exactly two "
          "consistently oriented triangles)");
    volume_ = mesh_.VolumeMm3();
    if (volume_ < 0) {  // inside out: flip every triangle
      for (auto& tri : mesh_.triangles) std::swap(tri[1], tri[2]);
      volume_ = -volume_;
    }
    PrepareTriangles();
    BuildBvh();
    const cv::Vec3d ext = nodes_[0].box.hi - nodes_[0].box.lo;
    scale_ = std::max({ext[0], ext[1], ext[2], 1e-9});
    sphere_centre_ = 0.5 * (nodes_[0].box.lo + nodes_[0].box.hi);
    sphere_radius_ = 0;
    for (const auto& v : mesh_.vertices)
      sphere_radius_ = std::max(sphere_radius_, cv::norm(v - sphere_centre_));
  }

  const std::vector<cv::Vec3d>& vertices() const { return mesh_.vertices; }
  size_t triangle_count() const { return mesh_.triangles.size(); }
  double volume() const { return volume_; }
  const Aabb& box() const { return nodes_[0].box; }                  // object frame
  const cv::Vec3d& sphere_centre() const { return sphere_centre_; }  // object frame
  double sphere_radius() const { return sphere_radius_; }

  // Smooth normal by barycentric interpolation, or the face normal where
  // the surface has a crease (vertex normals far from the face normal).
  cv::Vec3d ShadingNormal(int tri, double u, double v) const {
    const auto& t = mesh_.triangles[tri];
    const cv::Vec3d& fn = tris_[tri].n;
    const cv::Vec3d &n0 = vertex_normals_[t[0]], &n1 = vertex_normals_[t[1]],
                    &n2 = vertex_normals_[t[2]];
    const double crease = 0.7;  // cos 45 degrees
    if (n0.dot(fn) < crease || n1.dot(fn) < crease || n2.dot(fn) < crease) return fn;
    return Normalized((1 - u - v) * n0 + u * n1 + v * n2);
  }

  // Calls fn(triangle, hit) for every hit with s_min < t < *s_max; fn
  // returns false to stop. When s_max_live is given, it is re-read during
  // the traversal so a nearest-hit search prunes as it improves.
  template <typename Fn>
  void ForEachHit(const Ray& r, double s_min, double s_max, const Fn& fn,
                  const double* s_max_live = nullptr) const {
    const cv::Vec3d inv(1.0 / r.direction[0], 1.0 / r.direction[1], 1.0 / r.direction[2]);
    auto overlaps = [&](const Aabb& box, double lo, double hi) {
      for (int k = 0; k < 3; ++k) {
        double t0 = (box.lo[k] - r.origin[k]) * inv[k], t1 = (box.hi[k] - r.origin[k]) * inv[k];
        if (t0 > t1) std::swap(t0, t1);
        // NaN (0 * inf: origin on a slab plane, ray parallel) keeps the
        // node, which is conservative.
        if (t0 > lo) lo = t0;
        if (t1 < hi) hi = t1;
        if (lo > hi) return false;
      }
      return true;
    };
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const BvhNode& node = nodes_[stack[--top]];
      if (!overlaps(node.box, s_min, s_max_live ? *s_max_live : s_max)) continue;
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          TriangleHit h;
          if (!HitTriangle(tris_[i], r, &h)) continue;
          const double limit = s_max_live ? *s_max_live : s_max;
          if (h.t <= s_min || h.t >= limit) continue;
          if (!fn(i, h)) return;
        }
      } else {
        if (top + 2 > 64) continue;  // cannot happen for a median-split tree
        stack[top++] = node.right;
        stack[top++] = node.left;
      }
    }
  }

 private:
  struct Tri {
    cv::Vec3d v0, e1, e2, n;  // n: unit face normal
  };

  void PrepareTriangles() {
    tris_.resize(mesh_.triangles.size());
    vertex_normals_.assign(mesh_.vertices.size(), cv::Vec3d(0, 0, 0));
    for (size_t i = 0; i < mesh_.triangles.size(); ++i) {
      const auto& t = mesh_.triangles[i];
      const cv::Vec3d& a = mesh_.vertices[t[0]];
      Tri& tri = tris_[i];
      tri.v0 = a;
      tri.e1 = mesh_.vertices[t[1]] - a;
      tri.e2 = mesh_.vertices[t[2]] - a;
      const cv::Vec3d area_n = tri.e1.cross(tri.e2);  // |.| = twice the area
      tri.n = Normalized(area_n);
      for (int k = 0; k < 3; ++k) vertex_normals_[t[k]] += area_n;
    }
    for (auto& n : vertex_normals_) n = Normalized(n);
  }

  void BuildBvh() {
    const int n = static_cast<int>(tris_.size());
    order_.resize(n);
    centroids_.resize(n);
    tri_boxes_.resize(n);
    for (int i = 0; i < n; ++i) {
      order_[i] = i;
      const Tri& t = tris_[i];
      const cv::Vec3d b = t.v0 + t.e1, c = t.v0 + t.e2;
      Aabb box{t.v0, t.v0};
      for (const cv::Vec3d& p : {b, c})
        for (int k = 0; k < 3; ++k)
          box.lo[k] = std::min(box.lo[k], p[k]), box.hi[k] = std::max(box.hi[k], p[k]);
      tri_boxes_[i] = box;
      centroids_[i] = (t.v0 + b + c) / 3.0;
    }
    nodes_.reserve(2 * n / kLeafSize + 2);
    nodes_.emplace_back();
    Build(0, 0, n);
    // Reorder triangles to leaf order so leaves index contiguous ranges.
    std::vector<Tri> tris(n);
    std::vector<cv::Vec3i> triangles(n);
    for (int i = 0; i < n; ++i)
      tris[i] = tris_[order_[i]], triangles[i] = mesh_.triangles[order_[i]];
    tris_.swap(tris);
    mesh_.triangles.swap(triangles);
    order_.clear();
    centroids_.clear();
    tri_boxes_.clear();
  }

  void Build(int node, int first, int count) {
    Aabb box = tri_boxes_[order_[first]];
    Aabb cbox{centroids_[order_[first]], centroids_[order_[first]]};
    for (int i = first; i < first + count; ++i) {
      const Aabb& b = tri_boxes_[order_[i]];
      const cv::Vec3d& c = centroids_[order_[i]];
      for (int k = 0; k < 3; ++k) {
        box.lo[k] = std::min(box.lo[k], b.lo[k]), box.hi[k] = std::max(box.hi[k], b.hi[k]);
        cbox.lo[k] = std::min(cbox.lo[k], c[k]), cbox.hi[k] = std::max(cbox.hi[k], c[k]);
      }
    }
    nodes_[node].box = box;
    const cv::Vec3d ext = cbox.hi - cbox.lo;
    const int axis = ext[0] >= ext[1] && ext[0] >= ext[2] ? 0 : (ext[1] >= ext[2] ? 1 : 2);
    if (count <= kLeafSize || ext[axis] <= 0) {
      nodes_[node].first = first;
      nodes_[node].count = count;
      return;
    }
    const int mid = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                     [&](int a, int b) { return centroids_[a][axis] < centroids_[b][axis]; });
    const int left = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[node].left = left;
    nodes_[node].right = left + 1;
    Build(left, first, mid - first);
    Build(left + 1, mid, first + count - mid);
  }

  // Moller-Trumbore, edges inclusive (no cracks between neighbours).
  bool HitTriangle(const Tri& tri, const Ray& r, TriangleHit* h) const {
    const cv::Vec3d pvec = r.direction.cross(tri.e2);
    const double det = tri.e1.dot(pvec);
    const double scale = cv::norm(tri.e1) * cv::norm(tri.e2) + 1e-300;
    if (det == 0) return false;
    const double inv = 1.0 / det;
    const cv::Vec3d tvec = r.origin - tri.v0;
    const double u = tvec.dot(pvec) * inv;
    if (u < 0 || u > 1) return false;
    const cv::Vec3d qvec = tvec.cross(tri.e1);
    const double v = r.direction.dot(qvec) * inv;
    if (v < 0 || u + v > 1) return false;
    h->t = tri.e2.dot(qvec) * inv;
    h->u = u;
    h->v = v;
    const double eps = 1e-9;
    h->degenerate = std::fabs(det) < 1e-9 * scale || u < eps || v < eps || u + v > 1 - eps ||
                    std::fabs(h->t) < 1e-12 * scale_;
    return true;
  }

  static constexpr int kLeafSize = 4;
  TriangleMesh mesh_;
  std::vector<Tri> tris_;
  std::vector<cv::Vec3d> vertex_normals_;
  std::vector<BvhNode> nodes_;
  std::vector<int> order_;
  std::vector<cv::Vec3d> centroids_;
  std::vector<Aabb> tri_boxes_;
  double volume_ = 0;
  double scale_ = 1;
  cv::Vec3d sphere_centre_;  // object frame
  double sphere_radius_ = 0;
};

class MeshShape : public Shape {
 public:
  MeshShape(const Pose& pose, std::shared_ptr<const MeshBvh> bvh)
      : pose_(pose), bvh_(std::move(bvh)) {
    cv::Vec3d lo(kInf, kInf, kInf), hi(-kInf, -kInf, -kInf);
    for (const auto& v : bvh_->vertices()) {
      const cv::Vec3d w = pose_.WorldFromObject(v);
      for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], w[i]), hi[i] = std::max(hi[i], w[i]);
    }
    bounds_ = Aabb{lo, hi};
  }

  bool Inside(const cv::Vec3d& x_world) const override {
    const cv::Vec3d p = pose_.ObjectFromWorld(x_world);
    if (!bvh_->box().Contains(p)) return false;
    // Ray parity along a few fixed, "irrational" directions; a direction
    // whose ray passes near an edge or vertex (where a crossing could be
    // counted twice or missed) is rejected and the next one tried.
    static const cv::Vec3d kDirections[] = {
        Normalized(cv::Vec3d(0.5377, 0.8136, 0.2214)),
        Normalized(cv::Vec3d(-0.3187, 0.1553, 0.9350)),
        Normalized(cv::Vec3d(0.7123, -0.6011, -0.3623)),
        Normalized(cv::Vec3d(-0.8821, -0.2918, 0.3697)),
        Normalized(cv::Vec3d(0.1027, -0.9466, 0.3055)),
        Normalized(cv::Vec3d(-0.4401, 0.6633, -0.6053)),
        Normalized(cv::Vec3d(0.9132, 0.2741, -0.3014)),
    };
    int votes_inside = 0, votes = 0;
    for (const auto& d : kDirections) {
      int crossings = 0;
      bool degenerate = false;
      bvh_->ForEachHit(Ray{p, d}, 0.0, kInf, [&](int, const TriangleHit& h) {
        if (h.degenerate) degenerate = true;
        ++crossings;
        return true;
      });
      const bool inside = crossings % 2 == 1;
      if (!degenerate) return inside;
      votes_inside += inside;
      ++votes;
    }
    return 2 * votes_inside > votes;
  }

  bool Intersect(const Ray& ray, double s_min, double* s, cv::Vec3d* normal) const override {
    const Ray r = pose_.ObjectFromWorld(ray);
    double best = kInf;
    int best_tri = -1;
    double bu = 0, bv = 0;
    bvh_->ForEachHit(
        r, s_min, kInf,
        [&](int tri, const TriangleHit& h) {
          if (h.t < best) best = h.t, best_tri = tri, bu = h.u, bv = h.v;
          return true;
        },
        &best);
    if (best_tri < 0) return false;
    *s = best;
    if (normal) *normal = pose_.R * bvh_->ShadingNormal(best_tri, bu, bv);
    return true;
  }

  bool HitsSegment(const Ray& ray, double s_min, double s_max) const override {
    const Ray r = pose_.ObjectFromWorld(ray);
    bool hit = false;
    bvh_->ForEachHit(r, s_min, s_max, [&](int, const TriangleHit&) {
      hit = true;
      return false;  // any hit will do
    });
    return hit;
  }

  Aabb Bounds() const override { return bounds_; }
  double VolumeMm3() const override { return bvh_->volume(); }
  void BoundingSphere(cv::Vec3d* centre, double* radius) const override {
    *centre = pose_.WorldFromObject(bvh_->sphere_centre());
    *radius = bvh_->sphere_radius();
  }
  std::string Describe() const override {
    return "mesh of " + std::to_string(bvh_->triangle_count()) + " triangles at " +
           Vec3String(pose_.t);
  }
  std::unique_ptr<Shape> MovedTo(const cv::Vec3d& origin) const override {
    Pose pose = pose_;
    pose.t = origin;
    return std::make_unique<MeshShape>(pose, bvh_);
  }

 private:
  Pose pose_;
  std::shared_ptr<const MeshBvh> bvh_;
  Aabb bounds_;
};

// ------------------------------------------------------------- mesh files

std::string Lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  if (line > 0) throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
  throw std::runtime_error(path + ": " + what);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open mesh file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool ParseDouble(const std::string& tok, double* out) {
  if (tok.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size() && std::isfinite(*out);
}

TriangleMesh LoadObj(const std::string& path, const std::string& text) {
  TriangleMesh mesh;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      cv::Vec3d v;
      std::string tok;
      for (int k = 0; k < 3; ++k)
        if (!(ls >> tok) || !ParseDouble(tok, &v[k]))
          Fail(path, line_no, "malformed vertex (expected \"v x y z\")");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        const std::string first = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        const long i = std::strtol(first.c_str(), &end, 10);
        if (first.empty() || *end != '\0' || i == 0)
          Fail(path, line_no, "malformed face index \"" + tok + "\"");
        const long n = static_cast<long>(mesh.vertices.size());
        const long zero_based = i > 0 ? i - 1 : n + i;
        if (zero_based < 0 || zero_based >= n)
          Fail(path, line_no,
               "face index " + std::to_string(i) + " out of range (" + std::to_string(n) +
                   " vertices so far)");
        idx.push_back(static_cast<int>(zero_based));
      }
      if (idx.size() < 3) Fail(path, line_no, "face with fewer than 3 vertices");
      for (size_t k = 1; k + 1 < idx.size(); ++k)  // fan triangulation
        mesh.triangles.emplace_back(idx[0], idx[k], idx[k + 1]);
    }
    // vt, vn, o, g, s, usemtl, mtllib, l, ...: not needed for a solid.
  }
  if (mesh.triangles.empty()) Fail(path, 0, "no faces in OBJ file");
  return mesh;
}

struct VertexWelder {
  std::map<std::array<double, 3>, int> index;
  TriangleMesh* mesh;
  int Add(const cv::Vec3d& v) {
    const std::array<double, 3> key{v[0], v[1], v[2]};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const int i = static_cast<int>(mesh->vertices.size());
    mesh->vertices.push_back(v);
    index.emplace(key, i);
    return i;
  }
};

TriangleMesh LoadStl(const std::string& path, const std::string& data) {
  TriangleMesh mesh;
  VertexWelder weld{{}, &mesh};
  uint32_t n = 0;
  if (data.size() >= 84) std::memcpy(&n, data.data() + 80, 4);
  if (data.size() >= 84 && data.size() == 84 + 50ull * n) {
    for (uint32_t f = 0; f < n; ++f) {
      const char* rec = data.data() + 84 + 50ull * f;
      int ids[3];
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 + 12 * k, 12);
        for (float c : xyz)
          if (!std::isfinite(c)) Fail(path, 0, "non-finite vertex in facet " + std::to_string(f));
        ids[k] = weld.Add(cv::Vec3d(xyz[0], xyz[1], xyz[2]));
      }
      if (ids[0] != ids[1] && ids[1] != ids[2] && ids[0] != ids[2])
        mesh.triangles.emplace_back(ids[0], ids[1], ids[2]);
    }
    if (mesh.triangles.empty()) Fail(path, 0, "binary STL without facets");
    return mesh;
  }
  std::istringstream in(data);
  std::string line;
  int line_no = 0;
  bool seen_solid = false;
  std::vector<int> facet;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    tag = Lower(tag);
    if (!seen_solid) {
      if (tag != "solid")
        Fail(path, line_no,
             "neither a binary STL (size does not match the facet count) nor an "
             "ASCII STL (no \"solid\")");
      seen_solid = true;
    } else if (tag == "vertex") {
      cv::Vec3d v;
      std::string tok;
      for (int k = 0; k < 3; ++k)
        if (!(ls >> tok) || !ParseDouble(tok, &v[k]))
          Fail(path, line_no, "malformed vertex (expected \"vertex x y z\")");
      facet.push_back(weld.Add(v));
    } else if (tag == "endfacet") {
      if (facet.size() != 3) Fail(path, line_no, "facet without exactly 3 vertices");
      if (facet[0] != facet[1] && facet[1] != facet[2] && facet[0] != facet[2])
        mesh.triangles.emplace_back(facet[0], facet[1], facet[2]);
      facet.clear();
    } else if (tag == "facet") {
      if (!facet.empty()) Fail(path, line_no, "facet inside a facet");
    }
  }
  if (!facet.empty()) Fail(path, line_no, "truncated facet at end of file");
  if (mesh.triangles.empty()) Fail(path, 0, "no facets in STL file");
  return mesh;
}

// Orients a closed mesh outward (positive divergence-theorem volume).
void OrientOutward(TriangleMesh* mesh) {
  if (mesh->VolumeMm3() < 0)
    for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
}

}  // namespace

double TriangleMesh::VolumeMm3() const {
  if (vertices.empty()) return 0;
  // Signed tetrahedra against a reference point near the mesh keep the sum
  // well conditioned for meshes far from the origin.
  const cv::Vec3d ref = vertices[0];
  double six_v = 0;
  for (const auto& t : triangles) {
    const cv::Vec3d a = vertices[t[0]] - ref, b = vertices[t[1]] - ref, c = vertices[t[2]] - ref;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

bool TriangleMesh::IsClosed() const {
  if (triangles.empty()) return false;
  // Every directed edge exactly once, and its reverse exactly once: each
  // edge is shared by two triangles of consistent orientation.
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(triangles.size() * 3);
  auto key = [](int a, int b) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
  };
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) return false;
      if (++directed[key(a, b)] > 1) return false;
    }
  for (const auto& [k, count] : directed) {
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
    if (directed.find(key(b, a)) == directed.end()) return false;
  }
  return true;
}

TriangleMesh LoadMesh(const std::string& path) {
  const std::string lower = Lower(path);
  if (EndsWith(lower, ".obj")) return LoadObj(path, ReadFile(path));
  if (EndsWith(lower, ".stl")) return LoadStl(path, ReadFile(path));
  Fail(path, 0, "unknown mesh format (expected a .obj or .stl file)");
}

void SaveMeshObj(const std::string& path, const TriangleMesh& mesh) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) Fail(path, 0, "cannot write mesh file");
  std::fprintf(f, "# gst-mcvolume mesh: %zu vertices, %zu triangles, mm\n", mesh.vertices.size(),
               mesh.triangles.size());
  for (const auto& v : mesh.vertices) std::fprintf(f, "v %.17g %.17g %.17g\n", v[0], v[1], v[2]);
  for (const auto& t : mesh.triangles)
    std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
  if (std::fclose(f) != 0) Fail(path, 0, "error writing mesh file");
}

void SaveMeshStl(const std::string& path, const TriangleMesh& mesh, bool binary) {
  FILE* f = std::fopen(path.c_str(), binary ? "wb" : "w");
  if (!f) Fail(path, 0, "cannot write mesh file");
  auto normal = [&](const cv::Vec3i& t) {
    return Normalized((mesh.vertices[t[1]] - mesh.vertices[t[0]])
                          .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]));
  };
  if (binary) {
    char header[80] = {0};
    std::snprintf(header, sizeof header, "gst-mcvolume binary STL, mm");
    std::fwrite(header, 1, 80, f);
    const uint32_t n = static_cast<uint32_t>(mesh.triangles.size());
    std::fwrite(&n, 4, 1, f);
    for (const auto& t : mesh.triangles) {
      float rec[12];
      const cv::Vec3d nn = normal(t);
      for (int k = 0; k < 3; ++k) rec[k] = static_cast<float>(nn[k]);
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) rec[3 + 3 * j + k] = static_cast<float>(mesh.vertices[t[j]][k]);
      const uint16_t attr = 0;
      std::fwrite(rec, 4, 12, f);
      std::fwrite(&attr, 2, 1, f);
    }
  } else {
    std::fprintf(f, "solid mcv\n");
    for (const auto& t : mesh.triangles) {
      const cv::Vec3d nn = normal(t);
      std::fprintf(f, "  facet normal %.9g %.9g %.9g\n    outer loop\n", nn[0], nn[1], nn[2]);
      for (int j = 0; j < 3; ++j) {
        const cv::Vec3d& v = mesh.vertices[t[j]];
        std::fprintf(f, "      vertex %.17g %.17g %.17g\n", v[0], v[1], v[2]);
      }
      std::fprintf(f, "    endloop\n  endfacet\n");
    }
    std::fprintf(f, "endsolid mcv\n");
  }
  if (std::fclose(f) != 0) Fail(path, 0, "error writing mesh file");
}

std::unique_ptr<Shape> MakeMesh(const Pose& pose, TriangleMesh mesh) {
  return std::make_unique<MeshShape>(pose, std::make_shared<const MeshBvh>(std::move(mesh)));
}

TriangleMesh MakeIcosphere(double radius, int subdivisions) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh mesh;
  mesh.vertices = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                   {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& v : mesh.vertices) v = Normalized(v);
  for (int level = 0; level < subdivisions; ++level) {
    std::unordered_map<uint64_t, int> midpoint;
    auto mid = [&](int a, int b) {
      const uint64_t k = (static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      auto it = midpoint.find(k);
      if (it != midpoint.end()) return it->second;
      const int i = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(Normalized(mesh.vertices[a] + mesh.vertices[b]));
      midpoint.emplace(k, i);
      return i;
    };
    std::vector<cv::Vec3i> next;
    next.reserve(mesh.triangles.size() * 4);
    for (const auto& t : mesh.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.emplace_back(t[0], ab, ca);
      next.emplace_back(t[1], bc, ab);
      next.emplace_back(t[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    mesh.triangles.swap(next);
  }
  for (auto& v : mesh.vertices) v *= radius;
  OrientOutward(&mesh);
  return mesh;
}

TriangleMesh MakeBumpyMesh(double radius, double amplitude, int subdivisions, uint32_t seed) {
  if (!(amplitude >= 0 && amplitude < 1))
    throw std::invalid_argument("bumpy mesh amplitude must be in [0, 1)");
  TriangleMesh mesh = MakeIcosphere(1.0, subdivisions);
  // f(u) = sum_k w_k cos(freq_k c_k . u + phase_k) / sum_k w_k, |f| <= 1.
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> uniform(0, 1);
  struct Lobe {
    cv::Vec3d c;
    double freq, phase, w;
  };
  std::vector<Lobe> lobes(6);
  double wsum = 0;
  for (auto& l : lobes) {
    l.c = Normalized(cv::Vec3d(normal(rng), normal(rng), normal(rng)));
    l.freq = 1.5 + 2.0 * uniform(rng);
    l.phase = 2 * kPi * uniform(rng);
    l.w = 0.5 + uniform(rng);
    wsum += l.w;
  }
  for (auto& v : mesh.vertices) {
    double f = 0;
    for (const auto& l : lobes) f += l.w * std::cos(l.freq * l.c.dot(v) + l.phase);
    v *= radius * (1 + amplitude * f / wsum);
  }
  OrientOutward(&mesh);
  return mesh;
}

TriangleMesh MakeDumbbellMesh(double half_length, double end_radius, double neck_radius, int rings,
                              int segments) {
  if (!(half_length > 0 && end_radius > 0 && neck_radius > 0 && rings >= 4 && segments >= 3))
    throw std::invalid_argument("bad dumbbell parameters");
  // Profile r(t) = sqrt(1 - t^2) (neck + k t^2), t = x / half_length in
  // [-1, 1]: neck_radius at the middle; k is found so that the largest
  // radius (near the ends) is end_radius.
  auto max_radius = [&](double k) {
    double m = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double t = i / 2000.0;
      m = std::max(m, std::sqrt(1 - t * t) * (neck_radius + k * t * t));
    }
    return m;
  };
  double k = 0;
  if (end_radius > neck_radius) {
    double lo = 0, hi = 1;
    while (max_radius(hi) < end_radius) hi *= 2;
    for (int it = 0; it < 100; ++it) {
      const double m = 0.5 * (lo + hi);
      (max_radius(m) < end_radius ? lo : hi) = m;
    }
    k = 0.5 * (lo + hi);
  }
  TriangleMesh mesh;
  mesh.vertices.emplace_back(-half_length, 0, 0);
  for (int i = 1; i < rings; ++i) {
    const double t = -std::cos(kPi * i / rings);  // denser near the poles
    const double r = std::sqrt(1 - t * t) * (neck_radius + k * t * t);
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      mesh.vertices.emplace_back(half_length * t, r * std::cos(phi), r * std::sin(phi));
    }
  }
  mesh.vertices.emplace_back(half_length, 0, 0);
  const int last = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring_vertex = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j)
    mesh.triangles.emplace_back(0, ring_vertex(1, j + 1), ring_vertex(1, j));
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = ring_vertex(i, j), b = ring_vertex(i, j + 1), c = ring_vertex(i + 1, j),
                d = ring_vertex(i + 1, j + 1);
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  for (int j = 0; j < segments; ++j)
    mesh.triangles.emplace_back(last, ring_vertex(rings - 1, j), ring_vertex(rings - 1, j + 1));
  OrientOutward(&mesh);
  return mesh;
}

}  // namespace mcv
