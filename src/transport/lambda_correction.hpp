#pragma once
// The paper's transport correction (Eq. 20-21, Algorithm 2): every particle carries a factor
// lambda_i in [0, 1]; a pair's fluxes are scaled by lambda_ij = min(lambda_i, lambda_j).
//
//   lambda = 1; predict alpha~ (Eq. 20)
//   repeat up to maxIterations times, while some alpha~ is negative:
//       lambda_i *= min_{k: alpha~_k,i < 0} alpha^n_k,i / (alpha^n_k,i - alpha~_k,i)   (Eq. 21)
//       predict again with the new lambdas
//
// so the final prediction is made with the last lambdas.
//
// The first prediction keeps every pair's fluxes (K-1 per pair, in 16 bits), so that a new
// prediction is a sum over the pairs whose lambda_ij changed, of the change in lambda_ij times
// the kept flux, with no kernel evaluated again: alpha~_i += dt sum_j (lambda_ij' - lambda_ij) T_ij.
// Both particles of a pair use the same kept value, so the correction conserves every phase
// exactly; the rounding of the kept fluxes (2^-9 relative) touches only the corrections.

#include <cstdint>
#include <vector>

#include "core/bfloat16.hpp"
#include "transport/phase_transport.hpp"

namespace mixsph {

class LambdaCorrection final : public TransportScheme {
 public:
  // 2 bytes a flux instead of 4 (the correction's largest buffer), with float's range.
  using KeptFlux = BFloat16;

  explicit LambdaCorrection(int maxIterations) : maxIterations_(maxIterations) {}
  void predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
               TransportReport& report) override;

  // The factors of the last call (1 where no correction was needed).
  std::span<const Real> lambda() const { return lambda_; }
  std::size_t allocatedBytes() const;

 private:
  int maxIterations_;
  std::vector<Real> lambda_, lambdaBefore_;
  std::vector<KeptFlux> fluxes_;
  // Per particle: whether a fraction is negative, whether lambda was updated this round, and
  // whether it is listed for re-prediction; the negative and the listed particles.
  std::vector<std::uint8_t> negative_, updated_, marked_;
  std::vector<Index> negativeList_, dirtyList_;
};

}  // namespace mixsph
