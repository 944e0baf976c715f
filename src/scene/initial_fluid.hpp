#pragma once
// A fluid that starts settled: lattices that fit their containers, and layers compressed to
// the hydrostatic pressure of their depth (the scene's `initial` object).

#include <span>
#include <vector>

#include "boundaries/wall_sampling.hpp"
#include "mixture/mixture_solver.hpp"
#include "particles/phase_table.hpp"
#include "scene/scene.hpp"

namespace mixsph {

// Which faces of the fluid box [lo, hi] lie against a wall of the scene: a container's inner
// face (not an open one) or a solid box's outer face, within half a spacing, that covers it.
BoxContact wallContacts(const Vec3d& lo, const Vec3d& hi, const std::vector<WallSpec>& walls, double spacing);

// How the density ratio of a fluid lattice at rest answers a compression along gravity by the
// factor lambda (gaps times lambda): ratio(lambda) = ratio + slope (lambda - 1) near 1, from
// the kernel summed over the lattice (a little off 1/lambda: the sum is a quadrature of the
// kernel's integral, and its error, some 1e-5, shows in WCSPH's pressure).
struct LatticeResponse {
  double ratio = 1, slope = -1;
};
LatticeResponse latticeResponse(const CubicSplineKernel& kernel, const Vec3d& step, double V0, const Vec3d& gravity);

// Compresses every column of fluid along gravity so that a particle at depth d below its
// column's free surface has the density of the pressure p(d) = |g| integral_0^d rho_m: with
// Eq. 12 inverted, rho / rho_m = (1 + p / (kappa rho_m))^(1/7), reached on the particle's
// lattice (its LatticeResponse, given per particle) by the compression lambda(p); the gap
// between two consecutive particles of a column is multiplied by the mean of their lambdas, and
// the particles above the column's lowest one move down by how much the gaps below them
// shrink (the lowest, where it rests on a floor, moves by the compression of the gap below it,
// as if the column went on). A column is the particles whose projections on the plane normal
// to g fall in one cell of spacing s; a gap of more than 1.5 s along g starts a new free
// surface. The free surface itself starts at the rest density: the compression also makes up
// for a lattice whose own ratio is not 1. Returns the largest displacement (m); nothing moves
// without gravity.
double compressHydrostatically(InitialFluid& fluid, const PhaseTable& phases, double kappa, const Vec3d& gravity,
                               double spacing, std::span<const LatticeResponse> lattice);

}  // namespace mixsph
