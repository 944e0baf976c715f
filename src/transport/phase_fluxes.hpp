#pragma once
// SPEC section 3, Eq. 17-19: the phase fluxes between two particles. With the rest volume V0
// (not V_j) both fluxes are antisymmetric: the volume of phase k that leaves i enters j.
//
//   T_m,ij = - V0 (alpha_k,i u_mk,i + alpha_k,j u_mk,j) . grad W_ij            (drift)
//   T_d,ij = + 2 C_d V0 (alpha_k,i - alpha_k,j) (x_ij . grad W_ij) / (x_ij . x_ij + eps h^2)
//
// x_ij . grad W_ij <= 0, so T_d moves phase k from the richer particle to the poorer one
// (diffusion smooths); a drift pointing from i to j moves phase k from i to j.

#include <span>

#include "core/parallel.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/phase_table.hpp"

namespace mixsph {

struct TransportInputs {
  Index phases = 2;                    // K
  Real dt = 0, V0 = 0;
  Real diffusion = 0;                  // C_d
  Real epsH2 = 0;                      // eps h^2
  const CubicSplineKernel* kernel = nullptr;
  const NeighborList* neighbors = nullptr;
  std::span<const Vec3> x;             // positions the fluxes are evaluated at
  std::span<const Real> alpha;         // alpha^n, K per particle
  std::span<const Vec3> drift;         // alpha_k u_mk, K per particle
};

// Visits the fluxes of particle i with each neighbour: visit(j, Tm, Td) with Tm[k], Td[k]
// the fluxes T_m,ij and T_d,ij of phase k (volume fraction per second into i). KC is the
// phase count if known at compile time, else 0 (dispatchPhaseCount).
template <Index KC, class Visit>
inline void forEachPairFlux(const TransportInputs& in, Index i, Visit&& visit) {
  const Index K = phaseCount<KC>(in.phases);
  const CubicSplineKernel kernel = *in.kernel;  // a local copy stays in registers
  const Real h2 = kernel.supportRadius2();
  const Real twoCdV0 = Real(2) * in.diffusion * in.V0;
  const Vec3 xi = in.x[i];
  const Real* ai = &in.alpha[std::size_t(i) * K];
  const Vec3* qi = &in.drift[std::size_t(i) * K];
  Real Tm[KC ? KC : kMaxPhases], Td[KC ? KC : kMaxPhases];
  for (Index j : (*in.neighbors)[i]) {
    const Vec3 x_ij = xi - in.x[j];
    const Real r2 = squaredNorm(x_ij);
    if (r2 >= h2) continue;  // the list was built before advection
    const Real g = kernel.gradFactor(std::sqrt(r2));
    const Vec3 gradW = x_ij * g;
    const Real d = twoCdV0 * (r2 * g) / (r2 + in.epsH2);  // x_ij . grad W = r^2 g
    const Real* aj = &in.alpha[std::size_t(j) * K];
    const Vec3* qj = &in.drift[std::size_t(j) * K];
    for (Index k = 0; k < K; ++k) {
      Tm[k] = -in.V0 * dot(qi[k] + qj[k], gradW);
      Td[k] = d * (ai[k] - aj[k]);
    }
    visit(j, Tm, Td);
  }
}

}  // namespace mixsph

namespace mixsph {

// Eq. 20 for one particle: alpha~_k,i = alpha^n_k,i + dt sum_j w_ij (T_m,ij + T_d,ij), with the
// pair weight w_ij = weight(j) (lambda_ij; 1 without correction). Writes the K predictions to
// `out` and returns whether any is negative.
template <Index KC, class Weight>
inline bool predictParticle(const TransportInputs& in, Index i, Weight&& weight, Real* out) {
  const Index K = phaseCount<KC>(in.phases);
  Real acc[KC ? KC : kMaxPhases] = {};
  forEachPairFlux<KC>(in, i, [&](Index j, const Real* Tm, const Real* Td) {
    const Real w = weight(j);
    for (Index k = 0; k < K; ++k) acc[k] += w * (Tm[k] + Td[k]);
  });
  bool negative = false;
  const Real* ai = &in.alpha[std::size_t(i) * K];
  for (Index k = 0; k < K; ++k) {
    out[k] = ai[k] + in.dt * acc[k];
    negative |= out[k] < Real(0);
  }
  return negative;
}

}  // namespace mixsph
