#pragma once
// A solid region of space: the wall material of a container or an obstacle, or the region a
// fluid fills. Everything the samplers need from a shape: an inside test, the signed distance
// to its surface with its gradient, its bounds and its volume. Lengths in metres.

#include "core/vec3.hpp"
#include "geometry/aabb.hpp"

namespace mixsph {

// The signed distance at a point (negative inside) and its gradient: the unit vector pointing
// away from the nearest surface point outwards (from inside to outside across the surface).
struct DistanceAndGradient {
  double distance = 0;
  Vec3d gradient;
};

class Shape {
 public:
  virtual ~Shape() = default;

  virtual bool contains(const Vec3d& p) const = 0;
  // Negative inside. Exact (the Euclidean distance to the surface) for the primitives and the
  // meshes; transformed shapes say where it is not.
  virtual double signedDistance(const Vec3d& p) const = 0;
  // By default from central differences of signedDistance; shapes that know the nearest surface
  // point override it (one query instead of six).
  virtual DistanceAndGradient distanceAndGradient(const Vec3d& p) const;
  // A box holding the whole solid.
  virtual Aabb bounds() const = 0;
  // The solid's volume (m^3).
  virtual double volume() const = 0;
};

}  // namespace mixsph
