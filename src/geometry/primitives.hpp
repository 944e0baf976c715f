#pragma once
// The analytic solids: box, sphere, cylinder. Their distances and volumes are exact; placed in
// a scene by a Transform (geometry/transformed_shape.hpp).

#include "geometry/shape.hpp"

namespace mixsph {

// The axis-aligned box [lo, hi] (lo < hi on every axis).
class BoxShape : public Shape {
 public:
  BoxShape(const Vec3d& lo, const Vec3d& hi);
  bool contains(const Vec3d& p) const override;
  double signedDistance(const Vec3d& p) const override;
  DistanceAndGradient distanceAndGradient(const Vec3d& p) const override;
  Aabb bounds() const override { return {lo_, hi_}; }
  double volume() const override;

 private:
  Vec3d lo_, hi_, center_, half_;
};

// The ball of `radius` (> 0) about `center`.
class SphereShape : public Shape {
 public:
  SphereShape(const Vec3d& center, double radius);
  bool contains(const Vec3d& p) const override;
  double signedDistance(const Vec3d& p) const override;
  DistanceAndGradient distanceAndGradient(const Vec3d& p) const override;
  Aabb bounds() const override;
  double volume() const override;

 private:
  Vec3d center_;
  double radius_;
};

// The solid cylinder of `radius` (> 0) whose axis runs from `base` (the centre of one end) along
// `axis` (any length but zero) for `height` (> 0), with flat ends.
class CylinderShape : public Shape {
 public:
  CylinderShape(const Vec3d& base, const Vec3d& axis, double radius, double height);
  bool contains(const Vec3d& p) const override;
  double signedDistance(const Vec3d& p) const override;
  DistanceAndGradient distanceAndGradient(const Vec3d& p) const override;
  Aabb bounds() const override;
  double volume() const override;

 private:
  // p as (distance from the axis, height above the middle), and the unit radial direction.
  struct Local {
    double r, z;
    Vec3d radial;
  };
  Local local(const Vec3d& p) const;

  Vec3d base_, axis_;
  double radius_, height_;
};

}  // namespace mixsph
