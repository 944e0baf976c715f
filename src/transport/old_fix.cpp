#include "transport/old_fix.hpp"

#include <algorithm>

namespace mixsph {

namespace {

// The drift fluxes T_m,ij of every phase of the pair (i, j) (the last phase's minus the
// others'), and whether the pair drops them: 1 if some phase fails the test, else 0. The same
// test from both sides of the pair (T_m,ji = -T_m,ij), so fluxes stay antisymmetric.
template <Index KC>
inline Real oldFixDrift(const FluxTerms& c, Real dt, const FluxGeometry& geo, Index i, Index j, Real* Tm) {
  const Index K = phaseCount<KC>(c.K), D = K - 1;
  Real drop = 0;
  Real last = 0;  // the last phase's drift flux: minus the others'
  for (Index k = 0; k < K; ++k) {
    Tm[k] = k < D ? -c.V0 * dot(c.q[std::size_t(i) * D + k] + c.q[j * D + k], geo.gradW) : last;
    last -= Tm[k];
    const Real ai = c.alpha[std::size_t(i) * K + k], aj = c.alpha[j * K + k];
    drop = std::max(drop, Real((ai + dt * Tm[k] < Real(0)) | (aj - dt * Tm[k] < Real(0))));
  }
  return drop;
}

}  // namespace

void OldFixCorrection::predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                               TransportReport& report) {
  const CubicSplineKernel kernel = *in.kernel;
  const Real dt = in.dt, twoCdV0 = Real(2) * in.diffusion * in.V0, epsH2 = in.epsH2;
  const Real* alpha = in.alpha.data();
  dispatchPhaseCount(in.phases, [&](auto KC) {
    constexpr Index kc = decltype(KC)::value;
    const Index K = phaseCount<kc>(in.phases), D = K - 1;
    const FluxTerms terms{K, D, in.V0, alpha, in.drift.data()};
    forEachParticle(policy, in.x.size(), [&](Index i) {
      const Vec3 xi = in.x[i];
      Real acc[KC ? KC : kMaxPhases][kLanes] = {};
      forEachNeighborLane(*in.neighbors, i, [&](int t, Index j, Real w) {
        const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
        Real Tm[KC ? KC : kMaxPhases];
        const Real keep = w * (Real(1) - oldFixDrift<kc>(terms, dt, geo, i, j, Tm));
        for (Index k = 0; k < K; ++k) {
          const Real Td = geo.diffusion * (alpha[std::size_t(i) * K + k] - alpha[j * K + k]);
          acc[k][t] += keep * Tm[k] + w * Td;
        }
      });
      Real* out = &alphaNext[std::size_t(i) * K];
      for (Index k = 0; k < K; ++k) out[k] = alpha[std::size_t(i) * K + k] + dt * laneSum(acc[k]);
    });
  });
  report.correctedParticles = 0;
}

void OldFixCorrection::carryMomentum(const ExecutionPolicy& policy, const TransportInputs& in,
                                     const PhaseVelocityCarry& v) const {
  const CubicSplineKernel kernel = *in.kernel;
  const Real* alpha = in.alpha.data();
  dispatchPhaseCount(in.phases, [&](auto KC) {
    constexpr Index kc = decltype(KC)::value;
    const Index K = phaseCount<kc>(in.phases), D = K - 1;
    const FluxTerms terms{K, D, in.V0, alpha, in.drift.data()};
    // The fluxes of predict(): every phase's diffusion from its own fractions, the drift kept
    // or dropped for the whole pair.
    auto fluxes = [&](Index i, Index j, const FluxGeometry& geo, auto&& add) {
      Real Tm[KC ? KC : kMaxPhases];
      const Real keep = Real(1) - oldFixDrift<kc>(terms, in.dt, geo, i, j, Tm);
      for (Index k = 0; k < K; ++k)
        add(k, keep * Tm[k] + geo.diffusion * (alpha[std::size_t(i) * K + k] - alpha[j * K + k]));
    };
    forEachParticle(policy, in.x.size(), [&](Index i) { carryParticle<kc>(in, kernel, v, i, fluxes); });
  });
}

}  // namespace mixsph
