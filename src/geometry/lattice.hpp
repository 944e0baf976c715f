#pragma once
// The cubic particle lattice fluids are filled on and walls are sampled from: the points
// origin + (i, j, k) spacing for all integers i, j, k.

#include <cmath>

#include "core/vec3.hpp"
#include "geometry/aabb.hpp"

namespace mixsph {

struct Lattice {
  Vec3d origin;
  double spacing = 0;  // s (m), > 0

  Vec3d point(long i, long j, long k) const { return origin + Vec3d(double(i), double(j), double(k)) * spacing; }
  // The index range [first, last] per axis of the points inside `box` (last < first: none).
  void indexRange(const Aabb& box, long first[3], long last[3]) const {
    for (int d = 0; d < 3; ++d) {
      first[d] = long(std::ceil((box.lo[d] - origin[d]) / spacing));
      last[d] = long(std::floor((box.hi[d] - origin[d]) / spacing));
    }
  }
};

}  // namespace mixsph
