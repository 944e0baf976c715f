#include "geometry/shape.hpp"

#include <algorithm>
#include <cmath>

namespace mixsph {

DistanceAndGradient Shape::distanceAndGradient(const Vec3d& p) const {
  // A step far below any particle spacing and far above the rounding of the coordinates.
  const double h = 1e-7 * std::max(1.0, norm(bounds().extent()));
  Vec3d g;
  for (int d = 0; d < 3; ++d) {
    Vec3d a = p, b = p;
    a[d] += h;
    b[d] -= h;
    g[d] = (signedDistance(a) - signedDistance(b)) / (2 * h);
  }
  const double length = norm(g);
  // On a ridge of the distance (the medial axis) the differences may cancel: any direction does.
  return {signedDistance(p), length > 0 ? g / length : Vec3d(0, 0, 1)};
}

}  // namespace mixsph
