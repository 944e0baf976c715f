#include "transport/outflow_limiter.hpp"

#include <algorithm>

namespace mixsph {

namespace {

// Eq. 20 unscaled for particle i, written to `out`, and its factor lambda_i from the outflows
// O_k,i of the same pairs' fluxes (the last phase's flux into i is minus the others' sum).
// The outflow is summed as O = (sum_j |T_ij| - sum_j T_ij) / 2: |T| costs a pair one operation
// where max(0, -T) costs three, and with two phases one sum of |T| serves both (T_1 = -T_0).
// Where no flux leaves, |T| and T are the same bits, so O is exactly 0 and an empty phase that
// only receives keeps lambda = 1; otherwise O is off by the round-off of sum_j |T_ij|, as the
// prediction itself is.
template <Index KC>
Real predictWithOutflows(const TransportInputs& in, const CubicSplineKernel& kernel, Index i, Real* out) {
  const Index K = phaseCount<KC>(in.phases), D = K - 1;
  const Real twoCdV0 = Real(2) * in.diffusion * in.V0, epsH2 = in.epsH2;
  const Vec3 xi = in.x[i];
  const FluxTerms terms{K, D, in.V0, in.alpha.data(), in.drift.data()};
  constexpr bool kTwo = KC == 2;
  // Per lane: sum T and sum |T| of phases 0..K-2, and of the last phase's flux (unless K = 2).
  Real acc[KC ? KC : kMaxPhases][kLanes] = {};
  Real mag[KC ? KC : kMaxPhases][kLanes] = {};
  if constexpr (kTwo) {
    if (!in.points.empty()) {
      // The records of the transport's points (forEachTwoPhaseFlux): the same arithmetic.
      forEachTwoPhaseFlux(in, kernel, i, [&](int t, Index, Real T, Real w) {
        acc[0][t] += w * T;
        mag[0][t] += w * std::abs(T);
      });
    }
  }
  if (!kTwo || in.points.empty())
    forEachNeighborLane(*in.neighbors, i, [&](int t, Index j, Real w) {
      const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
      // w is 0 or 1, so w T is exact and w |T| = |w T|.
      Real rest = 0;
      forEachPhase<KC ? KC - 1 : 0>(D, [&](Index k) {
        const Real T = pairFlux(terms, geo, i, j, k);
        acc[k][t] += w * T;
        mag[k][t] += w * std::abs(T);
        rest -= T;
      });
      if constexpr (!kTwo) {
        acc[D][t] += w * rest;
        mag[D][t] += w * std::abs(rest);
      }
    });
  const Real* a = &in.alpha[std::size_t(i) * K];
  Real net[KC ? KC : kMaxPhases], total[KC ? KC : kMaxPhases];
  for (Index k = 0; k < D; ++k) {
    net[k] = laneSum(acc[k]);
    total[k] = laneSum(mag[k]);
  }
  net[D] = kTwo ? -net[0] : laneSum(acc[D]);
  total[D] = kTwo ? total[0] : laneSum(mag[D]);
  // alpha~ = alpha^n + dt sum_j T_ij; the last phase from minus the others' total, as in
  // finishPrediction.
  Real last = 0;
  for (Index k = 0; k < D; ++k) {
    out[k] = a[k] + in.dt * net[k];
    last -= net[k];
  }
  out[D] = a[D] + in.dt * last;
  // A phase that would lose more than it holds sets the factor; drain > a >= 0 keeps the
  // division finite.
  Real lambda = 1;
  for (Index k = 0; k < K; ++k) {
    const Real drain = in.dt * (Real(0.5) * (total[k] - net[k]));
    if (drain > a[k]) lambda = std::min(lambda, std::max(Real(0), a[k]) / drain);
  }
  return lambda;
}

// Particle i's prediction with the pairs' factors lambda_ij = min(lambda_i, lambda_j), `pred`
// holding its unscaled one. A limited particle (lambda_i < 1) is predicted again from alpha^n,
// every pair scaled; otherwise lambda_ij = lambda_j, and only the pairs with a limited
// neighbour add their change dt sum_j (lambda_j - 1) T_ij.
template <Index KC>
void limitPrediction(const TransportInputs& in, const CubicSplineKernel& kernel, Index i, const Real* lambda,
                     const std::uint8_t* classes, Real* pred) {
  const Index K = phaseCount<KC>(in.phases), D = K - 1;
  const Real twoCdV0 = Real(2) * in.diffusion * in.V0, epsH2 = in.epsH2;
  const FluxTerms terms{K, D, in.V0, in.alpha.data(), in.drift.data()};
  const Vec3 xi = in.x[i];
  const Real li = lambda[i];
  // Emptied of its outflows (a phase it does not hold would leave it).
  if (li == Real(0)) {
    predictEmptied(in, i, pred);
    return;
  }
  const bool limited = li < Real(1);
  if (limited)
    for (Index k = 0; k < K; ++k) pred[k] = in.alpha[std::size_t(i) * K + k];
  Real acc[KC ? KC - 1 : kMaxPhases][kLanes] = {};
  const TwoPhaseFluxes fluxes(in, kernel, i);
  // Adds the pairs (i, js[t]) with weights ws[t]: their factors, or their changes.
  auto add = [&](const Index* js, const Real* ws) {
    if constexpr (KC == 2) {
      if (!in.points.empty()) {
        // The records of the transport's points (FluxGroup): the same arithmetic.
        const FluxGroup g(in, js);
        fluxes.forEachLane(g, [&](int t, Real T) { acc[0][t] += ws[t] * T; });
        return;
      }
    }
    for (int t = 0; t < kLanes; ++t) {
      const Index j = js[t];
      const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
      forEachPhase<KC ? KC - 1 : 0>(D, [&](Index k) { acc[k][t] += ws[t] * pairFlux(terms, geo, i, j, k); });
    }
  };
  if (limited) {
    // Every pair, by min(lambda_i, lambda_j); the padding lanes (t >= m) add nothing.
    forEachNeighborGroup(*in.neighbors, i, [&](const Index* js, int m, Index) {
      alignas(32) Real ws[kLanes];
      for (int t = 0; t < kLanes; ++t) ws[t] = (t < m ? Real(1) : Real(0)) * std::min(li, lambda[js[t]]);
      add(js, ws);
    });
  } else {
    // Only the pairs with a limited neighbour change, packed into groups of their own; those
    // of the same class as i exchange nothing (noFluxClass) and are left out.
    const std::uint8_t own = classes[i];
    forEachWeightedNeighborGroup(
        *in.neighbors, i,
        [lambda, classes, own](Index j) {
          return exchangeNothing(own, classes[j]) ? Real(0) : lambda[j] - Real(1);
        },
        add);
  }
  finishPrediction(terms, in.dt, acc, pred);
}

}  // namespace

std::size_t OutflowLimiter::allocatedBytes() const {
  return lambda_.capacity() * sizeof(Real) +
         (limited_.capacity() + dirtyList_.capacity() + blockOffsets_.capacity()) * sizeof(Index) + marked_.capacity() +
         classes_.capacity();
}

void OutflowLimiter::predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                             TransportReport& report) {
  const Index K = in.phases;
  const Index n = in.x.size();
  const CubicSplineKernel kernel = *in.kernel;
  const NeighborList& neighbors = *in.neighbors;
  lambda_.resize(n);
  if (marked_.size() != n) marked_.assign(n, 0);  // cleared after every use

  // First pass: every pair's fluxes, the unscaled prediction and lambda_i.
  Real* lambda = lambda_.data();
  dispatchPhaseCount(K, [&](auto KC) {
    forEachParticle(policy, n, [&](Index i) {
      lambda[i] = predictWithOutflows<KC>(in, kernel, i, &alphaNext[std::size_t(i) * K]);
    });
  });
  // The limited particles, in increasing order (the same for any thread count), and on the way
  // every particle's noFluxClass for the second pass.
  classes_.resize(n);
  listWhere(
      policy, n, [&](Index i) { return Index(lambda[i] < Real(1)); },
      [&](Index begin, Index end) {
        for (Index i = begin; i < end; ++i) classes_[i] = noFluxClass(in, i);
      },
      blockOffsets_, limited_);
  report.correctedParticles = Index(limited_.size());
  report.iterations = limited_.empty() ? 0 : 1;
  if (limited_.empty()) return;

  // Second pass, over the limited particles and their neighbours: the others keep the unscaled
  // prediction, which no factor touches.
  auto limit = [&](auto KC, Index i) {
    limitPrediction<decltype(KC)::value>(in, kernel, i, lambda, classes_.data(), &alphaNext[std::size_t(i) * K]);
  };
  dispatchPhaseCount(K, [&](auto KC) {
    visitSeedsAndNeighbors(policy, neighbors, n, limited_, marked_, dirtyList_, [&](Index i) { limit(KC, i); });
  });
}

}  // namespace mixsph
