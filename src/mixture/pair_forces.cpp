#include "mixture/pair_forces.hpp"

#include <algorithm>

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

namespace {

template <bool Pressure>
void pairForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, const PairForceParams& c,
                const NeighborList& neighbors, ConstVec3ArrayView x, std::span<const Vec3> u, std::span<const Real> rho,
                std::span<const Real> p, std::span<const Real> rhoM, std::span<Vec3> f, std::span<const Real> points) {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  const Real twoEta = Real(2) * c.eta;
  forEachParticle(policy, x.size(), [&](Index i) {
    const Vec3 xi = x[i], ui = u[i];
    const Real pi = Pressure ? p[i] : Real(0), rhoi = rho[i];
    Real fpx[kLanes] = {}, fpy[kLanes] = {}, fpz[kLanes] = {};
    Real fvx[kLanes] = {}, fvy[kLanes] = {}, fvz[kLanes] = {};
    if (!points.empty()) {
      // x_j and V_j from the records and u_j a group at a time (gatherRecords, gatherVec3),
      // where the lanes read x_j, u_j, rho_j, p_j and rho_m,j one by one: the same arithmetic
      // (the record's V_j is m_j / rho_j, rounded as below).
      alignas(32) Real ux[kLanes], uy[kLanes], uz[kLanes];
      forEachNeighborRecord(
          neighbors, points, i, xi, [&](const Index* js) { gatherVec3(u, js, ux, uy, uz); },
          [&](int t, Index j, const Vec3& x_ij, Real Vj, Real w) {
            const Real r2 = squaredNorm(x_ij);
            const Real g = kernel.gradFactor(std::sqrt(r2));
            if constexpr (Pressure) {
              const Real sp = -w * g * Vj * (pi + p[j]);
              fpx[t] += sp * x_ij.x;
              fpy[t] += sp * x_ij.y;
              fpz[t] += sp * x_ij.z;
            }
            // Eq. 14 as below (written out in both loops: shared through a small functor it left
            // WCSPH's loop below unvectorised, its forces 2.4 times as long).
            const Real un = std::min(dot(ui - Vec3(ux[t], uy[t], uz[t]), x_ij), Real(0));
            const Real Pi = -twoEta / (rhoi + rho[j]) * un / (r2 + c.epsH2);
            const Real sv = -w * g * (rhoM[j] * c.V0) * Pi;
            fvx[t] += sv * x_ij.x;
            fvy[t] += sv * x_ij.y;
            fvz[t] += sv * x_ij.z;
          });
    } else {
      forEachNeighborLane(neighbors, i, [&](int t, Index j, Real w) {
        const Vec3 x_ij = xi - x[j];
        const Real r2 = squaredNorm(x_ij);
        const Real g = kernel.gradFactor(std::sqrt(r2));  // grad W = x_ij g
        const Real mj = rhoM[j] * c.V0;
        if constexpr (Pressure) {
          // Eq. 13: - V_j (p_i + p_j) grad W_ij, with V_j = m_j / rho_j, m_j = rho_m,j V0.
          const Real sp = -w * g * (mj / rho[j]) * (pi + p[j]);
          fpx[t] += sp * x_ij.x;
          fpy[t] += sp * x_ij.y;
          fpz[t] += sp * x_ij.z;
        }
        // Eq. 14: Pi_ij > 0 for approaching particles, 0 for receding ones; m_j = rho_m,j V0.
        const Real ux = std::min(dot(ui - u[j], x_ij), Real(0));
        const Real Pi = -twoEta / (rhoi + rho[j]) * ux / (r2 + c.epsH2);
        const Real sv = -w * g * mj * Pi;
        fvx[t] += sv * x_ij.x;
        fvy[t] += sv * x_ij.y;
        fvz[t] += sv * x_ij.z;
      });
    }
    // F^p / V_i needs no V_i; F^v / V_i = rho_i sum_j m_j Pi_ij grad W_ij (m_i / V_i = rho_i).
    if constexpr (Pressure)
      f[i] = laneSum(fpx, fpy, fpz) + laneSum(fvx, fvy, fvz) * rhoi;
    else
      f[i] = laneSum(fvx, fvy, fvz) * rhoi;
  });
}

}  // namespace

void computePairForces(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const PairForceParams& c,
                       const NeighborList& neighbors, ConstVec3ArrayView x, std::span<const Vec3> u,
                       std::span<const Real> rho, std::span<const Real> p, std::span<const Real> rhoM,
                       std::span<Vec3> f, std::span<const Real> points) {
  if (p.empty())
    pairForces<false>(policy, kernel, c, neighbors, x, u, rho, p, rhoM, f, points);
  else
    pairForces<true>(policy, kernel, c, neighbors, x, u, rho, p, rhoM, f, points);
}

}  // namespace mixsph
