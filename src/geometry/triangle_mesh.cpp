#include "geometry/triangle_mesh.hpp"

#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "geometry/obj_file.hpp"

namespace mixsph {

namespace {

void flipWinding(MeshData& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

}  // namespace

TriangleMesh::TriangleMesh(MeshData mesh, std::string source) : mesh_(std::move(mesh)), source_(std::move(source)) {
  if (mesh_.triangles.empty()) throw InputError(source_, "the mesh has no triangle");
  for (const auto& t : mesh_.triangles)
    for (Index v : t)
      if (v >= mesh_.vertices.size()) throw InputError(source_, "a triangle refers to a vertex that does not exist");
  for (const Vec3d& v : mesh_.vertices)
    if (!isFinite(v)) throw InputError(source_, "a vertex is not finite");
  defects_ = findDefects(mesh_);
  // Outward winding makes the winding number +1 inside and the volume positive.
  if (defects_.closed() && signedVolume() < 0) flipWinding(mesh_);
  bvh_ = TriangleBvh(mesh_);
  if (defects_.closed()) pseudonormals_ = MeshPseudonormals(mesh_);
}

TriangleMesh TriangleMesh::loadObj(const std::string& path, MeshCheck check) {
  TriangleMesh mesh(readObjFile(path), path);
  if (check == MeshCheck::RequireClosed) mesh.requireClosed();
  return mesh;
}

TriangleMesh TriangleMesh::transformed(const Transform& transform) const {
  MeshData moved = mesh_;
  for (Vec3d& v : moved.vertices) v = transform.applyToPoint(v);
  // A mirror turns the winding inside out; the constructor would mend a closed mesh, not an
  // open one.
  if (transform.flipsOrientation()) flipWinding(moved);
  return TriangleMesh(std::move(moved), source_);
}

void TriangleMesh::requireClosed() const {
  if (!defects_.closed())
    throw InputError(source_, "the mesh is not closed (it must bound a solid): " + defects_.describe());
}

bool TriangleMesh::nearestIsInside(const Vec3d& p, const TriangleBvh::Nearest& nearest) const {
  if (!defects_.closed()) return contains(p);
  return dot(p - nearest.point, pseudonormals_.at(nearest.triangle, nearest.feature)) < 0;
}

double TriangleMesh::signedDistance(const Vec3d& p) const {
  return distanceAndGradient(p).distance;
}

DistanceAndGradient TriangleMesh::distanceAndGradient(const Vec3d& p) const {
  const TriangleBvh::Nearest nearest = bvh_.nearest(p);
  const double d = std::sqrt(nearest.squaredDistance);
  if (d == 0) {  // on the surface: the face normal (any, on a face of no area)
    const auto& t = mesh_.triangles[nearest.triangle];
    const Vec3d n = cross(mesh_.vertices[t[1]] - mesh_.vertices[t[0]], mesh_.vertices[t[2]] - mesh_.vertices[t[0]]);
    return {0, norm(n) > 0 ? n / norm(n) : Vec3d(0, 0, 1)};
  }
  const double sign = nearestIsInside(p, nearest) ? -1 : 1;
  return {sign * d, (p - nearest.point) * (sign / d)};
}

double TriangleMesh::signedVolume() const {
  // Tetrahedra from a point near the mesh rather than the origin: no cancellation of large
  // terms for a mesh far from the origin.
  const Vec3d o = mesh_.vertices[0];
  double six = 0;
  for (const auto& t : mesh_.triangles)
    six += dot(mesh_.vertices[t[0]] - o, cross(mesh_.vertices[t[1]] - o, mesh_.vertices[t[2]] - o));
  return six / 6;
}

double TriangleMesh::volume() const {
  requireClosed();
  return signedVolume();
}

}  // namespace mixsph
