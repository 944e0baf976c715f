#pragma once
// A bounding volume hierarchy over a mesh's triangles, for the two queries shapes are made of:
// the nearest surface point (pruned by box distance) and the generalised winding number
// (Jacobson et al. 2013), with the far-field approximation of Barill et al. 2018 ("Fast winding
// numbers for soups and clouds"): a cluster of triangles seen from farther than kFarField times
// its radius counts as one dipole, its area-weighted normal at its centre. Both take O(log n)
// triangles per query for points away from the surface instead of all n.

#include <array>
#include <vector>

#include "geometry/aabb.hpp"
#include "geometry/mesh_data.hpp"
#include "geometry/triangle_geometry.hpp"

namespace mixsph {

class TriangleBvh {
 public:
  // How far (in cluster radii) a cluster must be for its dipole to stand in for its triangles.
  // At 2 the winding number is off by at most 0.06 at points in the bunny's box (against the
  // sum over every triangle, tests/test_geometry.cpp): far below the 1/2 the inside test needs.
  static constexpr double kFarField = 2;

  TriangleBvh() = default;
  explicit TriangleBvh(const MeshData& mesh);

  struct Nearest {
    Vec3d point;
    double squaredDistance;
    Index triangle;           // index into the mesh's triangles
    TriangleFeature feature;  // the part of it the point lies on
  };
  Nearest nearest(const Vec3d& p) const;
  // The solid angle the mesh subtends at p over 4 pi: 1 inside a closed, outward-wound mesh,
  // 0 outside, fractional near holes of an open one.
  double windingNumber(const Vec3d& p) const;
  // The same, summing every triangle: the reference the far field is tested against.
  double exactWindingNumber(const Vec3d& p) const;
  Aabb bounds() const { return nodes_.empty() ? Aabb{} : nodes_[0].box; }

 private:
  struct Node {
    Aabb box;
    Vec3d areaNormal;    // sum of the triangles' normals times their areas
    Vec3d centroid;      // area-weighted centre of the triangles
    double radius;       // of the ball about the centroid that holds them
    Index first, count;  // leaves: the triangles [first, first + count); inner nodes: count 0
    Index right;         // inner nodes: the second child (the first follows the node)
  };
  Index build(std::vector<Index>& order, Index begin, Index end, const std::vector<Vec3d>& centers);

  std::vector<Node> nodes_;
  std::vector<std::array<Vec3d, 3>> corners_;  // triangles in leaf order
  std::vector<Index> triangle_;                // their indices in the mesh
};

}  // namespace mixsph
