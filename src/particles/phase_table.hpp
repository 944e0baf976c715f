#pragma once
// The phases of a mixture: K >= 2 of them, each with its own rest density.

#include <span>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

// The most phases a scene may have; per-particle scratch arrays are sized by it.
inline constexpr Index kMaxPhases = 16;

struct Phase {
  std::string name;
  double restDensity = 1000.0;            // rho_k, kg/m^3, > 0
  Vec3d color{0.5, 0.5, 0.5};  // display colour, RGB in [0, 1]
};

class PhaseTable {
 public:
  PhaseTable() = default;
  explicit PhaseTable(std::vector<Phase> phases) : phases_(std::move(phases)) {
    for (const Phase& p : phases_) rho_.push_back(Real(p.restDensity));
  }

  Index count() const { return Index(phases_.size()); }
  const Phase& operator[](Index k) const { return phases_[k]; }
  std::span<const Phase> phases() const { return phases_; }
  // rho_k of every phase, in the solver's precision.
  std::span<const Real> restDensities() const { return rho_; }

  // rho_m = sum_k alpha_k rho_k for one particle's fractions.
  Real mixtureRestDensity(const Real* alpha) const {
    Real r = 0;
    for (Index k = 0; k < count(); ++k) r += alpha[k] * rho_[k];
    return r;
  }

 private:
  std::vector<Phase> phases_;
  std::vector<Real> rho_;
};

}  // namespace mixsph
