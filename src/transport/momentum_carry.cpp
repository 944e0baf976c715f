#include "transport/momentum_carry.hpp"

namespace mixsph {

void carryScaledMomentum(const ExecutionPolicy& policy, const TransportInputs& in, std::span<const Real> lambda,
                         const PhaseVelocityCarry& v) {
  const CubicSplineKernel kernel = *in.kernel;
  dispatchPhaseCount(in.phases, [&](auto KC) {
    constexpr Index kc = decltype(KC)::value;
    const Index K = phaseCount<kc>(in.phases), D = K - 1;
    const FluxTerms terms{K, D, in.V0, in.alpha.data(), in.drift.data()};
    // The last phase's flux is minus the others' sum, as in the prediction. (The lambda
    // correction forms min(lambda_i, lambda_j) without a branch, a bit off here and there: the
    // carry is consistent with its own fluxes, which is what keeps the momentum.) The pair
    // factor is chosen outside the loops, which it would keep from being vectorised.
    auto carryAll = [&](auto&& factor) {
      auto fluxes = [&](Index i, Index j, const FluxGeometry& geo, auto&& add) {
        const Real w = factor(i, j);
        Real rest = 0;
        forEachPhase<kc ? kc - 1 : 0>(D, [&](Index k) {
          const Real F = w * pairFlux(terms, geo, i, j, k);
          add(k, F);
          rest -= F;
        });
        add(D, rest);
      };
      forEachParticle(policy, in.x.size(), [&](Index i) { carryParticle<kc>(in, kernel, v, i, fluxes); });
    };
    if (lambda.empty())
      carryAll([](Index, Index) { return Real(1); });
    else
      carryAll([l = lambda.data()](Index i, Index j) { return std::min(l[i], l[j]); });
  });
}

}  // namespace mixsph
