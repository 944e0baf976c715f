#pragma once
// The mechanical energy of a run watched frame by frame. In a closed scene (no inflow, no moving
// walls) the total E = kinetic + potential (mixture/diagnostics.hpp) can be converted (potential
// into kinetic) and dissipated (viscosity, drag, impacts), never made: a total that grows is made
// by the numerics (a time step too long for the speed of sound, walls that push too hard, ...),
// and the run says so once, at the first frame where it does.
//
// The rule: warn when E(t) - E(0) > kTolerance * E_ref, with E_ref = max(E(0), M |g| h).
// E(0) alone fails where it is close to 0, which the choice of x_ref (the domain's lowest corner)
// allows: a thin layer resting on the domain's floor has almost no potential energy, and 1 % of
// almost nothing is a tolerance no solver meets. M |g| h, the work of lifting the whole fluid by
// one support radius, is the smallest energy change the discretisation resolves (the settling of
// a WCSPH fluid under gravity moves its centre of mass by a fraction of h), so it bounds the
// reference from below. Without gravity and without initial motion both are 0, and any energy the
// fluid gains is reported: it had nothing to convert.

#include <cstdint>
#include <optional>
#include <string>

#include "core/byte_stream.hpp"

namespace mixsph {

// How a run's energy went, for summary.json.
struct EnergyReport {
  double initial = 0, final = 0;  // E at the first and the last frame (J)
  double reference = 0;           // E_ref (J)
  double largestGrowth = 0;       // max over frames of (E(t) - E(0)) / E_ref; 0 if it never grew
  bool checked = true;            // false where the scene puts energy in (inflow, moving walls)
};

class EnergyWatch {
 public:
  // The growth over E(0), as a fraction of E_ref, past which a run is warned about.
  static constexpr double kTolerance = 0.01;

  // M |g| h: the lower bound of E_ref, from the fluid's mass M (kg), |g| (m/s^2) and the support
  // radius h (m).
  static double referenceFloor(double mass, double gravity, double supportRadius) {
    return mass * gravity * supportRadius;
  }

  // initialTotal: E(0) (J); floor: referenceFloor() (J).
  EnergyWatch(double initialTotal, double floor);

  // (total - E(0)) / E_ref, negative where the energy fell; with E_ref = 0, +infinity for any
  // gain and 0 otherwise.
  double growth(double total) const;

  // Takes one frame's total (J). The first time its growth passes kTolerance, returns the warning
  // (one line naming the frame, the time and the growth in %); nothing before or after.
  std::optional<std::string> observe(std::uint64_t frame, double time, double total);

  double initial() const { return initial_; }
  double reference() const { return reference_; }
  double largestGrowth() const { return largest_; }
  double last() const { return last_; }
  // For checkpoints: all it has seen, and back.
  void save(ByteWriter& out) const;
  static EnergyWatch load(ByteReader& in);

 private:
  double initial_, floor_, reference_, last_;
  double largest_ = 0;
  bool warned_ = false;
};

}  // namespace mixsph
