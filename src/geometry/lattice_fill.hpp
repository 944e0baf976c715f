#pragma once
// Filling a shape with fluid particles: the lattice points inside it. Particles too close to
// the walls are the caller's to remove (the walls are other shapes).

#include <vector>

#include "core/parallel.hpp"
#include "core/vec3.hpp"
#include "geometry/lattice.hpp"
#include "geometry/shape.hpp"

namespace mixsph {

// The points of `lattice` that `shape` contains and that lie in `bounds` (clipped to the
// shape's own bounds), ordered by z, then y, then x: the same whatever the thread count.
std::vector<Vec3> fillLattice(const Shape& shape, const Lattice& lattice, const Aabb& bounds,
                              const ExecutionPolicy& policy = {});
// The same over the whole shape.
std::vector<Vec3> fillLattice(const Shape& shape, const Lattice& lattice, const ExecutionPolicy& policy = {});

}  // namespace mixsph
