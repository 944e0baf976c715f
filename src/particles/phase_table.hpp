#pragma once
// The phases of a mixture: K >= 2 of them, each with its own rest density.

#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

// The most phases a scene may have; per-particle scratch arrays are sized by it.
inline constexpr Index kMaxPhases = 16;

// The hot loops run over the phases of each neighbour; with the count known at compile time
// they unroll into straight-line code. dispatchPhaseCount(K, fn) calls fn with
// std::integral_constant<Index, K> for K = 2 and 3 (the common cases) and with 0 otherwise;
// phaseCount<KC>(K) is then the count to loop to.
template <class Fn>
decltype(auto) dispatchPhaseCount(Index K, Fn&& fn) {
  switch (K) {
    case 2:
      return fn(std::integral_constant<Index, 2>{});
    case 3:
      return fn(std::integral_constant<Index, 3>{});
    default:
      return fn(std::integral_constant<Index, 0>{});
  }
}
template <Index KC>
constexpr Index phaseCount(Index K) {
  return KC ? KC : K;
}

struct Phase {
  std::string name;
  double restDensity = 1000.0;  // rho_k, kg/m^3, > 0
  Vec3d color{0.5, 0.5, 0.5};   // display colour, RGB in [0, 1]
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
