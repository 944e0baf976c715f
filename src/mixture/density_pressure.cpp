#include "mixture/density_pressure.hpp"

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

void computeDensityRatio(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                         const NeighborList& neighbors, ConstVec3ArrayView x, std::span<Real> ratio) {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  forEachParticle(policy, x.size(), [&](Index i) {
    const Vec3 xi = x[i];
    Real sum[kLanes] = {};
    forEachNeighborLane(neighbors, i, [&](int t, Index j, Real w) {
      const Real dx = xi.x - x.x[j], dy = xi.y - x.y[j], dz = xi.z - x.z[j];
      sum[t] += w * kernel.W(std::sqrt(dx * dx + dy * dy + dz * dz));
    });
    ratio[i] = V0 * (kernel.W0() + laneSum(sum));
  });
}

void computePressure(const ExecutionPolicy& policy, Real kappa, std::span<const Real> rhoM, std::span<Real> rho,
                     std::span<Real> p) {
  forEachParticle(policy, Index(rho.size()), [&](Index i) {
    const Real ratio = rho[i];
    const Real r2 = ratio * ratio, r4 = r2 * r2;
    const Real tait = kappa * rhoM[i] * (r4 * r2 * ratio - Real(1));
    p[i] = tait > Real(0) ? tait : Real(0);
    rho[i] = ratio * rhoM[i];
  });
}

}  // namespace mixsph
