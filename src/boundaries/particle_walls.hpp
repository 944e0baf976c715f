#pragma once
// Walls sampled with boundary particles (SPEC section 4). A wall sample b stands in for the
// fluid missing beyond the wall, with its volume V_b:
//   density:   rho_i += rho_m,i sum_b V_b W_ib
//   pressure:  F^p_i / V_i += - sum_b V_b (p_i + p_b) grad W_ib    (Eq. 13 with the wall's p_b)
//   viscosity: Eq. 14 against the wall, with the wall's "mass" rho_m,i V_b and density rho_i:
//              the fluid's own eta on the normal part of the relative velocity (free slip:
//              the wall damps impacts but not sliding), plus, if asked for, a friction eta_w
//              on the whole relative velocity (no slip).
//
// What p_b is (WallPressure):
//  - Extrapolated (the default): the fluid's pressure around i, p~_i = sum_j p_j W_ij /
//    sum_j W_ij at the centre x~_i = sum_j x_j W_ij / sum_j W_ij (j over fluid neighbours and i
//    itself), carried to the sample with the wall's momentum balance dp/dx = rho (g - a_wall):
//    p_b = max(0, p~_i + rho_i (g - a_b) . (x_b - x~_i)), a_b the sample's acceleration (0 for
//    a static wall). This is the wall condition of Adami,
//    Hu & Adams (2012), evaluated around the fluid particle rather than around the sample, as
//    Band et al. (2018) do for their MLS pressure boundaries (here at zeroth order plus the
//    hydrostatic term). A particle's own pressure enters its wall force with the weight of its
//    own kernel value (about a third) instead of twice: in a tank at rest the mirrored wall
//    feeds energy into the particles at edges and corners at any time step
//    (docs/validation.md, walls), the extrapolated one does not.
//  - Mirrored: the particle's own pressure with the hydrostatic increment, p_b = max(0, p_i +
//    rho_i g . (x_b - x_i)) (Akinci et al. 2012's mirroring; mixsph's first wall model), for
//    comparison.
//
// DFSPH's solves take the pressure force of static walls in two shares: the push that does not
// depend on the fluid's pressure once a part, and the rest with each pressure, which needs no walk
// over the samples where none of their p_b can clamp (BoundaryModel::ForceInputs).
//
// Moving walls (moving_walls.hpp) are a second set of samples with velocities v_b, which the
// viscous terms take relative velocities to, and accelerations a_b; they are placed and sorted
// again every step, the static set never.
//
// Boundary particles carry no phases: there is no phase flux to a wall.

#include "boundaries/boundary_model.hpp"
#include "boundaries/boundary_particles.hpp"
#include "boundaries/moving_walls.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

enum class WallPressure { Extrapolated, Mirrored };

class ParticleWalls final : public BoundaryModel {
 public:
  explicit ParticleWalls(BoundaryParticles particles, WallPressure pressure = WallPressure::Extrapolated,
                         MovingWalls moving = {})
      : particles_(std::move(particles)), moving_(std::move(moving)), pressure_(pressure) {}

  void prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
               Real spacing) override;
  void moveTo(const ExecutionPolicy& policy, const UniformGrid& grid, double t) override;
  bool moves() const override { return !moving_.empty(); }
  void findNeighbors(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                     ConstVec3ArrayView x, std::span<const Index> fluidCellStart) override;
  void addDensity(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, ConstVec3ArrayView x,
                  std::span<Real> ratio) const override;
  void velocityGradients(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, ConstVec3ArrayView x,
                         std::span<Vec3> G, std::span<Real> c) const override;
  void addForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const ForceInputs& in,
                 std::span<Vec3> f) const override;

  Index particleCount() const override { return particles_.size() + moving_.size(); }
  ConstVec3ArrayView particlePositions() const override { return particles_.positions(); }
  std::size_t allocatedBytes() const override;
  const BoundaryParticles& particles() const { return particles_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const MovingWalls& moving() const { return moving_; }
  WallPressure pressure() const { return pressure_; }

 private:
  void addForcesOf(const WallSampleView& walls, const NeighborList& neighbors, const ExecutionPolicy& policy,
                   const CubicSplineKernel& kernel, const ForceInputs& in, std::span<Vec3> f) const;
  template <bool Extrapolated, bool Moving, bool Friction, bool Viscous, bool Push = false>
  void addForcesWith(const WallSampleView& walls, const NeighborList& neighbors, const ExecutionPolicy& policy,
                     const CubicSplineKernel& kernel, const ForceInputs& in, std::span<Vec3> f) const;

  BoundaryParticles particles_;
  MovingWalls moving_;
  WallPressure pressure_;
  NeighborList neighbors_;        // fluid particle -> static boundary particles within h
  NeighborList movingNeighbors_;  // fluid particle -> moving boundary particles within h
};

}  // namespace mixsph
