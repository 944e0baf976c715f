#pragma once
// SPEC section 3 / the paper's Algorithm 2: phase transport by pairwise fluxes, with one of
// three ways of keeping fractions non-negative, then clamping and normalisation.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mixture/solver_params.hpp"
#include "transport/phase_fluxes.hpp"

namespace mixsph {

// What one transport step did, for the statistics.
struct TransportReport {
  Real minPredicted[kMaxPhases];  // smallest alpha~_k before clamping
  Index negativeParticles = 0;    // particles with a negative fraction left for the clamp
  Index iterations = 0;           // lambda updates done (lambda mode)
  Index correctedParticles = 0;   // particles whose first prediction went negative (lambda mode)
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
  std::size_t allocatedBytes() const { return scheme_->allocatedBytes() + partials_.capacity() * sizeof(Partial); }

 private:
  struct Partial {
    Real minAlpha[kMaxPhases];
    Index negative = 0;
  };
  void clampAndNormalize(const ExecutionPolicy& policy, Index phases, std::span<Real> alpha, TransportReport& report);

  std::unique_ptr<TransportScheme> scheme_;
  std::vector<Partial> partials_;
};

}  // namespace mixsph
