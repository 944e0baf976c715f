#pragma once
// Sampling a wall with boundary particles (SPEC section 4): `layers` layers of samples in the
// wall material beside the fluid, at depths (l + 1/2) s below the surface the fluid touches
// (l = 0 .. layers - 1), about s apart within a layer, each with its unit normal (from the wall
// into the fluid) and its volume. Any shape: primitives, solids of revolution, meshes.
//
// Which side the fluid is on says what the wall material is:
// - FluidSide::Outside: the shape is the solid (an obstacle, or a vessel's wall given as a
//   solid, such as a RevolutionShape with a thickness: a glass). Samples lie inside it,
//   below every part of its surface; where it is thinner than 2 layers, through its whole
//   thickness.
// - FluidSide::Inside: the shape is the fluid's cavity (a closed container: a sphere, a closed
//   mesh); the wall is the shell of `layers` spacings around it.
//
// Methods (ShellMethod), picked by measurement (s = 0.005 m, h = 2 s, a sphere and a cylinder
// of radius 10 s): the wall's part of the density, sum_b V_b W(|x - x_b|), at 3000 points x
// s/2 from the wall along it (a fraction of the rest density; its mean is 0.13 to 0.17, 0.150 at
// a flat wall), varies by a standard deviation (max - min) of
//                               Relaxed          Lattice       sampleContainer (box faces)
//   flat, on the lattice        0.0009 (0.008)   0.0001 (0.0005)   0.0001 (0.0005)
//   flat, tilted 23 and 37 deg  0.0015 (0.012)   0.042  (0.22)
//   sphere, fluid inside        0.0013 (0.010)   0.070  (0.35)
//   sphere, fluid outside       0.0020 (0.016)   0.068  (0.30)
//   cylinder, fluid inside      0.0015 (0.011)   0.113  (0.36)
// - Relaxed (the default): seeds from the lattice cells in the wall's band (jittered by up to
//   s/4, so that a face lying on a lattice plane cannot swallow a layer), moved along the
//   distance gradient onto their layer's offset surface, spread evenly over it by steps down
//   the kernel gradient (the samples repel as SPH particles of h = 2 s would, held to their
//   layer), the holes left at sharp or thin places filled, pairs closer than s/2 merged.
//   Volumes: s^3 times the flat layer's kernel sum over the sample's sum over its own layer
//   (Akinci's correction within the layer, so that a layer stands for the slab of wall it was
//   seeded from; Akinci's over all layers, with BoundaryParticles' single-layer gamma, comes
//   out 18 % lower for two layers, as spread).
// - Lattice: the lattice points whose depth lies in (0, layers s], volume s^3. On a box's faces
//   halfway between lattice planes, the samples of sampleContainer (its edges and corners are
//   rounded, as is the band of distances); elsewhere a staircase: the density above, and holes
//   of up to 1.4 s on curved walls.
//
// What Relaxed guarantees: every point of the surface the fluid touches lies within s of a
// sample (the flat lattice wall: sqrt(3)/2 s = 0.87 s). Probing 10,000 random surface points of
// a sphere, a cylinder, the glass of tests/test_geometry.cpp and the bunny found at most 0.86
// to 0.93 s; the test asserts s at 2000. No two samples lie closer than 0.45 s (s/2 but for
// samples filling holes). A wall thinner than s is sampled on its middle: no holes, but the
// fluid beside it sees twice the wall density of a thick one (0.4 at s/2): give vessels at
// least `layers` spacings of thickness.
//
// Cost: the bunny 0.19 m tall at s = 0.005 m, 5600 samples, 1.0 s on one core; a glass (2800
// samples) 0.2 s; a mesh container holding 100,000 particles (30,000 samples) 5 s.

#include <vector>

#include "core/parallel.hpp"
#include "core/vec3.hpp"
#include "geometry/lattice.hpp"
#include "geometry/shape.hpp"

namespace mixsph {

enum class FluidSide { Inside, Outside };
enum class ShellMethod { Relaxed, Lattice };

// The samples, in the form boundaries/ takes them (WallSamples): positions, unit normals from
// the wall into the fluid, volumes (m^3).
struct ShellSamples {
  std::vector<Vec3> x, normal;
  std::vector<Real> volume;
};

struct ShellOptions {
  int layers = 2;  // >= 1; the kernel's support (2 s) wants 2
  ShellMethod method = ShellMethod::Relaxed;
  int relaxIterations = 30;  // 60 spread the samples a little more evenly (0.0013 for 0.0015 above)
};

// The wall of `shape` sampled at the spacing of `lattice` (the fluid's lattice: seeds come
// from its cells). Throws InputError for a non-positive spacing or no layer.
ShellSamples sampleShell(const Shape& shape, const Lattice& lattice, FluidSide side, const ShellOptions& options = {},
                         const ExecutionPolicy& policy = {});

}  // namespace mixsph
