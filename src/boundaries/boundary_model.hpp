#pragma once
// How walls act on the fluid. A boundary model contributes to the density estimate and to
// the forces; it is called once per stage (never per particle), so the solver's loops do not
// branch on the kind of boundary.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/neighbor_list.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

class BoundaryModel {
 public:
  virtual ~BoundaryModel() = default;

  // Once, before the first step: the grid the fluid is searched with.
  virtual void prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                       Real spacing) = 0;
  // Every step, before the neighbour search: moving walls take their place at time t.
  virtual void moveTo(const ExecutionPolicy& /*policy*/, const UniformGrid& /*grid*/, double /*t*/) {}
  virtual bool moves() const { return false; }
  // Every step, after the fluid is sorted (fluidCellStart: its cell ranges in `grid`): which
  // wall samples each fluid particle sees.
  virtual void findNeighbors(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                             ConstVec3ArrayView x, std::span<const Index> fluidCellStart) = 0;
  // Adds the walls' share of rho_i / rho_m,i.
  virtual void addDensity(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, ConstVec3ArrayView x,
                          std::span<Real> ratio) const = 0;
  // Writes G_i = sum_b V_b grad W_ib and c_i = sum_b V_b v_b . grad W_ib over the samples b
  // each fluid particle sees (v_b their velocities): the walls' share of the rate of the
  // density ratio is v_i . G_i - c_i (mixture/pressure_solve.hpp). c may be empty where no
  // wall moves (c_i = 0).
  virtual void velocityGradients(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, ConstVec3ArrayView x,
                                 std::span<Vec3> G, std::span<Real> c) const = 0;
  // Adds the walls' pressure and viscous force per unit volume of the fluid particle.
  struct ForceInputs {
    ConstVec3ArrayView x;
    std::span<const Vec3> u;
    std::span<const Real> rho, p, rhoM;
    const NeighborList* fluidNeighbors = nullptr;  // the fluid's own lists (for pressure extrapolation)
    Real viscosity = 0;     // eta of Eq. 14, applied at walls to the normal relative velocity (free slip)
    Real wallFriction = 0;  // eta_w on the whole relative velocity (no slip); 0: frictionless walls
    Real epsH2 = 0;
    Vec3 gravity{};
    // Whether p_b carries the body force of a moving wall's acceleration (-a_b) with gravity: not for
    // a pressure impulse (Pa s) or a force without pressure (DFSPH's divergence solve and viscous force).
    bool wallAcceleration = true;
    // Whether p pushes at all: false for a force without pressure (DFSPH's viscous force), where
    // p is not read (it may be empty) and p_b is zero.
    bool pressure = true;
    // The fluid's positions again, as records with x_i first (the pressure solves' points,
    // mixture/pressure_solve.hpp; forEachNeighborRecord), for the extrapolation's pass over the
    // fluid neighbours; empty: it reads x.
    std::span<const Real> fluidPoints{};
    // The walls' pressure force in two shares, for static walls (DFSPH's solves, which evaluate it
    // some seven times a part at the same positions). Where no sample's p_b is clamped at 0, p_b =
    // c_i - rho_i g . x_ib with c_i = p~_i + rho_i g . (x_i - x~_i), so the force is
    // -(p_i + c_i) G_i + rho_i S_i, S_i = sum_b V_b (g . x_ib) grad W_ib.
    //  - push: adds push_i S_i times rho_i (the share without the fluid's pressure: the viscous
    //    force's pass carries it, with push = g times its sub-steps);
    //  - wallGrad (G_i of velocityGradients, these walls alone): the pressure's pass adds the rest,
    //    -(p_i + c_i) G_i where c_i >= rho_i |g| h (then no p_b clamps), and otherwise the samples'
    //    force less rho_i S_i.
    Vec3 push{};
    std::span<const Vec3> wallGrad{};
  };
  virtual void addForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const ForceInputs& in,
                         std::span<Vec3> f) const = 0;

  virtual Index particleCount() const = 0;
  virtual ConstVec3ArrayView particlePositions() const = 0;
  virtual std::size_t allocatedBytes() const = 0;
};

}  // namespace mixsph
