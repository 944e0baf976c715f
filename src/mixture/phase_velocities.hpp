#pragma once
// SPEC section 2, steps 5-6, the heart of the dynamic model: every phase is accelerated by
// the shared forces divided by its own rest density (Eq. 15), then the phases are coupled by
// the linear drag of Eq. 3 (Eq. 16, explicit, or its backward-Euler closed form).

#include <span>

#include "core/parallel.hpp"
#include "mixture/solver_params.hpp"

namespace mixsph {

struct PhaseVelocityInputs {
  Index phases = 2;            // K
  std::span<const Real> rhoK;  // rho_k, K values
  Real dt = 0;
  Vec3 gravity{};
  Real kd = 0;                    // drag coefficient k_d
  std::span<const Real> alpha;    // alpha^n, K per particle
  std::span<const Real> rhoM;     // rho_m,i
  std::span<const Vec3> f;        // (F^p + F^v) / V_i
  std::span<const Vec3> control;  // a^ctrl, K per particle, or empty
  // Equilibrium model only:
  std::span<const Vec3> u;    // u^n, mixture velocity (may alias PhaseVelocityOutputs::u)
  std::span<const Real> rho;  // rho_i, so that F / m_i = f_i / rho_i
  Real separation = 0;        // C_m
  Real response = 0;          // time over which the drift follows its equilibrium value (s)
  Real threshold = 0;         // phases below it have no drift
};

struct PhaseVelocityOutputs {
  std::span<Vec3> uk;     // u_k: u^n on entry, u^{n+1} on return (K per particle)
  std::span<Vec3> u;      // u^{n+1}_i = sum_k alpha^n_k u^{n+1}_k (written over u^n)
  // alpha^n_k u_mk = alpha_k (u^{n+1}_k - u^{n+1}) of phases 0..K-2, K-1 per particle (sum_k
  // alpha_k u_mk = 0 gives the last). May be the storage of in.f: particle i's force is read
  // before its drift is written.
  std::span<Vec3> drift;
};

void updatePhaseVelocities(const ExecutionPolicy& policy, DragIntegration integration, const PhaseVelocityInputs& in,
                           const PhaseVelocityOutputs& out);

// SPEC section 6, the previous (equilibrium) model of Jiang et al. 2020 for comparison: the
// mixture moves as one fluid, u^{n+1} = u^n + dt (F_i / m_i + g), and the drift is the local
// equilibrium one, u_mk = C_m (rho_k - rho_m) / rho_m (g - a), with a = F_i / m_i + g the
// mixture acceleration of this step (zero drift for phases below the threshold). Phase
// velocities are stored as u^{n+1} + u_mk. With a response time tau > 0 the drift follows
// that value with a first-order lag, u_mk += min(1, dt / tau) (u_mk,eq - u_mk), u_mk read
// back from the stored phase velocities: the acceleration of weakly compressible SPH is
// noisy (tens of g from step to step at a wall), and a drift proportional to it at once
// feeds back through the mixture density into the pressure and blows up.
void updateEquilibriumVelocities(const ExecutionPolicy& policy, const PhaseVelocityInputs& in,
                                 const PhaseVelocityOutputs& out);

// One particle's drag update on intermediate velocities u*_k (in place), for tests and reuse.
// beta_k = k_d dt rho_m / rho_k. Returns the mixture velocity after the drag.
Vec3 applyDrag(DragIntegration integration, Index K, const Real* alpha, const Real* rhoK, Real kdDt, Real rhoM,
               Vec3* uk);

}  // namespace mixsph
