#pragma once
// SPEC section 2, step 4: the forces on the particle as a whole, per unit volume of the
// particle, f_i = (F^p_i + F^v_i) / V_i.

#include <span>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

// Constants of the pair forces, hoisted out of the loop.
struct PairForceParams {
  Real eta = 0;    // artificial viscosity coefficient of Eq. 14 (m^2/s)
  Real epsH2 = 0;  // epsilon h^2 of Eq. 14
  Real V0 = 0;     // rest volume s^3
};

// Eq. 13, F^p_i = - sum_j V_i V_j (p_i + p_j) grad W_ij (a positive pressure pushes apart), and
// Eq. 14, F^v_i = - sum_j m_i m_j Pi_ij grad W_ij with
// Pi_ij = - 2 eta / (rho_i + rho_j) min(0, u_ij . x_ij) / (x_ij . x_ij + eps h^2)
// (Becker & Teschner 2007). Writes f_i = (F^p_i + F^v_i) / V_i, with V_j = V0 rho_m,j / rho_j.
// An empty p: the viscous force alone (DFSPH's, whose solves find the pressure). With `points`
// (not empty) x_j and V_j are read from those records (kRecordReals per particle: x_j and V_j
// as rho_m,j V0 / rho_j; the solves' points, or the transport's with WCSPH).
void computePairForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const PairForceParams& c,
                       const NeighborList& neighbors, ConstVec3ArrayView x, std::span<const Vec3> u,
                       std::span<const Real> rho, std::span<const Real> p, std::span<const Real> rhoM,
                       std::span<Vec3> f, std::span<const Real> points = {});

}  // namespace mixsph
