#pragma once
// The paper's transport correction (Eq. 20-21, Algorithm 2): every particle carries a factor
// lambda_i in [0, 1]; a pair's fluxes are scaled by lambda_ij = min(lambda_i, lambda_j).
//
//   lambda = 1; predict alpha~ (Eq. 20)
//   repeat up to maxIterations times, while some alpha~ is negative:
//       lambda_i *= min_{k: alpha~_k,i < 0} alpha^n_k,i / (alpha^n_k,i - alpha~_k,i)   (Eq. 21)
//       predict again with the new lambdas
//
// so the final prediction is made with the last lambdas. Only particles whose lambda, or a
// neighbour's, changed can change their prediction; only those are predicted again.

#include <cstdint>
#include <vector>

#include "transport/phase_transport.hpp"

namespace mixsph {

class LambdaCorrection final : public TransportScheme {
 public:
  explicit LambdaCorrection(int maxIterations) : maxIterations_(maxIterations) {}
  void predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
               TransportReport& report) override;

  // The factors of the last call (1 where no correction was needed).
  std::span<const Real> lambda() const { return lambda_; }

 private:
  int maxIterations_;
  std::vector<Real> lambda_;
  std::vector<std::uint8_t> negative_, marked_;
  std::vector<Index> negativeList_, dirtyList_;
};

}  // namespace mixsph
