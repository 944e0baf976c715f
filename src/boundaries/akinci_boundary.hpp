#pragma once
// Boundary particles after Akinci et al. 2012, with pressure mirroring (SPEC section 4):
//   density:  rho_i += rho_m,i sum_b V_b W_ib
//   pressure: F^p_i += - sum_b 2 V_i V_b p_i grad W_ib
//   friction: the artificial viscosity of Eq. 14 against the wall velocity, with the wall's
//             "mass" rho_m,i V_b and density rho_i, scaled by its own coefficient.

#include "boundaries/boundary_model.hpp"
#include "boundaries/boundary_particles.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

class AkinciBoundary final : public BoundaryModel {
 public:
  explicit AkinciBoundary(BoundaryParticles particles) : particles_(std::move(particles)) {}

  void prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
               Real spacing) override;
  void findNeighbors(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                     ConstVec3ArrayView x, std::span<const Index> fluidCellStart) override;
  void addDensity(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, ConstVec3ArrayView x,
                  std::span<Real> ratio) const override;
  void addForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const ForceInputs& in,
                 std::span<Vec3> f) const override;

  Index particleCount() const override { return particles_.size(); }
  ConstVec3ArrayView particlePositions() const override { return particles_.positions(); }
  std::size_t allocatedBytes() const override;
  const BoundaryParticles& particles() const { return particles_; }
  const NeighborList& neighbors() const { return neighbors_; }

 private:
  BoundaryParticles particles_;
  NeighborList neighbors_;  // fluid particle -> boundary particles within h
};

}  // namespace mixsph
