#pragma once
// Sampling of wall primitives with boundary particles on a lattice of the particle spacing.
// Walls are shells of `layers` lattice layers just outside the fluid region they bound, so a
// fluid lattice that fills the region continues into the wall lattice without a gap.

#include <array>
#include <vector>

#include "boundaries/boundary_particles.hpp"
#include "core/vec3.hpp"

namespace mixsph {

// Faces of an axis-aligned box, for containers that are open on some sides.
enum class BoxFace { MinusX, PlusX, MinusY, PlusY, MinusZ, PlusZ };

// A hollow box whose inside [lo, hi] holds the fluid; the faces in `open` are left out.
// Lattice samples: each carries the volume of its lattice cell.
WallSamples sampleContainer(const Vec3d& lo, const Vec3d& hi, double spacing, int layers,
                            const std::vector<BoxFace>& open);

// A solid box [lo, hi] that fluid flows around: the outer `layers` layers of its inside.
WallSamples sampleSolidBox(const Vec3d& lo, const Vec3d& hi, double spacing, int layers);

// Fluid lattice points filling [lo, hi]: lo + (i + 1/2) s per axis, as many as fit.
std::vector<Vec3> sampleFluidBox(const Vec3d& lo, const Vec3d& hi, double spacing);

}  // namespace mixsph
