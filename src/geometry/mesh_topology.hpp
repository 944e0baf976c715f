#pragma once
// Whether a triangle mesh bounds a solid: every edge shared by exactly two triangles that run
// through it in opposite directions (closed, manifold, consistently oriented). Inside tests,
// volumes and fills need a closed mesh; an open one is reported with where its holes are.

#include <array>
#include <cstddef>
#include <string>

#include "geometry/mesh_data.hpp"

namespace mixsph {

struct MeshDefects {
  std::size_t boundaryEdges = 0;             // used by one triangle: the rims of holes
  std::size_t nonManifoldEdges = 0;          // used by three or more
  std::size_t misorientedEdges = 0;          // used by two triangles wound the same way along it
  std::array<Vec3d, 2> firstBoundaryEdge{};  // its end points, where boundaryEdges > 0

  bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0; }
  // E.g. "3 boundary edges (one from (0, 0, 0) to (1, 0, 0))"; empty when closed.
  std::string describe() const;
};

MeshDefects findDefects(const MeshData& mesh);

}  // namespace mixsph
