#include "geometry/mesh_topology.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <vector>

namespace mixsph {

std::string MeshDefects::describe() const {
  std::ostringstream out;
  auto point = [&](const Vec3d& p) { out << "(" << p.x << ", " << p.y << ", " << p.z << ")"; };
  const char* separator = "";
  if (boundaryEdges > 0) {
    out << boundaryEdges << " boundary edge" << (boundaryEdges > 1 ? "s" : "") << " (one from ";
    point(firstBoundaryEdge[0]);
    out << " to ";
    point(firstBoundaryEdge[1]);
    out << ")";
    separator = ", ";
  }
  if (nonManifoldEdges > 0) {
    out << separator << nonManifoldEdges << " edge" << (nonManifoldEdges > 1 ? "s" : "")
        << " shared by more than two triangles";
    separator = ", ";
  }
  if (misorientedEdges > 0)
    out << separator << misorientedEdges << " edge" << (misorientedEdges > 1 ? "s" : "")
        << " between triangles wound in the same direction";
  return out.str();
}

MeshDefects findDefects(const MeshData& mesh) {
  // Every directed edge as (undirected key, direction), sorted so that the uses of an edge are
  // consecutive: deterministic, and no hash map.
  struct Use {
    std::uint64_t key;
    bool forward;  // from the lower vertex index to the higher
  };
  std::vector<Use> uses;
  uses.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3];
      uses.push_back({(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), a < b});
    }
  std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) { return x.key < y.key; });
  MeshDefects defects;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i, forward = 0;
    for (; j < uses.size() && uses[j].key == uses[i].key; ++j) forward += uses[j].forward;
    const std::size_t count = j - i;
    if (count == 1) {
      if (defects.boundaryEdges++ == 0)
        defects.firstBoundaryEdge = {mesh.vertices[uses[i].key >> 32], mesh.vertices[uses[i].key & 0xffffffffu]};
    } else if (count > 2) {
      ++defects.nonManifoldEdges;
    } else if (forward != 1) {
      ++defects.misorientedEdges;
    }
    i = j;
  }
  return defects;
}

}  // namespace mixsph
