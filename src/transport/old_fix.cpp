#include "transport/old_fix.hpp"

namespace mixsph {

void OldFixCorrection::predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                               TransportReport& report) {
  const Real dt = in.dt;
  dispatchPhaseCount(in.phases, [&](auto KC) {
  const Index K = phaseCount<KC>(in.phases);
  forEachParticle(policy, Index(in.x.size()), [&](Index i) {
    const Real* ai = &in.alpha[std::size_t(i) * K];
    Real acc[KC ? KC : kMaxPhases] = {};
    forEachPairFlux<KC>(in, i, [&](Index j, const Real* Tm, const Real* Td) {
      const Real* aj = &in.alpha[std::size_t(j) * K];
      // The same test from both sides of the pair (T_m,ji = -T_m,ij), so fluxes stay antisymmetric.
      bool drop = false;
      for (Index k = 0; k < K; ++k) drop |= ai[k] + dt * Tm[k] < Real(0) || aj[k] - dt * Tm[k] < Real(0);
      const Real keep = drop ? Real(0) : Real(1);
      for (Index k = 0; k < K; ++k) acc[k] += keep * Tm[k] + Td[k];
    });
    Real* out = &alphaNext[std::size_t(i) * K];
    for (Index k = 0; k < K; ++k) out[k] = ai[k] + dt * acc[k];
  });
  });
  report.correctedParticles = 0;
}

}  // namespace mixsph
