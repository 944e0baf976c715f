#include "transport/old_fix.hpp"

#include <algorithm>

namespace mixsph {

void OldFixCorrection::predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                               TransportReport& report) {
  const CubicSplineKernel kernel = *in.kernel;
  const Real dt = in.dt, twoCdV0 = Real(2) * in.diffusion * in.V0, V0 = in.V0, epsH2 = in.epsH2;
  const Real* alpha = in.alpha.data();
  const Vec3* q = in.drift.data();
  dispatchPhaseCount(in.phases, [&](auto KC) {
    const Index K = phaseCount<KC>(in.phases), D = K - 1;
    forEachParticle(policy, in.x.size(), [&](Index i) {
      const Vec3 xi = in.x[i];
      Real acc[KC ? KC : kMaxPhases][kLanes] = {};
      forEachNeighborLane(*in.neighbors, i, [&](int t, Index j, Real w) {
        const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
        Real Tm[KC ? KC : kMaxPhases];
        // The same test from both sides of the pair (T_m,ji = -T_m,ij), so fluxes stay antisymmetric.
        Real drop = 0;  // 1 if some phase fails the test
        Real last = 0;  // the last phase's drift flux: minus the others'
        for (Index k = 0; k < K; ++k) {
          Tm[k] = k < D ? -V0 * dot(q[std::size_t(i) * D + k] + q[j * D + k], geo.gradW) : last;
          last -= Tm[k];
          const Real ai = alpha[std::size_t(i) * K + k], aj = alpha[j * K + k];
          drop = std::max(drop, Real((ai + dt * Tm[k] < Real(0)) | (aj - dt * Tm[k] < Real(0))));
        }
        const Real keep = w * (Real(1) - drop);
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

}  // namespace mixsph
