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
         negative_.capacity() + updated_.capacity();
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
  updated_.assign(n, 0);
  const std::size_t slots = pairFluxSlots(neighbors) * D;
  growDiscarding(fluxes_, slots, 32);

  // First prediction, lambda = 1 everywhere; every pair's fluxes are kept.
  dispatchPhaseCount(K, [&](auto KC) {
    forEachParticleBySegment(policy, neighbors, [&](Index i) {
      negative_[i] = predictParticle<KC>(
          in, kernel, i, [](Index) { return Real(1); }, &alphaNext[std::size_t(i) * K], fluxes_.data());
    });
  });
  auto negatives = [&] { return Index(std::count(negative_.begin(), negative_.end(), std::uint8_t(1))); };
  Index negativeCount = negatives();
  report.correctedParticles = negativeCount;

  const Real* lambda = lambda_.data();
  const Real* before = lambdaBefore_.data();
  const Real dt = in.dt;
  for (report.iterations = 0; int(report.iterations) < maxIterations_ && negativeCount > 0; ++report.iterations) {
    // Eq. 21 on the particles that went negative; Delta alpha = alpha~ - alpha^n.
    forEachParticle(policy, n, [&](Index i) {
      if (!negative_[i]) return;
      const Real* a = &in.alpha[std::size_t(i) * K];
      const Real* pred = &alphaNext[std::size_t(i) * K];
      Real factor = Real(1);
      for (Index k = 0; k < K; ++k)
        if (pred[k] < Real(0)) factor = std::min(factor, a[k] / (a[k] - pred[k]));
      lambda_[i] *= factor;
      updated_[i] = 1;
    });
    // The particles whose predictions change are the updated ones and their neighbours: each
    // particle looks at its own neighbours' flags (gather form, in parallel), and re-predicts
    // with the kept fluxes if one was updated: alpha~_i += dt sum_j (lambda_ij' - lambda_ij) T_ij.
    // A particle that is not re-predicted keeps its sign, which was non-negative: a negative
    // one was updated.
    const std::uint8_t* updated = updated_.data();
    dispatchPhaseCount(K, [&](auto KC) {
      forEachParticle(policy, n, [&](Index i) {
        bool changed = updated[i] != 0;
        if (!changed)
          for (Index j : neighbors[i]) changed |= updated[j] != 0;
        if (changed)
          negative_[i] = correctPrediction<KC>(neighbors, i, K, dt, lambda, before, fluxes_.data(),
                                               &alphaNext[std::size_t(i) * K]);
      });
    });
    // The lambdas of this round become the reference of the next.
    forEachParticle(policy, n, [&](Index i) {
      if (!updated_[i]) return;
      lambdaBefore_[i] = lambda_[i];
      updated_[i] = 0;
    });
    negativeCount = negatives();
  }
}

}  // namespace mixsph
