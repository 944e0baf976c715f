#pragma once
// SPEC section 3 / the paper's Algorithm 2: phase transport by pairwise fluxes, with one of
// four ways of keeping fractions non-negative, then clamping and normalisation; optionally
// the phase velocities carried by the same fluxes (momentum_carry.hpp).

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "transport/momentum_carry.hpp"
#include "transport/phase_fluxes.hpp"
#include "transport/transport_params.hpp"

namespace mixsph {

// What one transport step did, for the statistics.
struct TransportReport {
  Real minPredicted[kMaxPhases];  // smallest alpha~_k before clamping
  Index negativeParticles = 0;    // particles with a negative fraction left for the clamp
  Index iterations = 0;           // lambda updates done (lambda mode; limiter: 1 if it limited any)
  Index correctedParticles = 0;   // lambda mode: particles whose first prediction went negative;
                                  // limiter: particles whose outflows were limited (lambda_i < 1)
};

// A way of predicting alpha^{n+1} from alpha^n and the fluxes (before clamping).
class TransportScheme {
 public:
  virtual ~TransportScheme() = default;
  // Writes the prediction alpha~ (K per particle) and fills the report's iteration counts.
  virtual void predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                       TransportReport& report) = 0;
  // Whether fractions above 1 are clamped too before normalising (the old fix does).
  virtual bool clampsAboveOne() const { return false; }
  // The factors lambda_i of the last prediction, whose pairs' fluxes were scaled by
  // min(lambda_i, lambda_j); empty if unscaled.
  virtual std::span<const Real> fluxScale() const { return {}; }
  // carry_momentum: the phase velocities carried by the final fluxes of the last prediction
  // (momentum_carry.hpp). The default is for fluxes scaled by fluxScale().
  virtual void carryMomentum(const ExecutionPolicy& policy, const TransportInputs& in,
                             const PhaseVelocityCarry& v) const {
    carryScaledMomentum(policy, in, fluxScale(), v);
  }
  // Bytes the scheme keeps between steps.
  virtual std::size_t allocatedBytes() const { return 0; }
};

std::unique_ptr<TransportScheme> makeTransportScheme(const TransportParams& params);

// Eq. 20 with lambda_ij = 1 for every particle: alpha~ = alpha^n + dt sum_j (T_m + T_d). If
// `negative` is given, it flags per particle whether a prediction is negative.
void predictUnscaled(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                     std::span<std::uint8_t> negative = {});

// Phase transport of one step: the chosen scheme's prediction, then the last lines of
// Algorithm 2: negatives (and, for the old fix, values above 1) clamped, each particle's
// fractions normalised to sum 1.
class PhaseTransport {
 public:
  explicit PhaseTransport(const TransportParams& params) : scheme_(makeTransportScheme(params)) {}

  // Writes alpha^{n+1} (K per particle) into alphaNext.
  TransportReport transport(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext);
  // carry_momentum, after transport() with the same inputs: the phase velocities uk (K per
  // particle) carried by its fluxes, in place; u the mixture velocity, taken by a phase whose
  // fraction ends below `threshold`.
  void carryMomentum(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Vec3> uk,
                     std::span<const Vec3> u, Real threshold);
  // drop_blocked_drift, after transport() with the same inputs (dt and the spacing s): where the
  // correction scaled a particle's pairs, the drift it held back decays. With mu_i the share of
  // the particle's exchange that the correction let through,
  //   mu_i = sum_j lambda_ij F_ij / sum_j F_ij,   F_ij = sum_k |T_k,ij|,
  // and c_i = dt max_k |u_k,i - u_i| / s its phases' drift in spacings this step,
  //   u_k,i <- u_i + mu_i^c_i (u_k,i - u_i):
  // the share held back goes in the time a phase takes to cross a particle, whatever the step
  // (over a time T the factors multiply to mu^(distance / s)), and the mixture velocity
  // u_i = sum_k alpha^n_k,i u_k,i stays. At an interface between pure layers every pair of a
  // mixed particle is scaled by a pure neighbour's lambda = 0 (it would lose the phase it does
  // not hold): the particle cannot move its phases, and kept, buoyancy against a weak drag raises
  // their velocities step after step (transport.json at 2.5 s: 13.0 m/s with WCSPH, 15.4 with
  // DFSPH, in particles at rest); when such a particle loses its other phase its mixture
  // velocity jumps to them, and a drop leaves a settled tank. Only particles with a scaled pair
  // are visited (visitSeedsAndNeighbors). Nothing for the corrections that scale no pair (none,
  // old).
  void dropBlockedDrift(const ExecutionPolicy& policy, const TransportInputs& in, Real spacing, std::span<Vec3> uk,
                        std::span<const Vec3> u);
  std::size_t allocatedBytes() const {
    return scheme_->allocatedBytes() + partials_.capacity() * sizeof(Partial) + ukNext_.capacity() * sizeof(Vec3) +
           (scaled_.capacity() + dirtyList_.capacity() + blockOffsets_.capacity()) * sizeof(Index) + marked_.capacity();
  }

 private:
  struct Partial {
    Real minAlpha[kMaxPhases];
    Index negative = 0;
  };
  void clampAndNormalize(const ExecutionPolicy& policy, Index phases, std::span<Real> alpha, TransportReport& report);

  std::unique_ptr<TransportScheme> scheme_;
  std::vector<Partial> partials_;
  std::vector<Vec3> ukNext_;  // the carried velocities, before they replace u_k
  // dropBlockedDrift: the particles with lambda_i < 1 (in increasing order), where each block's
  // of them begin in that list, the particles visited, and whether a particle is listed among
  // those (cleared after every use).
  std::vector<Index> scaled_, blockOffsets_, dirtyList_;
  std::vector<std::uint8_t> marked_;
};

}  // namespace mixsph
