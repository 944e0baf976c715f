#include "mixture/pressure_solve.hpp"

#include <type_traits>

#include "neighbors/neighbor_lanes.hpp"

namespace mixsph {

namespace {

// Particle i's point: x_i and V_i.
struct SolvePoint {
  Vec3 x;
  Real V;
};
inline SolvePoint solvePoint(std::span<const Real> points, Index i) {
  const Real* r = &points[std::size_t(i) * kSolvePointReals];
  return {{r[0], r[1], r[2]}, r[3]};
}

// fn(t, j, x_ij, V_j, w) for every lane of every group of i's neighbours, their points read a
// group at a time.
template <class Fn>
inline void forEachNeighborPoint(const NeighborList& neighbors, std::span<const Real> points, Index i, const Vec3& xi,
                                 Fn&& fn) {
  forEachNeighborRecord(
      neighbors, points, i, xi, [](const Index*) {}, fn);
}

}  // namespace

void writeSolvePoints(const ExecutionPolicy& policy, Real V0, ConstVec3ArrayView x, std::span<const Real> rho,
                      std::span<const Real> rhoM, std::span<Real> points) {
  writeRecords(policy, x, points, [&](Index i) { return V0 * rhoM[i] / rho[i]; });
}

void computeSolveDiagonal(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                          const NeighborList& neighbors, std::span<const Real> points, std::span<const Real> b,
                          std::span<const Vec3> wallGrad, std::span<Real> diagonal, std::span<const Real> q,
                          std::span<Vec3> f) {
  const CubicSplineKernel kernel = kernelRef;  // a local copy stays in registers
  auto with = [&](auto force) {
    constexpr bool F = decltype(force)::value;
    forEachParticle(policy, Index(points.size() / kSolvePointReals), [&](Index i) {
      const SolvePoint pi = solvePoint(points, i);
      Real sx[kLanes] = {}, sy[kLanes] = {}, sz[kLanes] = {};  // V0 sum_j grad W_ij
      Real px[kLanes] = {}, py[kLanes] = {}, pz[kLanes] = {};  // sum_j V_j grad W_ij
      Real sq[kLanes] = {};                                    // sum_j b_j |grad W_ij|^2
      Real fx[kLanes] = {}, fy[kLanes] = {}, fz[kLanes] = {};  // f_i(q), as computePressureForce sums it
      const Real qi = F ? q[i] : Real(0);
      forEachNeighborPoint(neighbors, points, i, pi.x, [&](int t, Index j, const Vec3& x_ij, Real Vj, Real w) {
        const Real r2 = squaredNorm(x_ij);
        const Real g0 = kernel.gradFactor(std::sqrt(r2));
        const Real g = w * g0;
        sx[t] += g * x_ij.x;
        sy[t] += g * x_ij.y;
        sz[t] += g * x_ij.z;
        px[t] += Vj * g * x_ij.x;
        py[t] += Vj * g * x_ij.y;
        pz[t] += Vj * g * x_ij.z;
        sq[t] += b[j] * g * g * r2;
        if constexpr (F) {
          const Real s = -w * g0 * Vj * (qi + q[j]);
          fx[t] += s * x_ij.x;
          fy[t] += s * x_ij.y;
          fz[t] += s * x_ij.z;
        }
      });
      const Vec3 G = wallGrad[i];
      const Vec3 S = laneSum(sx, sy, sz) * V0 + G;
      const Vec3 P = laneSum(px, py, pz) + G * Real(2);
      diagonal[i] = b[i] * dot(S, P) + V0 * pi.V * laneSum(sq);
      if constexpr (F) f[i] = laneSum(fx, fy, fz);
    });
  };
  q.empty() ? with(std::false_type{}) : with(std::true_type{});
}

void computePressureForce(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef,
                          const NeighborList& neighbors, std::span<const Real> points, std::span<const Real> p,
                          std::span<Vec3> f, std::span<const Real> p2, std::span<Real> f2) {
  const CubicSplineKernel kernel = kernelRef;
  auto with = [&](auto two) {
    constexpr bool T2 = decltype(two)::value;
    forEachParticle(policy, Index(points.size() / kSolvePointReals), [&](Index i) {
      const Vec3 xi = solvePoint(points, i).x;
      const Real pi = p[i], qi = T2 ? p2[i] : Real(0);
      Real fx[kLanes] = {}, fy[kLanes] = {}, fz[kLanes] = {};
      Real gx[kLanes] = {}, gy[kLanes] = {}, gz[kLanes] = {};
      forEachNeighborPoint(neighbors, points, i, xi, [&](int t, Index j, const Vec3& x_ij, Real Vj, Real w) {
        const Real g = kernel.gradFactor(std::sqrt(squaredNorm(x_ij)));
        const Real s = -w * g * Vj * (pi + p[j]);
        fx[t] += s * x_ij.x;
        fy[t] += s * x_ij.y;
        fz[t] += s * x_ij.z;
        if constexpr (T2) {
          const Real s2 = -w * g * Vj * (qi + p2[j]);
          gx[t] += s2 * x_ij.x;
          gy[t] += s2 * x_ij.y;
          gz[t] += s2 * x_ij.z;
        }
      });
      f[i] = laneSum(fx, fy, fz);
      if constexpr (T2) setVelocityRecord(f2, i, laneSum(gx, gy, gz));
    });
  };
  p2.empty() ? with(std::false_type{}) : with(std::true_type{});
}

void computeVelocityDivergence(const ExecutionPolicy& policy, const CubicSplineKernel& kernelRef, Real V0,
                               const NeighborList& neighbors, std::span<const Real> points, std::span<const Real> v,
                               std::span<const Vec3> wallGrad, std::span<const Real> wallFlux, std::span<Real> div) {
  const CubicSplineKernel kernel = kernelRef;
  forEachParticle(policy, Index(points.size() / kSolvePointReals), [&](Index i) {
    const Vec3 xi = solvePoint(points, i).x, vi = velocityRecord(v, i);
    Real sum[kLanes] = {};
    forEachNeighborGroup(neighbors, i, [&](const Index* js, int m, Index) {
      // The group's x_j and v_j (V_j is not read).
      alignas(32) Real xj[kLanes], yj[kLanes], zj[kLanes], vx[kLanes], vy[kLanes], vz[kLanes];
      gatherRecords(points.data(), js, xj, yj, zj);
      gatherRecords(v.data(), js, vx, vy, vz);
      for (int t = 0; t < kLanes; ++t) {
        const Vec3 x_ij(xi.x - xj[t], xi.y - yj[t], xi.z - zj[t]);
        const Real g = kernel.gradFactor(std::sqrt(squaredNorm(x_ij)));
        sum[t] += (t < m ? Real(1) : Real(0)) * g * dot(vi - Vec3(vx[t], vy[t], vz[t]), x_ij);
      }
    });
    div[i] = V0 * laneSum(sum) + dot(vi, wallGrad[i]) - (wallFlux.empty() ? Real(0) : wallFlux[i]);
  });
}

}  // namespace mixsph
