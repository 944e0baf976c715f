#include "geometry/lattice_fill.hpp"

#include "core/error.hpp"

namespace mixsph {

std::vector<Vec3> fillLattice(const Shape& shape, const Lattice& lattice, const Aabb& bounds,
                              const ExecutionPolicy& policy) {
  if (!(lattice.spacing > 0)) throw InputError("", "the lattice spacing must be positive");
  long first[3], last[3];
  lattice.indexRange(bounds.intersection(shape.bounds()), first, last);
  if (last[0] < first[0] || last[1] < first[1] || last[2] < first[2]) return {};
  // A list per z-plane of the lattice, joined in order.
  std::vector<std::vector<Vec3>> planes(last[2] - first[2] + 1);
  forEachParticle(policy, Index(planes.size()), [&](Index plane) {
    const long k = first[2] + long(plane);
    for (long j = first[1]; j <= last[1]; ++j)
      for (long i = first[0]; i <= last[0]; ++i) {
        const Vec3d p = lattice.point(i, j, k);
        if (shape.contains(p)) planes[plane].push_back(Vec3(p));
      }
  });
  std::vector<Vec3> points;
  for (const auto& plane : planes) points.insert(points.end(), plane.begin(), plane.end());
  return points;
}

std::vector<Vec3> fillLattice(const Shape& shape, const Lattice& lattice, const ExecutionPolicy& policy) {
  return fillLattice(shape, lattice, shape.bounds(), policy);
}

}  // namespace mixsph
