#pragma once
// A triangle mesh as loaded: shared vertices and triangles of three vertex indices each, wound
// counter-clockwise seen from outside (for closed meshes, TriangleMesh makes sure of it).

#include <array>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

struct MeshData {
  std::vector<Vec3d> vertices;
  std::vector<std::array<Index, 3>> triangles;
};

}  // namespace mixsph
