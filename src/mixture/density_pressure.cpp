#include "mixture/density_pressure.hpp"

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

void computeDensityRatio(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                         const NeighborList& neighbors, ConstVec3ArrayView x, std::span<Real> ratio,
                         std::span<const Real> records) {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  forEachParticle(policy, x.size(), [&](Index i) {
    const Vec3 xi = x[i];
    Real sum[kLanes] = {};
    auto add = [&](int t, Real dx, Real dy, Real dz, Real w) {
      sum[t] += w * kernel.W(std::sqrt(dx * dx + dy * dy + dz * dz));
    };
    if (!records.empty())
      forEachNeighborRecord(
          neighbors, records, i, xi, [](const Index*) {},
          [&](int t, Index, const Vec3& x_ij, Real, Real w) { add(t, x_ij.x, x_ij.y, x_ij.z, w); });
    else
      forEachNeighborLane(neighbors, i,
                          [&](int t, Index j, Real w) { add(t, xi.x - x.x[j], xi.y - x.y[j], xi.z - x.z[j], w); });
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
