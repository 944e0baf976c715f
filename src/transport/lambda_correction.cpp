#include "transport/lambda_correction.hpp"

#include <algorithm>
#include <cmath>

#include "core/storage.hpp"

namespace mixsph {

namespace {

// min(a, b) without a branch, symmetric in a and b to the last bit (lambda_ij = lambda_ji).
inline Real pairMin(Real a, Real b) {
  return Real(0.5) * (a + b - std::abs(a - b));
}

// Adds dt sum_j (lambda_ij - lambda_ij of the previous round) T_ij to particle i's prediction;
// returns whether a fraction is negative.
template <Index KC>
bool correctPrediction(const NeighborList& neighbors, Index i, Index phases, Real dt, const Real* lambda,
                       const Real* before, const LambdaCorrection::KeptFlux* fluxes, Real* pred) {
  constexpr Index kDC = KC ? KC - 1 : kMaxPhases;
  const Index D = phaseCount<KC>(phases) - 1;
  const LambdaCorrection::KeptFlux* kept = fluxes + pairFluxSlot(neighbors, i) * D;
  const Real li = lambda[i], bi = before[i];
  Real acc[kDC][kLanes] = {};
  forEachNeighborLane(neighbors, i, [&](int lane, Index j, Real w, std::size_t slot) {
    const Real change = w * (pairMin(li, lambda[j]) - pairMin(bi, before[j]));
    for (Index k = 0; k < D; ++k) acc[k][lane] += change * Real(kept[slot * D + k]);
  });
  Real rest = 0;
  bool negative = false;
  for (Index k = 0; k < D; ++k) {
    const Real sum = laneSum(acc[k]);
    rest -= sum;
    pred[k] += dt * sum;
    negative |= pred[k] < Real(0);
  }
  pred[D] += dt * rest;
  return negative || pred[D] < Real(0);
}

}  // namespace

std::size_t LambdaCorrection::allocatedBytes() const {
  return (lambda_.capacity() + lambdaBefore_.capacity()) * sizeof(Real) + fluxes_.capacity() * sizeof(KeptFlux) +
         negative_.capacity() + updated_.capacity() + marked_.capacity() +
         (negativeList_.capacity() + dirtyList_.capacity()) * sizeof(Index);
}

void LambdaCorrection::predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                               TransportReport& report) {
  const Index K = in.phases, D = K - 1;
  const Index n = in.x.size();
  const CubicSplineKernel kernel = *in.kernel;
  const NeighborList& neighbors = *in.neighbors;
  lambda_.assign(n, Real(1));
  lambdaBefore_.assign(n, Real(1));
  negative_.resize(n);
  // Both flags are cleared again after every use: they need zeroing only when n changes.
  if (updated_.size() != n) {
    updated_.assign(n, 0);
    marked_.assign(n, 0);
  }
  const std::size_t slots = pairFluxSlots(neighbors) * D;
  growDiscarding(fluxes_, slots, 32);

  // First prediction, lambda = 1 everywhere; every pair's fluxes are kept.
  dispatchPhaseCount(K, [&](auto KC) {
    forEachParticleBySegment(policy, neighbors, [&](Index i) {
      negative_[i] = predictParticle<KC>(
          in, kernel, i, [](Index) { return Real(1); }, &alphaNext[std::size_t(i) * K], fluxes_.data());
    });
  });
  // The negative particles, in increasing order (the same for any thread count).
  auto collectNegatives = [&] {
    negativeList_.clear();
    for (Index i = 0; i < n; ++i)
      if (negative_[i]) negativeList_.push_back(i);
  };
  collectNegatives();
  report.correctedParticles = Index(negativeList_.size());

  const Real* lambda = lambda_.data();
  const Real* before = lambdaBefore_.data();
  const Real dt = in.dt;
  for (report.iterations = 0; int(report.iterations) < maxIterations_ && !negativeList_.empty();
       ++report.iterations) {
    const Index negatives = Index(negativeList_.size());
    // Eq. 21 on the particles that went negative; Delta alpha = alpha~ - alpha^n.
    forEachParticle(policy, negatives, [&](Index t) {
      const Index i = negativeList_[t];
      const Real* a = &in.alpha[std::size_t(i) * K];
      const Real* pred = &alphaNext[std::size_t(i) * K];
      Real factor = Real(1);
      for (Index k = 0; k < K; ++k)
        if (pred[k] < Real(0)) factor = std::min(factor, a[k] / (a[k] - pred[k]));
      lambda_[i] *= factor;
      updated_[i] = 1;
    });
    // The particles whose predictions change are the updated ones and their neighbours; they
    // are re-predicted with the kept fluxes: alpha~_i += dt sum_j (lambda_ij' - lambda_ij) T_ij.
    // A particle that is not re-predicted keeps its sign, which was non-negative: a negative
    // one was updated.
    auto repredict = [&](auto KC, Index i) {
      negative_[i] =
          correctPrediction<decltype(KC)::value>(neighbors, i, K, dt, lambda, before, fluxes_.data(),
                                                 &alphaNext[std::size_t(i) * K]);
    };
    const std::uint8_t* updated = updated_.data();
    if (std::size_t(negatives) * 64 < std::size_t(n)) {
      // Few updated (the usual case outside splashes): they and their neighbours are listed
      // serially, in order, and only they are visited.
      dirtyList_.clear();
      auto mark = [&](Index j) {
        if (!marked_[j]) {
          marked_[j] = 1;
          dirtyList_.push_back(j);
        }
      };
      for (Index i : negativeList_) {
        mark(i);
        for (Index j : neighbors[i]) mark(j);
      }
      dispatchPhaseCount(K, [&](auto KC) {
        forEachParticle(policy, Index(dirtyList_.size()), [&](Index t) { repredict(KC, dirtyList_[t]); });
      });
      for (Index i : dirtyList_) marked_[i] = 0;
    } else {
      // Many: every particle looks at its own neighbours' flags (gather form, in parallel).
      dispatchPhaseCount(K, [&](auto KC) {
        forEachParticle(policy, n, [&](Index i) {
          bool changed = updated[i] != 0;
          if (!changed)
            for (Index j : neighbors[i]) changed |= updated[j] != 0;
          if (changed) repredict(KC, i);
        });
      });
    }
    // The lambdas of this round become the reference of the next.
    forEachParticle(policy, negatives, [&](Index t) {
      const Index i = negativeList_[t];
      lambdaBefore_[i] = lambda_[i];
      updated_[i] = 0;
    });
    collectNegatives();
  }
}

}  // namespace mixsph
