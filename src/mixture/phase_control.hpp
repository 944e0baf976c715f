#pragma once
// Forces on one phase alone (SPEC section 5): since every phase has its own velocity, a
// control accelerates phase k of each particle, a^ctrl_k in Eq. 15, and the drag then shares
// the impulse with the other phases. The controls themselves live in src/control/; the solver
// sees this interface only.
//
// A force F on phase k enters as a^ctrl_k = F / (alpha_k rho_k V_i) with V_i = m_i / rho_i, and
// every control force is proportional to m_k = alpha_k rho_k V0, so a control writes its
// acceleration per unit phase mass times V0 / V_i = rho_i / rho_m,i. Only particles where
// alpha_k is above the phase threshold are controlled.

#include <cstddef>
#include <limits>
#include <optional>
#include <span>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

// When a control acts: from `start` to `end`, faded in over `ramp` seconds after the start and
// out over `ramp` before the end (a smoothstep each way); 0 switches it on and off at once.
struct ControlWindow {
  double start = 0, end = std::numeric_limits<double>::infinity(), ramp = 0;
  double release = 0;  // the fade out before `end`
  // The control's weight at t, in [0, 1]: smoothsteps over `ramp` after `start` and `release`
  // before `end`.
  double weight(double t) const;
};

// What a control reads at a step: the state after the forces of step 4, the fluid sorted into
// the solver's grid.
struct ControlState {
  double time = 0;  // t^n (s)
  Real dt = 0;
  Index phases = 2;
  std::span<const Real> rhoK;  // rest densities, K
  Real threshold = 0;          // phase threshold: phases below it are not controlled
  Real V0 = 0;                 // rest volume s^3
  const UniformGrid* grid = nullptr;
  const CubicSplineKernel* kernel = nullptr;
  ConstVec3ArrayView x;              // positions, sorted by cell
  std::span<const Index> cellStart;  // the fluid's particles of cell c: [cellStart[c], cellStart[c + 1])
  std::span<const Real> alpha;       // alpha^n, K per particle
  std::span<const Real> rhoM;        // rest density of the mixture
  std::span<const Real> rho;         // density estimate rho_i
  std::span<const Vec3> uk;          // u^n_k, K per particle
  std::span<const Vec3> f;           // (F^p + F^v) / V_i of step 4
  Vec3 gravity{};
};

class PhaseControl {
 public:
  PhaseControl(Index phase, ControlWindow window) : phase_(phase), window_(window) {}
  virtual ~PhaseControl() = default;

  Index phase() const { return phase_; }
  const ControlWindow& window() const { return window_; }

  // Adds weight times this control's acceleration of its phase to accel (K per particle).
  virtual void addAcceleration(const ExecutionPolicy& policy, const ControlState& state, Real weight,
                               std::span<Vec3> accel) = 0;
  // A prescribed phase velocity field (static geometry transport): u at t, before the weight;
  // none for force controls.
  virtual std::optional<Vec3d> prescribedVelocity(double /*t*/) const { return std::nullopt; }
  virtual std::size_t allocatedBytes() const { return 0; }

 private:
  Index phase_;
  ControlWindow window_;
};

}  // namespace mixsph
