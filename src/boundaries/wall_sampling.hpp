#pragma once
// Sampling of wall primitives with boundary particles on a lattice of the particle spacing.
// Walls are shells of `layers` layers at spacing s just outside the fluid region they bound
// (across a face: exactly s apart, s/2 from the face), so a fluid lattice that fills the region
// continues into the wall lattice without a gap; along a face the lattice divides the face's
// extent evenly, at a step as close to s as fits. Each sample carries the volume of its cell.

#include <array>
#include <vector>

#include "boundaries/boundary_particles.hpp"
#include "core/vec3.hpp"

namespace mixsph {

// Faces of an axis-aligned box, for containers that are open on some sides.
enum class BoxFace { MinusX, PlusX, MinusY, PlusY, MinusZ, PlusZ };

// A hollow box whose inside [lo, hi] holds the fluid; the faces in `open` are left out.
WallSamples sampleContainer(const Vec3d& lo, const Vec3d& hi, double spacing, int layers,
                            const std::vector<BoxFace>& open);

// A solid box [lo, hi] that fluid flows around: the outer `layers` layers of its inside (a box
// thinner than 2 layers + 1 spacings: its lattice divided evenly throughout).
WallSamples sampleSolidBox(const Vec3d& lo, const Vec3d& hi, double spacing, int layers);

// Which faces of a fluid box lie against a wall, per axis.
struct BoxContact {
  bool minus[3] = {false, false, false}, plus[3] = {false, false, false};
};

// The particles of a fluid box, on a lattice of the given steps per axis.
struct FluidLattice {
  std::vector<Vec3> points;
  Vec3d step;
};

// Fluid lattice points filling [lo, hi], so that the particles sit at the same distance from
// every wall they touch. Along an axis with a wall on both sides, the lattice divides the
// extent evenly at the step closest to s, the step of the container's own lattice, which it
// continues (the fluid starts up to 1/(2n) off the rest density for n particles across; the
// hydrostatic start makes up for it, scene/initial_fluid.hpp); along an axis with a wall on
// one side it starts s/2 from that wall at spacing s, as many as fit; without walls, from lo.
FluidLattice sampleFluidBox(const Vec3d& lo, const Vec3d& hi, double spacing, const BoxContact& contact = {});

}  // namespace mixsph
