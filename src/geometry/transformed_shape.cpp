#include "geometry/transformed_shape.hpp"

#include <cmath>

namespace mixsph {

TransformedShape::TransformedShape(std::unique_ptr<Shape> shape, const Transform& transform)
    : shape_(std::move(shape)), toWorld_(transform), toLocal_(transform.inverse()) {}

bool TransformedShape::contains(const Vec3d& p) const {
  return shape_->contains(toLocal_.applyToPoint(p));
}

double TransformedShape::signedDistance(const Vec3d& p) const {
  return distanceAndGradient(p).distance;
}

DistanceAndGradient TransformedShape::distanceAndGradient(const Vec3d& p) const {
  const DistanceAndGradient local = shape_->distanceAndGradient(toLocal_.applyToPoint(p));
  // The world distance field d(T^-1 x) has the gradient A^-T grad d; dividing by its length
  // turns the local distance into the distance to the tangent plane, exact for a similarity.
  const Vec3d g = toLocal_.linear().transposed() * local.gradient;
  const double length = norm(g);
  return {local.distance / length, g / length};
}

Aabb TransformedShape::bounds() const {
  const Aabb local = shape_->bounds();
  Aabb world;
  for (int corner = 0; corner < 8; ++corner)
    world.grow(toWorld_.applyToPoint({corner & 1 ? local.hi.x : local.lo.x, corner & 2 ? local.hi.y : local.lo.y,
                                      corner & 4 ? local.hi.z : local.lo.z}));
  return world;
}

double TransformedShape::volume() const {
  return shape_->volume() * toWorld_.volumeScale();
}

}  // namespace mixsph
