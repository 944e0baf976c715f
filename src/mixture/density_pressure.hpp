#pragma once
// SPEC section 2, steps 2-3: the number-density estimate (Eq. 11) and the Tait equation of
// state (Eq. 12).

#include <span>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

// Eq. 11, rho_i = m_i sum_j W_ij with m_i = rho_m,i V0, written as the ratio
// rho_i / rho_m,i = V0 (W(0) + sum_{j != i} W_ij) so that it does not depend on the masses
// of the neighbours (the number-density form of Solenthaler & Pajarola 2008).
// With `records` (not empty: x_i in the first three of every kRecordReals, writeRecords) the
// neighbours' positions are read from them, one 16-byte load per neighbour where the lanes read
// three values one by one: the same arithmetic.
void computeDensityRatio(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, Real V0,
                         const NeighborList& neighbors, ConstVec3ArrayView x, std::span<Real> ratio,
                         std::span<const Real> records = {});

// Eq. 12 with exponent 7, clamped at zero: p_i = max(0, kappa rho_m,i (ratio^7 - 1)).
// `rho` holds the ratio on entry and the density rho_i = ratio rho_m,i on return. (The
// particle volume V_i = m_i / rho_i = V0 rho_m,i / rho_i is not stored: the force pass
// derives it from the two.)
void computePressure(const ExecutionPolicy& policy, Real kappa, std::span<const Real> rhoM, std::span<Real> rho,
                     std::span<Real> p);

}  // namespace mixsph
