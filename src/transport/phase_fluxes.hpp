#pragma once
// SPEC section 3, Eq. 17-19: the phase fluxes between two particles. With the rest volume V0
// (not V_j) both fluxes are antisymmetric: the volume of phase k that leaves i enters j.
//
//   T_m,ij = - V0 (alpha_k,i u_mk,i + alpha_k,j u_mk,j) . grad W_ij            (drift)
//   T_d,ij = + 2 C_d V0 (alpha_k,i - alpha_k,j) (x_ij . grad W_ij) / (x_ij . x_ij + eps h^2)
//
// x_ij . grad W_ij <= 0, so T_d moves phase k from the richer particle to the poorer one
// (diffusion smooths); a drift pointing from i to j moves phase k from i to j.

#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "kernels/cubic_spline.hpp"
#include "neighbors/neighbor_lanes.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/phase_table.hpp"

namespace mixsph {

struct TransportInputs {
  Index phases = 2;  // K
  Real dt = 0, V0 = 0;
  Real diffusion = 0;  // C_d
  Real epsH2 = 0;      // eps h^2
  const CubicSplineKernel* kernel = nullptr;
  const NeighborList* neighbors = nullptr;
  ConstVec3ArrayView x;         // positions the fluxes are evaluated at
  std::span<const Real> alpha;  // alpha^n, K per particle
  std::span<const Vec3> drift;  // alpha_k u_mk of phases 0..K-2, K-1 per particle
  // Optional, with two phases: x_i and alpha_0,i together (kRecordReals per particle,
  // writeFluxPoints), which the pair loops read with one 16-byte load per neighbour
  // (forEachNeighborRecord) where they read the four from three columns and alpha one by one.
  std::span<const Real> points;
  // Optional: storage that nothing else reads or writes from the transport's start to its end
  // (DFSPH's predicted velocities, which only a part's solves use), which a correction may keep its
  // per-particle arrays in (LambdaCorrection: 12 bytes of 16) where it would hold its own; others
  // write over it between calls.
  std::span<Real> spare;
};

// The records of TransportInputs::points from x and alpha (two phases).
inline void writeFluxPoints(const ExecutionPolicy& policy, ConstVec3ArrayView x, std::span<const Real> alpha,
                            std::span<Real> points) {
  writeRecords(policy, x, points, [&](Index i) { return alpha[std::size_t(i) * 2]; });
}

// What a pair's fluxes share across phases: grad W_ij and the diffusion factor
// 2 C_d V0 (x_ij . grad W_ij) / (x_ij . x_ij + eps h^2). Zero beyond the support radius, so
// pairs that separated since the list was built contribute nothing.
struct FluxGeometry {
  Vec3 gradW;
  Real diffusion;
};
inline FluxGeometry fluxGeometry(const CubicSplineKernel& kernel, Real twoCdV0, Real epsH2, const Vec3& x_ij) {
  const Real r2 = squaredNorm(x_ij);
  const Real g = kernel.gradFactor(std::sqrt(r2));
  return {x_ij * g, twoCdV0 * (r2 * g) / (r2 + epsH2)};  // x_ij . grad W = r^2 g
}

// fn(k) for k = 0 .. count-1, N the count if known at compile time, else 0. Known, the calls
// are written out in a row: GCC leaves even a loop over two phases rolled inside a loop over
// neighbours, which then is not vectorised (predictParticle's, for K = 3).
template <class Fn, Index... k>
inline void forEachPhaseOf(std::integer_sequence<Index, k...>, Fn& fn) {
  (fn(k), ...);
}
template <Index N, class Fn>
inline void forEachPhase(Index count, Fn&& fn) {
  if constexpr (N > 0)
    forEachPhaseOf(std::make_integer_sequence<Index, N>{}, fn);
  else
    for (Index k = 0; k < count; ++k) fn(k);
}

// The fluxes of the last phase are minus the sum of the others' (sum_k alpha_k u_mk = 0 and
// sum_k alpha_k = 1 make them so), which keeps sum_k alpha~_k = sum_k alpha_k to round-off.

// What the fluxes read: K phases (D = K-1 with drifts), V0, alpha^n (K per particle) and the
// drifts alpha_k u_mk (D per particle).
struct FluxTerms {
  Index K, D;
  Real V0;
  const Real* alpha;
  const Vec3* q;
};

// The flux of phase k (< K-1) from pair (i, j), T_m,ij + T_d,ij, with geo the pair's geometry.
// Exactly antisymmetric: the pair (j, i) gives its negative to the last bit, since every term
// changes sign exactly (the sums q_i + q_j and geo.diffusion are symmetric). The neighbour's
// offsets are in 32-bit arithmetic (j K < 2^32 for any scene that fits in memory), as vector
// gathers take them.
// The same from the phase's drifts q and fractions a of the two particles; driftFluxOf is its
// T_m alone, from grad W_ij.
inline Real driftFluxOf(Real V0, const Vec3& gradW, const Vec3& qi, const Vec3& qj) {
  return -V0 * dot(qi + qj, gradW);
}
inline Real pairFluxOf(Real V0, const FluxGeometry& geo, const Vec3& qi, const Vec3& qj, Real ai, Real aj) {
  const Real Tm = driftFluxOf(V0, geo.gradW, qi, qj);
  const Real Td = geo.diffusion * (ai - aj);
  return Tm + Td;
}
inline Real pairFlux(const FluxTerms& c, const FluxGeometry& geo, Index i, Index j, Index k) {
  return pairFluxOf(c.V0, geo, c.q[std::size_t(i) * c.D + k], c.q[j * c.D + k], c.alpha[std::size_t(i) * c.K + k],
                    c.alpha[j * c.K + k]);
}

// What the fluxes read of a group of kLanes neighbours js, two phases: x_j and alpha_0,j from
// the records of TransportInputs::points, the drifts q_j, gathered with one 16-byte load per
// neighbour and value (gatherRecords, gatherVec3) where the lanes read seven values one by one.
struct FluxGroup {
  alignas(32) Real x[kLanes], y[kLanes], z[kLanes], a[kLanes], qx[kLanes], qy[kLanes], qz[kLanes];
  FluxGroup(const TransportInputs& in, const Index* js) {
    gatherRecords(in.points.data(), js, x, y, z, a);
    gatherVec3(in.drift, js, qx, qy, qz);
  }
  Vec3 offset(const Vec3& xi, int t) const { return Vec3(xi.x - x[t], xi.y - y[t], xi.z - z[t]); }  // x_ij
  Vec3 q(int t) const { return Vec3(qx[t], qy[t], qz[t]); }
};

// What the flux of phase 0 of a pair (i, j) from the records needs of particle i: its position,
// drift and alpha_0,i, and the pair geometry's constants. of(g, t) is pairFlux's T_ij of phase 0
// for the neighbour in lane t of g, the same arithmetic (with two phases, the pair's fluxes).
struct TwoPhaseFluxes {
  const CubicSplineKernel& kernel;
  Real V0, twoCdV0, epsH2;
  Vec3 xi, qi;
  Real ai;
  TwoPhaseFluxes(const TransportInputs& in, const CubicSplineKernel& k, Index i)
      : kernel(k),
        V0(in.V0),
        twoCdV0(Real(2) * in.diffusion * in.V0),
        epsH2(in.epsH2),
        xi(in.x[i]),
        qi(in.drift[std::size_t(i) * (in.phases - 1)]),
        ai(in.alpha[std::size_t(i) * in.phases]) {}
  Real of(const FluxGroup& g, int t) const {
    return pairFluxOf(V0, fluxGeometry(kernel, twoCdV0, epsH2, g.offset(xi, t)), qi, g.q(t), ai, g.a[t]);
  }
  // T_m alone: of(g, t) without diffusion, but for the sign of a zero (T_d is then 0 times a
  // finite value, +0 or -0). No caller keeps that sign: their sums start at +0 and only add, so
  // a zero term leaves them as they are, and the limiter takes |T| and 0 - T.
  Real driftOf(const FluxGroup& g, int t) const { return driftFluxOf(V0, kernel.gradW(g.offset(xi, t)), qi, g.q(t)); }
  // fn(t, T_ij) for the kLanes lanes of g. Without diffusion T_d's division is left out; the test
  // is made once a group, so that each lane loop stays vectorised.
  template <class Fn>
  void forEachLane(const FluxGroup& g, Fn&& fn) const {
    if (twoCdV0 == Real(0))
      for (int t = 0; t < kLanes; ++t) fn(t, driftOf(g, t));
    else
      for (int t = 0; t < kLanes; ++t) fn(t, of(g, t));
  }
};

// fn(t, j, T_ij, w) for every lane of every group of i's neighbours, two phases, from the
// records (FluxGroup), w as forEachNeighborLane's. The lambda correction's rounds read their
// groups so too (FluxGroup, TwoPhaseFluxes::forEachLane): at first as slow as the lanes' reads (1.78
// against 1.65 ms per step over transport.json's first 0.6 s); since gatherVec3 tests a group at
// once, faster (transport 4.61 and 4.73 against 4.89 ms per step in the splash, in turn).
template <class Fn>
inline void forEachTwoPhaseFlux(const TransportInputs& in, const CubicSplineKernel& kernel, Index i, Fn&& fn) {
  const TwoPhaseFluxes fluxes(in, kernel, i);
  forEachNeighborGroup(*in.neighbors, i, [&](const Index* js, int m, Index) {
    const FluxGroup g(in, js);
    fluxes.forEachLane(g, [&](int t, Real T) { fn(t, js[t], T, t < m ? Real(1) : Real(0)); });
  });
}

// alpha~ of a particle from its per-lane flux sums: phases 0..K-2 from theirs, the last from
// minus their total. Returns whether any is negative.
template <std::size_t Phases>
inline bool finishPrediction(const FluxTerms& c, Real dt, const Real (&acc)[Phases][kLanes], Real* out) {
  bool negative = false;
  Real rest = 0;
  for (Index k = 0; k < c.D; ++k) {
    const Real sum = laneSum(acc[k]);
    rest -= sum;
    out[k] += dt * sum;
    negative |= out[k] < Real(0);
  }
  out[c.D] += dt * rest;
  return negative || out[c.D] < Real(0);
}

// A class for which two particles of the same nonzero class exchange exactly nothing, so that
// a round need not evaluate their pair: pairFlux is -V0 (q_i + q_j) . grad W_ij +
// diffusion (alpha_i - alpha_j), which is exactly 0 where every drift q of both is exactly 0 and,
// with diffusion, both are pure in the same phase. 1 for a particle without drift when there is
// no diffusion; k + 2 for one pure in phase k (alpha_k exactly 1, the rest 0) without drift;
// 0 otherwise. Pure particles have a drift of exactly 0 in the dynamic model (u = u_k there).
// Without a branch (a pass of its own with a branch per test took 0.17 ms a step in
// transport.json's splash): the corrections compute it in the pass that lists their particles.
inline std::uint8_t noFluxClass(const TransportInputs& in, Index i) {
  const Index K = in.phases, D = K - 1;
  unsigned still = 1;
  for (Index k = 0; k < D; ++k) {
    const Vec3 q = in.drift[std::size_t(i) * D + k];
    still &= unsigned(q.x == Real(0)) & unsigned(q.y == Real(0)) & unsigned(q.z == Real(0));
  }
  if (in.diffusion == Real(0)) return std::uint8_t(still);
  unsigned ones = 0, zeros = 0, phase = 0;
  for (Index k = 0; k < K; ++k) {
    const Real a = in.alpha[std::size_t(i) * K + k];
    ones += unsigned(a == Real(1));
    zeros += unsigned(a == Real(0));
    phase += unsigned(a == Real(1)) * unsigned(k);
  }
  const unsigned pure = still & unsigned(ones == 1) & unsigned(zeros + 1 == K);
  return std::uint8_t(pure * (phase + 2));
}
// Whether particles of classes a and b (noFluxClass) are known to exchange nothing.
inline bool exchangeNothing(unsigned a, unsigned b) {
  return a != 0 && a == b;
}
// The prediction of a particle whose factor lambda_i is 0: every pair of it is scaled by
// min(0, lambda_j) = 0, so it exchanges nothing and keeps alpha^n, with no pass over its pairs.
// Written as alpha^n + 0, the sum of those zeros, which turns a fraction of -0 (the clamp keeps
// -0) into +0. Its fractions are not negative.
inline void predictEmptied(const TransportInputs& in, Index i, Real* out) {
  const Index K = in.phases;
  for (Index k = 0; k < K; ++k) out[k] = in.alpha[std::size_t(i) * K + k] + Real(0);
}

// Eq. 20 for one particle: alpha~_k,i = alpha^n_k,i + dt sum_j w_ij (T_m,ij + T_d,ij), with the
// pair weight w_ij = weight(j) (lambda_ij; 1 without correction). Writes the K predictions to
// `out` and returns whether any is negative. KC is the phase count if known at compile time,
// else 0 (dispatchPhaseCount). If `pairFluxes` is given, the K-1 fluxes T_ij of every pair are
// stored there (for the lambda correction), particle i's at pairFluxSlot(i) on: its list's
// storage position. The padding lanes of the last group write up to kLanes - 1 slots further,
// into the next list's slots (rewritten when that particle's turn comes) or the free entries
// after the segment: the loop goes by segment (forEachParticleBySegment) and needs no branch.
// Calls visit(i), in parallel, for every particle whose prediction a change at the `seeds`
// (increasing indices) can alter: the seeds and their neighbours. Few seeds (the usual case
// outside splashes): those are listed serially, in order, and only they are visited, `marked`
// (n entries, all 0, and left so) and `list` serving as scratch. Many: every particle, and
// visit must then add nothing where no neighbour changed.
template <class Visit>
void visitSeedsAndNeighbors(const ExecutionPolicy& policy, const NeighborList& neighbors, Index n,
                            std::span<const Index> seeds, std::span<std::uint8_t> marked, std::vector<Index>& list,
                            Visit&& visit) {
  if (seeds.size() * 64 >= std::size_t(n)) {
    forEachParticle(policy, n, visit);
    return;
  }
  list.clear();
  auto mark = [&](Index j) {
    if (!marked[j]) {
      marked[j] = 1;
      list.push_back(j);
    }
  };
  for (Index i : seeds) {
    mark(i);
    for (Index j : neighbors[i]) mark(j);
  }
  forEachParticle(policy, Index(list.size()), [&](Index t) { visit(list[t]); });
  for (Index i : list) marked[i] = 0;
}

inline std::size_t pairFluxSlot(const NeighborList& list, Index i) {
  return std::size_t(list.first(i));
}
inline std::size_t pairFluxSlots(const NeighborList& list) {
  return std::size_t(list.storageUsed()) + std::size_t(kLanes);
}

template <Index KC, class Weight, class Flux = Real>
inline bool predictParticle(const TransportInputs& in, const CubicSplineKernel& kernel, Index i, Weight&& weight,
                            Real* out, Flux* pairFluxes = nullptr) {
  const Index K = phaseCount<KC>(in.phases), D = K - 1;
  const Real twoCdV0 = Real(2) * in.diffusion * in.V0, epsH2 = in.epsH2;
  const Vec3 xi = in.x[i];
  const FluxTerms terms{K, D, in.V0, in.alpha.data(), in.drift.data()};
  Flux* kept = pairFluxes ? pairFluxes + pairFluxSlot(*in.neighbors, i) * D : nullptr;
  Real acc[KC ? KC : kMaxPhases][kLanes] = {};
  if constexpr (KC == 2 && std::is_same_v<Flux, Real>) {
    if (!in.points.empty()) {
      // pairFlux with the neighbour's x_j and alpha_0,j from its record: the same arithmetic.
      forEachTwoPhaseFlux(in, kernel, i, [&](int t, Index j, Real T, Real w) { acc[0][t] += w * weight(j) * T; });
      for (Index k = 0; k < K; ++k) out[k] = in.alpha[std::size_t(i) * K + k];
      return finishPrediction(terms, in.dt, acc, out);
    }
  }
  forEachNeighborLane(*in.neighbors, i, [&](int t, Index j, Real w, std::size_t slot) {
    const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
    const Real wij = w * weight(j);
    for (Index k = 0; k < D; ++k) {
      const Real T = pairFlux(terms, geo, i, j, k);
      acc[k][t] += wij * T;
      if constexpr (!std::is_same_v<Flux, Real>) kept[slot * D + k] = Flux(T);
    }
  });
  for (Index k = 0; k < K; ++k) out[k] = in.alpha[std::size_t(i) * K + k];
  return finishPrediction(terms, in.dt, acc, out);
}

}  // namespace mixsph
