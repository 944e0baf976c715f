#include "boundaries/akinci_boundary.hpp"

#include <algorithm>

namespace mixsph {

void AkinciBoundary::prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                             Real spacing) {
  particles_.prepare(policy, grid, kernel, spacing);
}

void AkinciBoundary::findNeighbors(const ExecutionPolicy& policy, const UniformGrid& grid,
                                   const CubicSplineKernel& kernel, std::span<const Vec3> x) {
  neighbors_.build(policy, grid, kernel.supportRadius(), x, particles_.positions(), particles_.cellStart(),
                   /*excludeSelf=*/false);
}

void AkinciBoundary::addDensity(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef,
                                std::span<const Vec3> x, std::span<Real> ratio) const {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  const auto xb = particles_.positions();
  const auto Vb = particles_.volumes();
  forEachParticle(policy, Index(x.size()), [&](Index i) {
    const auto nb = neighbors_[i];
    if (nb.empty()) return;
    Real sum = 0;
    for (Index b : nb) sum += Vb[b] * kernel.W(norm(x[i] - xb[b]));
    ratio[i] += sum;
  });
}

void AkinciBoundary::addForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, const ForceInputs& in,
                               std::span<Vec3> f) const {
  const CubicSplineKernel kernel = kernelRef;
  const auto xb = particles_.positions();
  const auto vb = particles_.velocities();
  const auto Vb = particles_.volumes();
  forEachParticle(policy, Index(in.x.size()), [&](Index i) {
    const auto nb = neighbors_[i];
    if (nb.empty()) return;
    const Vec3 xi = in.x[i], ui = in.u[i];
    Vec3 fi{};
    for (Index b : nb) {
      const Vec3 x_ib = xi - xb[b];
      const Real r2 = squaredNorm(x_ib);
      const Vec3 gradW = kernel.gradW(x_ib, std::sqrt(r2));
      // Pressure mirrored into the wall, per unit volume of i: - 2 V_b p_i grad W_ib.
      const Real pb = std::max(Real(0), in.p[i] + in.rho[i] * dot(in.gravity, xb[b] - xi));
      fi -= gradW * ((in.p[i] + pb) * Vb[b]);
      const Real ux = dot(ui - vb[b], x_ib);
      if (in.wallViscosity > 0 && ux < Real(0)) {
        // Eq. 14 with rho_j = rho_i and m_j = rho_m,i V_b; times rho_i for "per unit volume".
        const Real Pi = -in.wallViscosity / in.rho[i] * ux / (r2 + in.epsH2);
        fi -= gradW * (in.rho[i] * in.rhoM[i] * Vb[b] * Pi);
      }
    }
    f[i] += fi;
  });
}

std::size_t AkinciBoundary::allocatedBytes() const {
  return neighbors_.allocatedBytes() + particles_.size() * (2 * sizeof(Vec3) + sizeof(Real));
}

}  // namespace mixsph
