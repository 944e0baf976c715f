#pragma once
// The paper's transport correction (Eq. 20-21, Algorithm 2): every particle carries a factor
// lambda_i in [0, 1]; a pair's fluxes are scaled by lambda_ij = min(lambda_i, lambda_j).
//
//   lambda = 1; predict alpha~ (Eq. 20)
//   repeat up to maxIterations times, while some alpha~ is negative (after the first round:
//   below -tolerance):
//       lambda_i *= min_{k: alpha~_k,i < 0} alpha^n_k,i / (alpha^n_k,i - alpha~_k,i)   (Eq. 21)
//       predict again with the new lambdas
//
// so the final prediction is made with the last lambdas. A particle whose lambda is 0 exchanges
// nothing: its prediction is alpha^n exactly (summed, it came out within round-off of it, often
// below zero). After a round, a prediction within the tolerance (1e-9 by default) of zero goes to the
// clamp: in transport.json's splash (0.5 s) a round leaves 757 particles below zero, the lowest
// at -8e-12, the round-off of its sums, and another round over them and their neighbours would
// cost a pass over most pairs to chase it. The first prediction's negatives are corrected however
// small: they are real (traces of a phase drifting out of a nearly pure particle), and leaving
// those within 1e-9 to the clamp raised transport.json's volume error from 1.9e-8 to 1.3e-7.
//
// A new prediction is the last one plus a sum over the pairs whose lambda_ij changed:
// alpha~_i += dt sum_j (lambda_ij' - lambda_ij) T_ij, over the groups of neighbours in which
// one was updated, leaving out the pairs whose flux is exactly 0 by their particles' classes
// (noFluxClass: no drift on either side and, with diffusion, both pure in the same phase; from
// transport.json's start to 300 steps past 0.5 s, 31 % of the groups the rounds evaluated; the
// sums are the same bits). The fluxes T_ij of that sum are either
//   - evaluated again (the default): no memory, and a first prediction as cheap as one
//     without correction; but in a splash, where a third of the particles go negative, each
//     round costs about another prediction; or
//   - kept from the first prediction (keepFluxes): K-1 per pair in 16 bits, 2 B per pair and
//     phase (some 60 B per particle), read back with no kernel evaluated; their rounding
//     (2^-9 relative) touches only the corrections, but leaves some particles slightly
//     negative, whose clamping shows in the volumes.
// Either way both particles of a pair use the same value with opposite signs (a kept flux
// rounds symmetrically; pairFlux is exactly antisymmetric), so the correction conserves every
// phase exactly.

#include <cstdint>
#include <vector>

#include "core/bfloat16.hpp"
#include "transport/phase_transport.hpp"

namespace mixsph {

class LambdaCorrection final : public TransportScheme {
 public:
  // 2 bytes a flux instead of 4 (the correction's largest buffer), with float's range.
  using KeptFlux = BFloat16;

  explicit LambdaCorrection(int maxIterations, bool keepFluxes = false,
                            Real tolerance = Real(TransportParams{}.negativeTolerance))
      : maxIterations_(maxIterations), keepFluxes_(keepFluxes), tolerance_(tolerance) {}
  void predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
               TransportReport& report) override;

  // The factors of the last call (1 where no correction was needed).
  std::span<const Real> lambda() const { return lambda_; }
  std::span<const Real> fluxScale() const override { return lambda_; }
  std::size_t allocatedBytes() const override;

 private:
  int maxIterations_;
  bool keepFluxes_;
  Real tolerance_;
  // The per-particle arrays: in the transport's spare storage where it has room for them
  // (TransportInputs::spare), else in ownReals_ and ownFlags_. Per particle: lambda and lambda of
  // the round before; whether a fraction is negative, its class of pairs that exchange nothing
  // (noFluxClass), whether it is listed for re-prediction, and the classes it may exchange
  // something with if its lambda was updated this round (one bit each, never all 0), else 0.
  void placeArrays(std::span<Real> spare, Index n);
  std::span<Real> lambda_, lambdaBefore_;
  std::span<std::uint8_t> negative_, classes_, marked_, exchanges_;
  std::vector<Real> ownReals_;
  std::vector<std::uint8_t> ownFlags_;
  std::vector<KeptFlux> fluxes_;
  // The negative and the listed particles, and where each block's negative ones begin in the list.
  std::vector<Index> negativeList_, dirtyList_, blockOffsets_;
};

}  // namespace mixsph
