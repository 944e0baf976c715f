#include "control/phase_controls.hpp"

#include <algorithm>

namespace mixsph {

namespace {

// Calls fn(i, scale) for the particles of `region` holding `phase` above the threshold, scale =
// rho_i / rho_m,i.
template <class Fn>
void forEachControlled(const ExecutionPolicy& policy, const ControlState& s, Index phase, const Region& region,
                       Fn&& fn) {
  const Index K = s.phases;
  forEachParticle(policy, Index(s.rhoM.size()), [&](Index i) {
    if (s.alpha[std::size_t(i) * K + phase] < s.threshold) return;
    const Vec3d x(s.x[i]);
    if (!region.contains(x)) return;
    fn(i, x, s.rho[i] / s.rhoM[i]);
  });
}

}  // namespace

void AttractControl::addAcceleration(const ExecutionPolicy& policy, const ControlState& s, Real weight,
                                     std::span<Vec3> accel) {
  const Vec3d x0 = center(s.time);
  const double h = s.kernel->supportRadius();
  const double epsH2 = 0.01 * h * h;
  const Index K = s.phases, k = phase();
  forEachControlled(policy, s, k, region_, [&](Index i, const Vec3d& x, Real scale) {
    const Vec3d d = x - x0;
    accel[std::size_t(i) * K + k] -= Vec3(d * (k1_ / (dot(d, d) + epsH2))) * (weight * scale);
  });
}

void PatternControl::addAcceleration(const ExecutionPolicy& policy, const ControlState& s, Real weight,
                                     std::span<Vec3> accel) {
  const Index K = s.phases, k = phase();
  forEachControlled(policy, s, k, region_, [&](Index i, const Vec3d& x, Real scale) {
    accel[std::size_t(i) * K + k] -= Vec3(field_.gradient(x) * k4_) * (weight * scale);
  });
}

std::optional<Vec3d> PrescribedVelocityControl::prescribedVelocity(double t) const {
  if (t <= keys_.front().time) return keys_.front().velocity;
  if (t >= keys_.back().time) return keys_.back().velocity;
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double time, const VelocityKeyframe& k) { return time < k.time; });
  const VelocityKeyframe& a = *(next - 1);
  const VelocityKeyframe& b = *next;
  const double f = (t - a.time) / (b.time - a.time);
  return a.velocity * (1 - f) + b.velocity * f;
}

void FilterControl::addAcceleration(const ExecutionPolicy& policy, const ControlState& s, Real weight,
                                    std::span<Vec3> accel) {
  const Index K = s.phases, k = phase();
  // Backward Euler of du/dt = -k_f u on the velocity the phase would have after this step's
  // forces, u' = u^n + dt (f / rho_k + g): u* = u' / (1 + k_f dt), written as an acceleration,
  // so that a phase held against a pressure head comes to rest for any k_f (the drag on u^n
  // alone would leave it creeping at dt times its acceleration).
  const Real dt = s.dt, rate = Real(kf_ / (1 + kf_ * s.dt));
  const Real invRho = Real(1) / s.rhoK[k];
  if (near_) near_->add(policy, s, k, weight, accel);
  forEachControlled(policy, s, k, region_, [&](Index i, const Vec3d&, Real) {
    const std::size_t ik = std::size_t(i) * K + k;
    const Vec3 u = s.uk[ik] + (s.f[i] * invRho + s.gravity + accel[ik]) * dt;
    accel[ik] -= u * (weight * rate);
  });
}

}  // namespace mixsph
