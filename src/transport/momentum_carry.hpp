#pragma once
// carry_momentum: phase volume that moves into a particle brings its phase velocity. The paper
// drops the advection term u_k . grad u_k of the phase momentum equation; its donor-cell form
// is this, with F_k,ij the pair's final (corrected) flux of phase k into i, F+ = max(F, 0) its
// inflow (donor j) and F- = max(-F, 0) its outflow (donor i):
//
//   u_k,i <- (alpha^n_k,i u_k,i - dt sum_j F-_k,ij u_k,i + dt sum_j F+_k,ij u_k,j) / alpha^{n+1}_k,i
//   alpha^{n+1}_k,i = alpha^n_k,i - dt sum_j F-_k,ij + dt sum_j F+_k,ij
//
// F is exactly antisymmetric (F+_k,ij = F-_k,ji), so the volume-weighted velocity that leaves
// one particle enters the other, and the phase momentum sum_i alpha_k,i rho_k V0 u_k,i is kept
// by the transport to round-off; u_k,i becomes the volume-weighted mean of what stays and what
// came in. The denominator is computed from the same fluxes, so it is alpha^{n+1} before the
// clamp: with the limiter, alpha^{n+1} itself to round-off.
//
// Guards. A donor cannot give away more than it holds: where a correction mode lets a
// particle's outflow exceed alpha^n (none, old, lambda where two rounds did not suffice; that
// mode's clamp then breaks conservation anyway) what stays counts as zero and u_k,i becomes the
// inflows' mean, so no velocity is extrapolated. Below the phase threshold the phase takes the
// mixture velocity, as MixtureSolver::updateFromFractions does.

#include <algorithm>
#include <span>

#include "transport/phase_fluxes.hpp"

namespace mixsph {

struct PhaseVelocityCarry {
  std::span<const Vec3> uk;  // u_k before the transport, K per particle
  std::span<const Vec3> u;   // mixture velocity, taken by a phase that (almost) vanishes
  std::span<Vec3> ukNext;    // u_k after the transport, K per particle
  Real threshold = 0;        // the phase threshold (SolverParams::phaseThreshold)
};

// The carried velocities of particle i. fluxes(i, j, geo, add) calls add(k, F) with the final
// flux F into i of every phase k of the pair (i, j), given the pair's geometry (values, not an
// array, so that the loop over neighbours is vectorised).
template <Index KC, class PairFluxes>
inline void carryParticle(const TransportInputs& in, const CubicSplineKernel& kernel, const PhaseVelocityCarry& v,
                          Index i, PairFluxes& fluxes) {
  constexpr Index KM = KC ? KC : kMaxPhases;
  const Index K = phaseCount<KC>(in.phases);
  const Real twoCdV0 = Real(2) * in.diffusion * in.V0, epsH2 = in.epsH2;
  const Vec3 xi = in.x[i];
  const Vec3* uk = v.uk.data();
  // Per phase: the inflow, the outflow and the inflow's momentum sum_j F+ u_k,j.
  Real gained[KM][kLanes] = {}, lost[KM][kLanes] = {};
  Real px[KM][kLanes] = {}, py[KM][kLanes] = {}, pz[KM][kLanes] = {};
  forEachNeighborLane(*in.neighbors, i, [&](int t, Index j, Real w) {
    const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
    fluxes(i, j, geo, [&](Index k, Real F) {
      const Real f = w * F;
      const Real gain = std::max(f, Real(0));
      gained[k][t] += gain;
      lost[k][t] += std::max(-f, Real(0));
      const Vec3 uj = uk[j * K + k];
      px[k][t] += gain * uj.x;
      py[k][t] += gain * uj.y;
      pz[k][t] += gain * uj.z;
    });
  });
  for (Index k = 0; k < K; ++k) {
    const std::size_t ik = std::size_t(i) * K + k;
    const Real stays = std::max(in.alpha[ik] - in.dt * laneSum(lost[k]), Real(0));
    const Real volume = stays + in.dt * laneSum(gained[k]);
    const Vec3 momentum = uk[ik] * stays + laneSum(px[k], py[k], pz[k]) * in.dt;
    v.ukNext[ik] = volume > Real(0) && volume >= v.threshold ? momentum * (Real(1) / volume) : v.u[i];
  }
}

// The carried velocities of every particle, for the final fluxes w_ij T_k,ij with the pair
// factor w_ij = min(lambda_i, lambda_j) (lambda, limiter; 1 if `lambda` is empty: none).
void carryScaledMomentum(const ExecutionPolicy& policy, const TransportInputs& in, std::span<const Real> lambda,
                         const PhaseVelocityCarry& v);

}  // namespace mixsph
