#include "mixture/pressure_solve.hpp"

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

void computeSolveDiagonal(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                          const NeighborList& neighbors, ConstVec3ArrayView x, std::span<const Real> rho,
                          std::span<const Real> rhoM, std::span<const Real> b, std::span<const Vec3> wallGrad,
                          std::span<Real> diagonal) {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  forEachParticle(policy, x.size(), [&](Index i) {
    const Vec3 xi = x[i];
    Real sx[kLanes] = {}, sy[kLanes] = {}, sz[kLanes] = {};  // V0 sum_j grad W_ij
    Real px[kLanes] = {}, py[kLanes] = {}, pz[kLanes] = {};  // sum_j V_j grad W_ij
    Real sq[kLanes] = {};                                    // sum_j b_j |grad W_ij|^2
    forEachNeighborLane(neighbors, i, [&](int t, Index j, Real w) {
      const Vec3 x_ij = xi - x[j];
      const Real r2 = squaredNorm(x_ij);
      const Real g = w * kernel.gradFactor(std::sqrt(r2));
      const Real Vj = V0 * rhoM[j] / rho[j];
      sx[t] += g * x_ij.x;
      sy[t] += g * x_ij.y;
      sz[t] += g * x_ij.z;
      px[t] += Vj * g * x_ij.x;
      py[t] += Vj * g * x_ij.y;
      pz[t] += Vj * g * x_ij.z;
      sq[t] += b[j] * g * g * r2;
    });
    const Vec3 G = wallGrad[i];
    const Vec3 S = laneSum(sx, sy, sz) * V0 + G;
    const Vec3 P = laneSum(px, py, pz) + G * Real(2);
    const Real Vi = V0 * rhoM[i] / rho[i];
    diagonal[i] = b[i] * dot(S, P) + V0 * Vi * laneSum(sq);
  });
}

void computePressureForce(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                          const NeighborList& neighbors, ConstVec3ArrayView x, std::span<const Real> rho,
                          std::span<const Real> rhoM, std::span<const Real> p, std::span<Vec3> f) {
  const CubicSplineKernel kernel = kernelRef;
  forEachParticle(policy, x.size(), [&](Index i) {
    const Vec3 xi = x[i];
    const Real pi = p[i];
    Real fx[kLanes] = {}, fy[kLanes] = {}, fz[kLanes] = {};
    forEachNeighborLane(neighbors, i, [&](int t, Index j, Real w) {
      const Vec3 x_ij = xi - x[j];
      const Real g = kernel.gradFactor(std::sqrt(squaredNorm(x_ij)));
      const Real s = -w * g * (V0 * rhoM[j] / rho[j]) * (pi + p[j]);
      fx[t] += s * x_ij.x;
      fy[t] += s * x_ij.y;
      fz[t] += s * x_ij.z;
    });
    f[i] = laneSum(fx, fy, fz);
  });
}

void computeVelocityDivergence(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                               const NeighborList& neighbors, ConstVec3ArrayView x, std::span<const Vec3> v,
                               std::span<const Vec3> wallGrad, std::span<const Real> wallFlux, std::span<Real> div) {
  const CubicSplineKernel kernel = kernelRef;
  forEachParticle(policy, x.size(), [&](Index i) {
    const Vec3 xi = x[i], vi = v[i];
    Real sum[kLanes] = {};
    forEachNeighborLane(neighbors, i, [&](int t, Index j, Real w) {
      const Vec3 x_ij = xi - x[j];
      const Real g = kernel.gradFactor(std::sqrt(squaredNorm(x_ij)));
      sum[t] += w * g * dot(vi - v[j], x_ij);
    });
    div[i] = V0 * laneSum(sum) + dot(vi, wallGrad[i]) - (wallFlux.empty() ? Real(0) : wallFlux[i]);
  });
}

}  // namespace mixsph
