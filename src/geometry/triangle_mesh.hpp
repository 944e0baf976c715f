#pragma once
// A solid bounded by a triangle mesh, from an OBJ file: a container's cavity, an obstacle, a
// fluid's shape.
//
// Inside test: the generalised winding number (Jacobson et al. 2013) above 1/2, robust to the
// mesh's small flaws (a missing triangle, a crack, a self-intersection) where ray casting flips
// whole lines of points. The signed distance is the distance to the nearest triangle, signed
// for a closed mesh by the angle-weighted pseudonormal at the nearest point (the same answer
// as the winding number there, at a third of the cost: geometry/mesh_pseudonormals.hpp), for
// an open one by the winding number. Both go through a bounding volume hierarchy
// (geometry/triangle_bvh.hpp), so a query costs O(log n) triangles. Lengths are the file's:
// scale them with transformed().

#include <string>

#include "geometry/mesh_data.hpp"
#include "geometry/mesh_pseudonormals.hpp"
#include "geometry/mesh_topology.hpp"
#include "geometry/shape.hpp"
#include "geometry/transform.hpp"
#include "geometry/triangle_bvh.hpp"

namespace mixsph {

// What loading asks of a mesh. Fluids, volumes and sampled walls need a solid: a closed mesh.
// An open one (a scan with holes) is allowed on request; its winding number then closes the
// holes as well as it can.
enum class MeshCheck { RequireClosed, AllowOpen };

class TriangleMesh : public Shape {
 public:
  // `source` names the mesh in messages (the file it came from). A closed mesh wound inside
  // out is turned right. Throws InputError for an empty mesh or a vertex index out of range.
  explicit TriangleMesh(MeshData mesh, std::string source = "mesh");
  // Throws InputError naming `path` if the file cannot be read or, under RequireClosed, the
  // mesh is open (saying where: MeshDefects::describe()).
  static TriangleMesh loadObj(const std::string& path, MeshCheck check = MeshCheck::RequireClosed);

  // The mesh with its vertices moved by `transform`: distances stay exact under any scale.
  TriangleMesh transformed(const Transform& transform) const;

  const MeshDefects& defects() const { return defects_; }
  // Throws InputError naming the source if the mesh is not closed.
  void requireClosed() const;

  double windingNumber(const Vec3d& p) const { return bvh_.windingNumber(p); }
  bool contains(const Vec3d& p) const override { return windingNumber(p) > 0.5; }
  double signedDistance(const Vec3d& p) const override;
  DistanceAndGradient distanceAndGradient(const Vec3d& p) const override;
  Aabb bounds() const override { return bvh_.bounds(); }
  // By the divergence theorem (the sum of the tetrahedra from one vertex to each triangle);
  // throws, as requireClosed(), for an open mesh, which encloses no volume.
  double volume() const override;

  const MeshData& data() const { return mesh_; }
  const std::string& source() const { return source_; }
  const TriangleBvh& bvh() const { return bvh_; }

 private:
  double signedVolume() const;
  // Whether p lies inside, from its nearest surface point.
  bool nearestIsInside(const Vec3d& p, const TriangleBvh::Nearest& nearest) const;

  MeshData mesh_;
  std::string source_;
  MeshDefects defects_;
  TriangleBvh bvh_;
  MeshPseudonormals pseudonormals_;  // closed meshes only
};

}  // namespace mixsph
