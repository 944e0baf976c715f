#pragma once
// Angle-weighted pseudonormals (Baerentzen and Aanaes 2005, "Signed distance computation using
// the angle weighted pseudonormal"): at a face its normal, at an edge the sum of its two faces'
// normals, at a vertex the sum of its faces' normals weighted by their angles there. For a closed,
// consistently wound mesh, the pseudonormal at the point of the mesh nearest to p points towards
// p exactly when p lies outside: an inside test at the cost of the nearest-point query.

#include <array>
#include <vector>

#include "geometry/mesh_data.hpp"
#include "geometry/triangle_geometry.hpp"

namespace mixsph {

class MeshPseudonormals {
 public:
  MeshPseudonormals() = default;
  // The mesh must be closed (every edge shared by two triangles).
  explicit MeshPseudonormals(const MeshData& mesh);

  // The pseudonormal at `feature` of triangle t (not of unit length).
  const Vec3d& at(Index t, TriangleFeature feature) const;

 private:
  std::vector<Vec3d> face_, edge_, vertex_;  // edge_: 3 per triangle, from corner k to k + 1
  std::vector<std::array<Index, 3>> triangles_;
};

}  // namespace mixsph
