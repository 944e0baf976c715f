#pragma once
// An axis-aligned bounding box [lo, hi] of a shape or of a part of one.

#include <algorithm>
#include <limits>

#include "core/vec3.hpp"

namespace mixsph {

struct Aabb {
  // Empty by default: growing it by a point makes it that point.
  Vec3d lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3d hi{-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
           -std::numeric_limits<double>::max()};

  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void grow(const Vec3d& p) {
    lo = cwiseMin(lo, p);
    hi = cwiseMax(hi, p);
  }
  void grow(const Aabb& b) {
    lo = cwiseMin(lo, b.lo);
    hi = cwiseMax(hi, b.hi);
  }
  Aabb expanded(double margin) const {
    return {lo - Vec3d(margin, margin, margin), hi + Vec3d(margin, margin, margin)};
  }
  Aabb intersection(const Aabb& b) const { return {cwiseMax(lo, b.lo), cwiseMin(hi, b.hi)}; }
  Vec3d center() const { return (lo + hi) * 0.5; }
  Vec3d extent() const { return hi - lo; }
  bool contains(const Vec3d& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  // The squared distance from p to the box (zero inside).
  double squaredDistance(const Vec3d& p) const {
    const Vec3d d = cwiseMax(cwiseMax(lo - p, p - hi), Vec3d());
    return dot(d, d);
  }
};

}  // namespace mixsph
