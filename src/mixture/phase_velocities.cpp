#include "mixture/phase_velocities.hpp"

#include <algorithm>
#include <array>

#include "particles/phase_table.hpp"

namespace mixsph {

namespace {

Vec3 mixtureVelocity(Index K, const Real* alpha, const Vec3* uk) {
  Vec3 u{};
  for (Index k = 0; k < K; ++k) u += uk[k] * alpha[k];
  return u;
}

}  // namespace

Vec3 applyDrag(DragIntegration integration, Index K, const Real* alpha, const Real* rhoK, Real kdDt, Real rhoM,
               Vec3* uk) {
  if (integration == DragIntegration::Explicit) {
    // Eq. 16: u^{n+1}_k = u*_k - k_d dt (rho_m / rho_k) (u*_k - u*).
    const Vec3 uStar = mixtureVelocity(K, alpha, uk);
    for (Index k = 0; k < K; ++k) uk[k] -= (uk[k] - uStar) * (kdDt * rhoM / rhoK[k]);
  } else {
    // Backward Euler: u_k = (u*_k + beta_k u_m) / (1 + beta_k), and u_m = sum alpha_k u_k gives
    // u_m = [sum alpha_k u*_k / (1 + beta_k)] / [sum alpha_k / (1 + beta_k)] (the SPEC's
    // denominator 1 - sum alpha_k beta_k / (1 + beta_k), written without cancellation).
    std::array<Real, kMaxPhases> inv;
    Vec3 num{};
    Real den = 0;
    for (Index k = 0; k < K; ++k) {
      inv[k] = Real(1) / (Real(1) + kdDt * rhoM / rhoK[k]);
      num += uk[k] * (alpha[k] * inv[k]);
      den += alpha[k] * inv[k];
    }
    const Vec3 um = num / den;
    for (Index k = 0; k < K; ++k) {
      const Real beta = kdDt * rhoM / rhoK[k];
      uk[k] = (uk[k] + um * beta) * inv[k];
    }
  }
  return mixtureVelocity(K, alpha, uk);
}

void updatePhaseVelocities(const ExecutionPolicy& policy, DragIntegration integration, const PhaseVelocityInputs& in,
                           const PhaseVelocityOutputs& out) {
  const Index K = in.phases;
  const Real dt = in.dt, kdDt = in.kd * in.dt;
  std::array<Real, kMaxPhases> invRhoK;
  for (Index k = 0; k < K; ++k) invRhoK[k] = Real(1) / in.rhoK[k];
  const bool controlled = !in.control.empty();
  forEachParticle(policy, Index(in.rhoM.size()), [&](Index i) {
    const Real* alpha = &in.alpha[std::size_t(i) * K];
    Vec3* uk = &out.uk[std::size_t(i) * K];
    // Eq. 15: u*_k = u^n_k + dt ((F^p + F^v) / (rho_k V_i) + g + a^ctrl_k).
    for (Index k = 0; k < K; ++k) {
      Vec3 a = in.f[i] * invRhoK[k] + in.gravity;
      if (controlled) a += in.control[std::size_t(i) * K + k];
      uk[k] += a * dt;
    }
    const Vec3 u = applyDrag(integration, K, alpha, in.rhoK.data(), kdDt, in.rhoM[i], uk);
    out.u[i] = u;
    for (Index k = 0; k + 1 < K; ++k) out.drift[std::size_t(i) * (K - 1) + k] = (uk[k] - u) * alpha[k];
  });
}

}  // namespace mixsph

namespace mixsph {

void updateEquilibriumVelocities(const ExecutionPolicy& policy, const PhaseVelocityInputs& in,
                                 const PhaseVelocityOutputs& out) {
  const Index K = in.phases;
  const Real follow = in.response > 0 ? std::min(Real(1), in.dt / in.response) : Real(1);
  forEachParticle(policy, Index(in.rhoM.size()), [&](Index i) {
    const Real* alpha = &in.alpha[std::size_t(i) * K];
    Vec3* uk = &out.uk[std::size_t(i) * K];
    const Vec3 a = in.f[i] / in.rho[i] + in.gravity;
    const Vec3 uOld = in.u[i];
    const Vec3 u = uOld + a * in.dt;
    const Vec3 gMinusA = in.gravity - a;
    const Real rhoM = in.rhoM[i];
    out.u[i] = u;
    for (Index k = 0; k < K; ++k) {
      const Vec3 target = alpha[k] < in.threshold ? Vec3{} : gMinusA * (in.separation * (in.rhoK[k] - rhoM) / rhoM);
      const Vec3 previous = uk[k] - uOld;
      const Vec3 u_mk = previous + (target - previous) * follow;
      uk[k] = u + u_mk;
      if (k + 1 < K) out.drift[std::size_t(i) * (K - 1) + k] = u_mk * alpha[k];
    }
  });
}

}  // namespace mixsph
