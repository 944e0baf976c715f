#include "mixture/density_pressure.hpp"

namespace mixsph {

void computeDensityRatio(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                         const NeighborList& neighbors, std::span<const Vec3> x, std::span<Real> ratio) {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  forEachParticle(policy, Index(x.size()), [&](Index i) {
    const Vec3 xi = x[i];
    Real sum = kernel.W0();
    for (Index j : neighbors[i]) sum += kernel.W(norm(xi - x[j]));
    ratio[i] = V0 * sum;
  });
}

void computePressure(const ExecutionPolicy& policy, Real kappa, Real V0, std::span<const Real> rhoM,
                     std::span<Real> rho, std::span<Real> p, std::span<Real> V) {
  forEachParticle(policy, Index(rho.size()), [&](Index i) {
    const Real ratio = rho[i];
    const Real r2 = ratio * ratio, r4 = r2 * r2;
    const Real tait = kappa * rhoM[i] * (r4 * r2 * ratio - Real(1));
    p[i] = tait > Real(0) ? tait : Real(0);
    rho[i] = ratio * rhoM[i];
    V[i] = V0 / ratio;
  });
}

}  // namespace mixsph
