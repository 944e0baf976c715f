#include "geometry/mesh_pseudonormals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mixsph {

MeshPseudonormals::MeshPseudonormals(const MeshData& mesh)
    : face_(mesh.triangles.size()),
      edge_(3 * mesh.triangles.size()),
      vertex_(mesh.vertices.size()),
      triangles_(mesh.triangles) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3d n = cross(mesh.vertices[tri[1]] - mesh.vertices[tri[0]], mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const double length = norm(n);
    face_[t] = length > 0 ? n / length : Vec3d();
    for (int k = 0; k < 3; ++k) {
      const Vec3d u = mesh.vertices[tri[(k + 1) % 3]] - mesh.vertices[tri[k]];
      const Vec3d v = mesh.vertices[tri[(k + 2) % 3]] - mesh.vertices[tri[k]];
      const double lu = norm(u), lv = norm(v);
      if (lu > 0 && lv > 0) vertex_[tri[k]] += face_[t] * std::acos(std::clamp(dot(u, v) / (lu * lv), -1.0, 1.0));
    }
  }
  // Each edge's two uses next to each other: (undirected key, triangle, edge).
  struct Use {
    std::uint64_t key;
    Index slot;  // 3 t + k
  };
  std::vector<Use> uses;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Index a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      uses.push_back({(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), Index(3 * t + k)});
    }
  std::sort(uses.begin(), uses.end(),
            [](const Use& x, const Use& y) { return x.key < y.key || (x.key == y.key && x.slot < y.slot); });
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    Vec3d sum;
    for (; j < uses.size() && uses[j].key == uses[i].key; ++j) sum += face_[uses[j].slot / 3];
    for (std::size_t m = i; m < j; ++m) edge_[uses[m].slot] = sum;
    i = j;
  }
}

const Vec3d& MeshPseudonormals::at(Index t, TriangleFeature feature) const {
  switch (feature) {
    case TriangleFeature::CornerA:
      return vertex_[triangles_[t][0]];
    case TriangleFeature::CornerB:
      return vertex_[triangles_[t][1]];
    case TriangleFeature::CornerC:
      return vertex_[triangles_[t][2]];
    case TriangleFeature::EdgeAB:
      return edge_[3 * t];
    case TriangleFeature::EdgeBC:
      return edge_[3 * t + 1];
    case TriangleFeature::EdgeCA:
      return edge_[3 * t + 2];
    case TriangleFeature::Face:
      break;
  }
  return face_[t];
}

}  // namespace mixsph
