#pragma once
// The controls of individual phases (SPEC section 5, the paper's section 6.2), each acting on one
// phase k between its window's start and end (mixture/phase_control.hpp), on the particles of
// its region where alpha_k is above the phase threshold. Accelerations are per unit mass of the
// phase, times V0 / V_i = rho_i / rho_m,i (a force proportional to m_k = alpha_k rho_k V0,
// divided by alpha_k rho_k V_i).
//
// - AttractControl, the far field: a = -k1 (x - x0) / (|x - x0|^2 + eps h^2), x0 moving with a
//   rigid motion (eps h^2 keeps it finite at the centre).
// - NearFieldControl: control particles sampling target shapes (control_particles.hpp).
// - PatternControl: a = -k4 grad c(x), c the grey level of an image on a plane (pattern_field.hpp).
// - PrescribedVelocityControl: holds the particles and prescribes the two phases' velocities
//   (the solver's held step, mixture_solver.hpp); u piecewise linear between keyframes.
// - FilterControl: inside its region, an extra drag of the phase towards rest at the rate k_f,
//   integrated implicitly on the velocity after the step's forces (u*_k = u'_k / (1 + k_f dt),
//   stable for any k_f), with, optionally, the near field of control particles filling the
//   region, which pulls the phase into it.

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "boundaries/wall_motion.hpp"
#include "control/control_particles.hpp"
#include "control/pattern_field.hpp"
#include "control/region.hpp"
#include "mixture/phase_control.hpp"

namespace mixsph {

class AttractControl : public PhaseControl {
 public:
  AttractControl(Index phase, ControlWindow window, Region region, double k1, Vec3d center, RigidMotion motion)
      : PhaseControl(phase, window), region_(std::move(region)), k1_(k1), center_(center), motion_(std::move(motion)) {}
  void addAcceleration(const ExecutionPolicy& policy, const ControlState& state, Real weight,
                       std::span<Vec3> accel) override;
  // x0 at t.
  Vec3d center(double t) const { return motion_.state(t).position(center_); }

 private:
  Region region_;
  double k1_;
  Vec3d center_;
  RigidMotion motion_;
};

class NearFieldControl : public PhaseControl {
 public:
  NearFieldControl(Index phase, ControlWindow window, ControlParticles particles)
      : PhaseControl(phase, window), particles_(std::move(particles)) {}
  void addAcceleration(const ExecutionPolicy& policy, const ControlState& state, Real weight,
                       std::span<Vec3> accel) override {
    particles_.add(policy, state, phase(), weight, accel);
  }
  const ControlParticles& particles() const { return particles_; }
  std::size_t allocatedBytes() const override { return particles_.allocatedBytes(); }

 private:
  ControlParticles particles_;
};

class PatternControl : public PhaseControl {
 public:
  PatternControl(Index phase, ControlWindow window, Region region, PatternField field, double k4)
      : PhaseControl(phase, window), region_(std::move(region)), field_(std::move(field)), k4_(k4) {}
  void addAcceleration(const ExecutionPolicy& policy, const ControlState& state, Real weight,
                       std::span<Vec3> accel) override;
  const PatternField& field() const { return field_; }

 private:
  Region region_;
  PatternField field_;
  double k4_;
};

struct VelocityKeyframe {
  double time = 0;  // s
  Vec3d velocity;   // m/s
};

class PrescribedVelocityControl : public PhaseControl {
 public:
  // Keyframes in increasing time, at least one; before the first and after the last, theirs.
  PrescribedVelocityControl(Index phase, ControlWindow window, std::vector<VelocityKeyframe> keys)
      : PhaseControl(phase, window), keys_(std::move(keys)) {}
  void addAcceleration(const ExecutionPolicy&, const ControlState&, Real, std::span<Vec3>) override {}
  std::optional<Vec3d> prescribedVelocity(double t) const override;

 private:
  std::vector<VelocityKeyframe> keys_;
};

class FilterControl : public PhaseControl {
 public:
  FilterControl(Index phase, ControlWindow window, Region region, double kf,
                std::optional<ControlParticles> nearField)
      : PhaseControl(phase, window), region_(std::move(region)), kf_(kf), near_(std::move(nearField)) {}
  void addAcceleration(const ExecutionPolicy& policy, const ControlState& state, Real weight,
                       std::span<Vec3> accel) override;
  const Region& region() const { return region_; }
  std::size_t allocatedBytes() const override { return near_ ? near_->allocatedBytes() : 0; }

 private:
  Region region_;
  double kf_;
  std::optional<ControlParticles> near_;
};

}  // namespace mixsph
