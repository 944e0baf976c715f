#pragma once
// Solid walls sampled with boundary particles (Akinci et al. 2012, "Versatile rigid-fluid
// coupling for incompressible SPH"). Each boundary particle b has the volume
// V_b = gamma / sum_b' W_bb' over its boundary neighbours (itself included), which corrects for
// uneven sampling at edges and corners. Akinci's gamma = 1 makes a flat single-layer wall
// 6% too dense for fluid resting on the lattice beside it (with h = 2 s), which WCSPH turns
// into a burst of pressure; gamma = s^3 sum_{flat lattice} W (about 0.7, the factor Band et
// al. 2018 report) makes a flat wall continue the fluid lattice exactly, V_b = s^3.
// Boundary particles carry no phases.

#include <span>
#include <vector>

#include "core/parallel.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

class BoundaryParticles {
 public:
  BoundaryParticles() = default;
  explicit BoundaryParticles(std::vector<Vec3> x) : x_(std::move(x)), v_(x_.size()) {}

  Index size() const { return Index(x_.size()); }
  std::span<const Vec3> positions() const { return x_; }
  std::span<const Vec3> velocities() const { return v_; }
  std::span<const Real> volumes() const { return volume_; }
  std::span<const Index> cellStart() const { return cellStart_; }

  // Sorts the particles by cell of `grid` and computes their volumes for fluid spacing s.
  // Called once for static walls; the grid is the one the fluid is searched with.
  void prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel, Real spacing);

  // gamma for spacing s: s^3 times the kernel summed over a flat square lattice of spacing s.
  static Real flatWallGamma(const CubicSplineKernel& kernel, Real spacing);

 private:
  std::vector<Vec3> x_, v_;
  std::vector<Real> volume_;
  std::vector<Index> cellStart_;
};

}  // namespace mixsph
