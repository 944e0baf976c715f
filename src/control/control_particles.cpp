#include "control/control_particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mixsph {

namespace {

// cos x for x in [0, pi / 4] (r in [0, h]): its Taylor polynomial to x^6, within 2e-6.
inline Real cosQuarter(Real x) {
  const Real x2 = x * x;
  return Real(1) + x2 * (Real(-1.0 / 2) + x2 * (Real(1.0 / 24) + x2 * Real(-1.0 / 720)));
}

}  // namespace

ControlParticles::ControlParticles(std::vector<ControlTarget> targets, RigidMotion motion, double blend, Real k2,
                                   Real k3)
    : targets_(std::move(targets)), motion_(std::move(motion)), blend_(blend), k2_(k2), k3_(k3), still_(motion_.still()) {}

std::vector<double> ControlParticles::targetWeights(double t) const {
  std::vector<double> w;
  targetWeights(t, w);
  return w;
}

void ControlParticles::targetWeights(double t, std::vector<double>& w) const {
  const std::size_t n = targets_.size();
  w.assign(n, 0.0);
  std::size_t current = 0;  // the last target whose time has come (the first before any)
  for (std::size_t i = 1; i < n; ++i)
    if (t >= targets_[i].time) current = i;
  w[current] = 1;
  if (blend_ > 0 && current > 0 && t < targets_[current].time + blend_) {
    const double f = (t - targets_[current].time) / blend_;
    w[current] = f;
    w[current - 1] = 1 - f;
  }
}

void ControlParticles::place(const ExecutionPolicy& policy, double t, const UniformGrid& grid) {
  targetWeights(t, weights_);
  const std::vector<double>& w = weights_;
  if (still_ && w == placedWeights_) return;
  placedWeights_ = w;
  const RigidState pose = motion_.state(t);
  posed_.resize(0);
  posedWeight_.clear();
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    if (w[i] <= 0) continue;
    for (const Vec3d& p : targets_[i].points) {
      posed_.push_back(Vec3(pose.position(p)));
      posedWeight_.push_back(Real(w[i]));
    }
  }
  const double big = std::numeric_limits<double>::max();
  sort_.sort(policy, grid, Box{{-big, -big, -big}, {big, big, big}}, posed_.view());
  const Index m = posed_.size();
  sorted_.resize(m);
  weight_.resize(m);
  density_.resize(m);
  const auto order = sort_.order();
  const auto to = sorted_.view();
  const auto from = posed_.view();
  reach_ = Aabb{};
  for (Index j = 0; j < m; ++j) {
    to.set(j, from[order[j]]);
    weight_[j] = posedWeight_[order[j]];
    reach_.grow(Vec3d(to[j]));
  }
}

void ControlParticles::add(const ExecutionPolicy& policy, const ControlState& s, Index phase, Real weight,
                           std::span<Vec3> accel) {
  const UniformGrid& grid = *s.grid;
  const Real h = s.kernel->supportRadius(), h2 = h * h;
  place(policy, s.time, grid);
  const Index m = sorted_.size();
  if (m == 0) return;
  const Index K = s.phases;
  const auto cx = sorted_.view();
  const auto cellOf = sort_.cellStart();
  // Fake densities: rho_j = V0 sum_i alpha_k,i W_ji over the fluid around control particle j.
  forEachParticle(policy, m, [&](Index j) {
    const Vec3 xj = cx[j];
    Real sum = 0;
    grid.forEachNeighborRow(xj, [&](Index c0, Index c1) {
      for (Index i = s.cellStart[c0]; i < s.cellStart[c1 + 1]; ++i) {
        const Real r2 = squaredNorm(s.x[i] - xj);
        if (r2 < h2) sum += s.alpha[std::size_t(i) * K + phase] * s.kernel->W(std::sqrt(r2));
      }
    });
    density_[j] = s.V0 * sum;
  });
  // The force: over the control particles around each fluid particle holding the phase.
  const Aabb reach = reach_.expanded(h);
  const Real quarterPiOverH = Real(std::numbers::pi / 4) / h;
  forEachParticle(policy, Index(s.rhoM.size()), [&](Index i) {
    if (s.alpha[std::size_t(i) * K + phase] < s.threshold) return;
    const Vec3 xi = s.x[i];
    if (!reach.contains(Vec3d(xi))) return;
    Vec3 f{};
    grid.forEachNeighborRow(xi, [&](Index c0, Index c1) {
      for (Index j = cellOf[c0]; j < cellOf[c1 + 1]; ++j) {
        const Vec3 d = xi - cx[j];
        const Real r2 = squaredNorm(d);
        if (r2 >= h2 || r2 <= Real(1e-12) * h2) continue;
        const Real r = std::sqrt(r2);
        f -= d * (weight_[j] * k2_ / (density_[j] + k3_) * cosQuarter(quarterPiOverH * r) / r);
      }
    });
    accel[std::size_t(i) * K + phase] += f * (weight * s.rho[i] / s.rhoM[i]);
  });
}

std::size_t ControlParticles::allocatedBytes() const {
  std::size_t bytes = sort_.allocatedBytes() + (posedWeight_.capacity() + weight_.capacity() + density_.capacity()) * sizeof(Real);
  bytes += std::size_t(posed_.size() + sorted_.size()) * 3 * sizeof(Real);
  for (const ControlTarget& t : targets_) bytes += t.points.capacity() * sizeof(Vec3d);
  return bytes;
}

}  // namespace mixsph
