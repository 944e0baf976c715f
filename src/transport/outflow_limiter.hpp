#pragma once
// A one-pass transport correction that cannot go negative, for any K and any C_d: each
// particle scales its outflows down to the volume it holds (in the manner of flux-corrected
// transport's limiters, Zalesak 1979), with the pairs' factor of Algorithm 2,
// lambda_ij = min(lambda_i, lambda_j).
//
//   O_k,i    = sum_j max(0, -T_k,ij)           outflow of phase k from i (T = T_m + T_d into i)
//   lambda_i = min_{k: O_k,i > 0} min(1, alpha^n_k,i / (dt O_k,i))       (1 without outflow)
//   alpha^{n+1}_k,i = alpha^n_k,i + dt sum_j lambda_ij T_k,ij
//
// Every outflow of i is scaled by lambda_ij <= lambda_i and inflows only add, so
// alpha^{n+1}_k,i >= alpha^n_k,i - lambda_i dt O_k,i >= 0: no fraction goes negative (to
// round-off), so the clamp removes nothing and every phase is conserved as the fluxes are
// (each pair's scaled fluxes stay exactly antisymmetric). The last phase's flux is minus the
// others' sum, so sum_k alpha_k is kept too. Eq. 21 sizes lambda_i by the net change, which
// the neighbours' new factors then alter (a scaled inflow may no longer cover an outflow), so
// it needs further rounds and two may not suffice; the outflow bound holds whatever the
// neighbours' factors, so one pass does. It limits wherever a particle could lose more than
// it holds, whatever flows in: more particles than Eq. 21 corrects.
//
// Cost: the first pass is the unscaled prediction, with the outflows summed beside the fluxes.
// Only particles whose neighbourhood (they or a neighbour) has lambda < 1 are predicted again:
// a limited particle from alpha^n with every pair scaled (no cancellation near the zero it may
// be drained to); one with lambda_i = 1 from its first prediction plus the change
// dt sum_j (lambda_j - 1) T_ij of the groups of neighbours holding a limited one.

#include <cstdint>
#include <vector>

#include "transport/phase_transport.hpp"

namespace mixsph {

class OutflowLimiter final : public TransportScheme {
 public:
  void predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
               TransportReport& report) override;
  std::span<const Real> fluxScale() const override { return lambda_; }
  std::size_t allocatedBytes() const override;

  // The factors lambda_i in [0, 1] of the last call (1 where no outflow had to be limited).
  std::span<const Real> lambda() const { return lambda_; }

 private:
  std::vector<Real> lambda_;
  // The limited particles, in increasing order; the particles predicted again; where each
  // block's limited particles begin in limited_ (listWhere); and whether a particle is listed
  // among those predicted again (cleared after every use).
  std::vector<Index> limited_, dirtyList_, blockOffsets_;
  std::vector<std::uint8_t> marked_;
  std::vector<std::uint8_t> classes_;  // noFluxClass of each particle, in the second pass
};

}  // namespace mixsph
