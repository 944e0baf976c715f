#include "boundaries/akinci_boundary.hpp"

#include <algorithm>
#include <type_traits>

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

void AkinciBoundary::prepare(const ExecutionPolicy& policy, const UniformGrid& grid, const CubicSplineKernel& kernel,
                             Real spacing) {
  particles_.prepare(policy, grid, kernel, spacing);
}

void AkinciBoundary::findNeighbors(const ExecutionPolicy& policy, const UniformGrid& grid,
                                   const CubicSplineKernel& kernel, ConstVec3ArrayView x,
                                   std::span<const Index> fluidCellStart) {
  neighbors_.buildSorted(policy, grid, kernel.supportRadius(), x, fluidCellStart, particles_.positions(),
                         particles_.cellStart(), /*excludeSelf=*/false, particles_.cellsNearWalls());
}

void AkinciBoundary::addDensity(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, ConstVec3ArrayView x,
                                std::span<Real> ratio) const {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  const ConstVec3ArrayView xb = particles_.positions();
  const auto Vb = particles_.volumes();
  forEachParticle(policy, x.size(), [&](Index i) {
    if (neighbors_[i].empty()) return;
    const Vec3 xi = x[i];
    Real sum[kLanes] = {};
    forEachNeighborLane(neighbors_, i, [&](int t, Index b, Real w) {
      const Real dx = xi.x - xb.x[b], dy = xi.y - xb.y[b], dz = xi.z - xb.z[b];
      sum[t] += w * Vb[b] * kernel.W(std::sqrt(dx * dx + dy * dy + dz * dz));
    });
    ratio[i] += laneSum(sum);
  });
}

void AkinciBoundary::addForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, const ForceInputs& in,
                               std::span<Vec3> f) const {
  const CubicSplineKernel kernel = kernelRef;
  const ConstVec3ArrayView xb = particles_.positions();
  const auto vb = particles_.velocities();
  const auto Vb = particles_.volumes();
  const Real etaW = in.wallViscosity;
  auto forces = [&](auto moving) {
    forEachParticle(policy, in.x.size(), [&](Index i) {
      if (neighbors_[i].empty()) return;
      const Vec3 xi = in.x[i], ui = in.u[i];
      const Real pi = in.p[i], rhoi = in.rho[i], rhoMi = in.rhoM[i];
      Real fx[kLanes] = {}, fy[kLanes] = {}, fz[kLanes] = {};
      forEachNeighborLane(neighbors_, i, [&](int t, Index b, Real w) {
        const Vec3 x_ib = xi - xb[b];
        const Real r2 = squaredNorm(x_ib);
        const Real g = kernel.gradFactor(std::sqrt(r2));
        // Pressure mirrored into the wall, with the hydrostatic increment to
        // the wall sample (Adami et al. 2012): p_b = max(0, p_i + rho_i g .
        // (x_b - x_i)). Without it the wall carries none of the hydrostatic
        // gradient and fluid beside it sinks. Per unit volume of i: - V_b (p_i
        // + p_b) grad W_ib.
        const Real pb = std::max(Real(0), pi - rhoi * dot(in.gravity, x_ib));
        Real s = -Vb[b] * (pi + pb);
        // Wall friction: Eq. 14 against the wall velocity, with rho_j = rho_i
        // and m_j = rho_m,i V_b, times rho_i for "per unit volume" (0 when
        // wall_viscosity is 0).
        Vec3 ub = ui;
        if constexpr (moving) ub -= vb[b];
        const Real ux = std::min(dot(ub, x_ib), Real(0));
        s -= rhoi * rhoMi * Vb[b] * (-etaW / rhoi * ux / (r2 + in.epsH2));
        s *= w * g;
        fx[t] += s * x_ib.x;
        fy[t] += s * x_ib.y;
        fz[t] += s * x_ib.z;
      });
      f[i] += laneSum(fx, fy, fz);
    });
  };
  if (vb.empty())
    forces(std::false_type{});
  else
    forces(std::true_type{});
}

std::size_t AkinciBoundary::allocatedBytes() const {
  return neighbors_.allocatedBytes() + particles_.size() * 4 * sizeof(Real) +
         particles_.velocities().size() * sizeof(Vec3) + particles_.cellsNearWalls().size() +
         particles_.cellStart().size() * sizeof(Index);
}

}  // namespace mixsph
