#pragma once
// A shape placed in the scene by a Transform (scale, rotation, translation).
//
// The inside test and the volume are exact. The distance is the local one divided by the
// length of its mapped gradient, |A^-T grad d|: exact for a rotation with a uniform scale (a
// similarity), and for a per-axis scale exact on the surface and across flat faces, off by
// O(d^2 / curvature radius) elsewhere (a sphere scaled into an ellipsoid). Meshes place their
// vertices instead (TriangleMesh::transformed), which keeps their distance exact.

#include <memory>

#include "geometry/shape.hpp"
#include "geometry/transform.hpp"

namespace mixsph {

class TransformedShape : public Shape {
 public:
  TransformedShape(std::unique_ptr<Shape> shape, const Transform& transform);

  bool contains(const Vec3d& p) const override;
  double signedDistance(const Vec3d& p) const override;
  DistanceAndGradient distanceAndGradient(const Vec3d& p) const override;
  Aabb bounds() const override;
  double volume() const override;

 private:
  std::unique_ptr<Shape> shape_;
  Transform toWorld_, toLocal_;
};

}  // namespace mixsph
