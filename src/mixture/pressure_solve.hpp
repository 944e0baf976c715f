#pragma once
// The pair loops of the incompressible pressure solves (model.pressure = "dfsph"): the
// divergence-free and constant-density solves of Bender & Koschier (2015, 2017), on the
// mixture. MixtureSolver::solveDivergence and solveDensity (mixture/incompressible_step.cpp)
// iterate them; the notation is theirs:
//
//   r_i      density ratio rho_i / rho_m,i (Eq. 11 divided by the mixture's rest density), walls
//            included;
//   div_i    its rate, Dr_i/Dt = V0 sum_j (v_i - v_j) . grad W_ij + sum_b V_b (v_i - v_b) . grad W_ib;
//   f_i(p)   the pressure force per unit volume of Eq. 13, - sum_j V_j (p_i + p_j) grad W_ij, and
//            the walls' share (BoundaryModel::addForces);
//   b_i      the inverse density by which f accelerates the mixture: phase k moves by f / rho_k
//            (Eq. 15), so the mixture velocity u = sum_k alpha_k u_k by f sum_k alpha_k / rho_k
//            (the dynamic model), or by f / rho_i (the equilibrium model, one fluid).
//
// A pressure p_i alone changes div_i by -dt p_i A_i, with the diagonal
//   A_i = b_i (V0 sum_j grad W_ij + G_i) . (sum_j V_j grad W_ij + 2 G_i) + (V0 V_i) sum_j b_j |grad W_ij|^2,
// G_i = sum_b V_b grad W_ib (a wall pushes with twice the particle's own pressure, as a mirrored
// wall does; the extrapolated wall of the default pushes with about 1.3 to 1.5 times it and
// couples its neighbours in, so near walls the diagonal is too large, which only slows the
// convergence there). Relaxed Jacobi divides each particle's residual by it (Ihmsen et al. 2014).

#include <span>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/neighbor_lanes.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

// b_i of the header from the fractions, where it is read (no field of its own):
// sum_k alpha_k / rho_k with the dynamic model, 1 / rho_i with the equilibrium one.
struct InverseDensity {
  std::span<const Real> alpha, rhoK, rho;
  Index K;
  bool dynamic;
  Real operator()(Index i) const {
    if (!dynamic) return Real(1) / rho[i];
    Real sum = 0;
    for (Index k = 0; k < K; ++k) sum += alpha[std::size_t(i) * K + k] / rhoK[k];
    return sum;
  }
};

// The solves' points: x_i and V_i = V0 rho_m,i / rho_i of every particle, four Reals together
// (kSolvePointReals), written once per part after the density (writeSolvePoints). Neither
// changes during the solves, and the pair loops read a neighbour's four with one 16-byte load
// (gatherRecords) where they read them one by one from four fields before: transport.json's
// whole run under DFSPH took 0.91 of the time, its first 0.2 s 0.87 (docs/performance.md).
inline constexpr Index kSolvePointReals = kRecordReals;
void writeSolvePoints(const ExecutionPolicy& policy, Real V0, ConstVec3ArrayView x, std::span<const Real> rho,
                      std::span<const Real> rhoM, std::span<Real> points);

// The velocities the solves predict, v_i, as records of kVelocityRecordReals Reals per particle:
// v_i in the first three, and a fourth that the density solve keeps its Chebyshev iterate in
// (relaxedJacobi). A neighbour's v_j is then one 16-byte load at a 16-byte stride, which never
// straddles a cache line; from a Vec3 field (12 bytes) 3 in 16 of those loads did, and the last
// vector needed a test per group. With the divergence's loop reading x_j alone of the points, it
// took 1.16 ms against 1.48 to 1.51 (BM_SolveDivergence, 65.6K particles, 2 threads), the same
// bits. The fourth value costs no memory: the iterate had a field of its own.
inline constexpr Index kVelocityRecordReals = kRecordReals;
inline Vec3 velocityRecord(std::span<const Real> v, Index i) {
  const Real* r = &v[std::size_t(i) * kVelocityRecordReals];
  return {r[0], r[1], r[2]};
}
inline void setVelocityRecord(std::span<Real> v, Index i, const Vec3& value) {
  Real* r = &v[std::size_t(i) * kVelocityRecordReals];
  r[0] = value.x;
  r[1] = value.y;
  r[2] = value.z;
}

// A_i of the header, with G_i `wallGrad`. With a pressure q (not empty), the fluid's share of
// f_i(q) into f as well, from the same pairs: the divergence solve's first force, of its warm
// start, costs no pass of its own.
void computeSolveDiagonal(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, Real V0,
                          const NeighborList& neighbors, std::span<const Real> points, std::span<const Real> b,
                          std::span<const Vec3> wallGrad, std::span<Real> diagonal, std::span<const Real> q = {},
                          std::span<Vec3> f = {});

// The fluid's share of f_i(p) (Eq. 13 without the walls). With p2 (not empty) the fluid's share of
// f_i(p2) into f2 as well (velocity records, whose fourth values it leaves), from the same pairs
// and each summed as alone: the divergence solve's last force and the density solve's first, of
// its warm start (the positions do not change between the two solves).
void computePressureForce(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, const NeighborList& neighbors,
                          std::span<const Real> points, std::span<const Real> p, std::span<Vec3> f,
                          std::span<const Real> p2 = {}, std::span<Real> f2 = {});

// div_i of the velocities v (velocity records), fluid and walls: the walls' share is v_i . G_i - c_i with
// c_i = sum_b V_b v_b . grad W_ib (BoundaryModel::velocityGradients; empty where no wall moves).
void computeVelocityDivergence(const ExecutionPolicy& policy, const CubicSplineKernel& kernel, Real V0,
                               const NeighborList& neighbors, std::span<const Real> points, std::span<const Real> v,
                               std::span<const Vec3> wallGrad, std::span<const Real> wallFlux, std::span<Real> div);

}  // namespace mixsph
