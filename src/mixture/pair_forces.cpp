#include "mixture/pair_forces.hpp"

#include <algorithm>

namespace mixsph {

void computePairForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, const PairForceParams& c,
                       const NeighborList& neighbors, std::span<const Vec3> x, std::span<const Vec3> u,
                       std::span<const Real> rho, std::span<const Real> p, std::span<const Real> V,
                       std::span<const Real> rhoM, std::span<Vec3> f) {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  const Real twoEta = Real(2) * c.eta;
  forEachParticle(policy, Index(x.size()), [&](Index i) {
    const Vec3 xi = x[i], ui = u[i];
    const Real pi = p[i], rhoi = rho[i];
    Vec3 fp{}, fv{};
    for (Index j : neighbors[i]) {
      const Vec3 x_ij = xi - x[j];
      const Real r2 = squaredNorm(x_ij);
      const Vec3 gradW = kernel.gradW(x_ij, std::sqrt(r2));
      fp -= gradW * (V[j] * (pi + p[j]));
      // Pi_ij > 0 for approaching particles, 0 for receding ones; m_j = rho_m,j V0.
      const Real ux = std::min(dot(ui - u[j], x_ij), Real(0));
      const Real Pi = -twoEta / (rhoi + rho[j]) * ux / (r2 + c.epsH2);
      fv -= gradW * (rhoM[j] * c.V0 * Pi);
    }
    // F^p / V_i needs no V_i; F^v / V_i = rho_i sum_j m_j Pi_ij grad W_ij (m_i / V_i = rho_i).
    f[i] = fp + fv * rhoi;
  });
}

}  // namespace mixsph
