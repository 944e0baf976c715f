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

// The classes (noFluxClass) to which an updated particle of class c has a pair that may exchange
// something, as bits: every class but its own, or every class where c is 0 or past the bits.
// A particle of class o reads bit classBit(o), which for the classes past the bits is class 0's:
// set for any updated neighbour, so those evaluate the pairs that exchange exactly nothing too.
// Never 0, so that a byte not 0 also says that the particle was updated.
inline unsigned classBit(unsigned c) {
  return c < 8 ? c : 0;
}
inline std::uint8_t exchangesWith(unsigned c) {
  return std::uint8_t(c != 0 && c < 8 ? 0xFFu & ~(1u << c) : 0xFFu);
}

// Adds dt sum_j (lambda_ij - lambda_ij of the previous round) T_ij to particle i's prediction;
// returns whether a fraction is negative. The fluxes T_ij are read from `kept` (Keep) or
// evaluated again (with two phases from the transport's records, as the prediction's). lambda_ij
// changed only where i or j was updated this round: if i was not, the groups of neighbours none
// of which was are skipped, by the bits `exchanges` (exchangesWith of an updated particle's class,
// 0 for the others) OR-ed over the group: a load and an OR a lane, where testing each lane's flag and
// class took a chain of seven (that test alone was some 45 % of the first round's time in
// transport.json's splash).
template <Index KC, bool Keep>
bool correctPrediction(const TransportInputs& in, const CubicSplineKernel& kernel, Index i, const Real* lambda,
                       const Real* before, const std::uint8_t* classes, const std::uint8_t* exchanges,
                       const LambdaCorrection::KeptFlux* kept, Real* pred) {
  const Index K = phaseCount<KC>(in.phases), D = K - 1;
  const Real twoCdV0 = Real(2) * in.diffusion * in.V0, epsH2 = in.epsH2;
  const FluxTerms terms{K, D, in.V0, in.alpha.data(), in.drift.data()};
  const Vec3 xi = in.x[i];
  const Real li = lambda[i], bi = before[i];
  const bool self = exchanges[i] != 0;
  const unsigned own = 1u << classBit(classes[i]);
  Real acc[KC ? KC - 1 : kMaxPhases][kLanes] = {};
  const bool records = KC == 2 && !Keep && !in.points.empty();
  const TwoPhaseFluxes fluxes(in, kernel, i);
  forEachNeighborGroup(*in.neighbors, i, [&](const Index* js, int m, Index first) {
    if (!self) {
      unsigned any = 0;
      for (int t = 0; t < kLanes; ++t) any |= exchanges[js[t]];
      if (!(any & own)) return;
    }
    // lambda_ij - lambda_ij of the previous round, for lane t (0 on the padding).
    auto change = [&](int t) {
      return (t < m ? Real(1) : Real(0)) * (pairMin(li, lambda[js[t]]) - pairMin(bi, before[js[t]]));
    };
    if constexpr (KC == 2 && !Keep) {
      if (records) {
        // pairFlux with x_j and alpha_0,j from the records and the drifts a group at a time
        // (FluxGroup): the same arithmetic.
        const FluxGroup g(in, js);
        fluxes.forEachLane(g, [&](int t, Real T) { acc[0][t] += change(t) * T; });
        return;
      }
    }
    for (int t = 0; t < kLanes; ++t) {
      const Index j = js[t];
      if constexpr (Keep) {
        const std::size_t slot = std::size_t(first) + std::size_t(t);
        for (Index k = 0; k < D; ++k) acc[k][t] += change(t) * Real(kept[slot * D + k]);
      } else {
        const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
        for (Index k = 0; k < D; ++k) acc[k][t] += change(t) * pairFlux(terms, geo, i, j, k);
      }
    }
  });
  return finishPrediction(terms, in.dt, acc, pred);
}

}  // namespace

std::size_t LambdaCorrection::allocatedBytes() const {
  return ownReals_.capacity() * sizeof(Real) + fluxes_.capacity() * sizeof(KeptFlux) + ownFlags_.capacity() +
         (negativeList_.capacity() + dirtyList_.capacity() + blockOffsets_.capacity()) * sizeof(Index);
}

void LambdaCorrection::placeArrays(std::span<Real> spare, Index n) {
  const std::size_t m = n;
  if (spare.size() * sizeof(Real) >= m * (2 * sizeof(Real) + 4)) {
    // The spare storage is written by others between the calls: the flags that are not written
    // at each call are zeroed again.
    ownReals_ = {};
    ownFlags_ = {};
    lambda_ = spare.first(m);
    lambdaBefore_ = spare.subspan(m, m);
    const std::span<std::uint8_t> flags(reinterpret_cast<std::uint8_t*>(spare.data() + 2 * m), 4 * m);
    negative_ = flags.first(m);
    classes_ = flags.subspan(m, m);
    marked_ = flags.subspan(2 * m, m);
    exchanges_ = flags.subspan(3 * m, m);
    std::fill_n(marked_.data(), 2 * m, std::uint8_t(0));  // marked_ and exchanges_, one after the other
    return;
  }
  // The lambdas, negative_ and classes_ are set by predict; the other flags are cleared again after
  // every use, so they need zeroing only when n changes.
  ownReals_.resize(2 * m);
  if (ownFlags_.size() != 4 * m) ownFlags_.assign(4 * m, 0);
  lambda_ = std::span<Real>(ownReals_).first(m);
  lambdaBefore_ = std::span<Real>(ownReals_).subspan(m, m);
  negative_ = std::span<std::uint8_t>(ownFlags_).first(m);
  classes_ = std::span<std::uint8_t>(ownFlags_).subspan(m, m);
  marked_ = std::span<std::uint8_t>(ownFlags_).subspan(2 * m, m);
  exchanges_ = std::span<std::uint8_t>(ownFlags_).subspan(3 * m, m);
}

void LambdaCorrection::predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                               TransportReport& report) {
  const Index K = in.phases;
  const Index n = in.x.size();
  const CubicSplineKernel kernel = *in.kernel;
  const NeighborList& neighbors = *in.neighbors;
  placeArrays(in.spare, n);
  std::fill(lambda_.begin(), lambda_.end(), Real(1));
  std::fill(lambdaBefore_.begin(), lambdaBefore_.end(), Real(1));

  // First prediction, lambda = 1 everywhere, keeping every pair's fluxes or not.
  auto one = [](Index) { return Real(1); };
  if (keepFluxes_) {
    growDiscarding(fluxes_, pairFluxSlots(neighbors) * std::size_t(K - 1), 32);
    dispatchPhaseCount(K, [&](auto KC) {
      forEachParticleBySegment(policy, neighbors, [&](Index i) {
        negative_[i] = predictParticle<KC>(in, kernel, i, one, &alphaNext[std::size_t(i) * K], fluxes_.data());
      });
    });
  } else {
    predictUnscaled(policy, in, alphaNext, negative_);
  }
  // The particles to correct, in increasing order (the same for any thread count): after the
  // first prediction every negative one, after a round those below -tolerance (the header).
  // With `classes`, each particle's noFluxClass goes into classes_ on the way.
  auto collectNegatives = [&](Real tolerance, bool classes) {
    listWhere(
        policy, n,
        [&](Index i) {
          const Real* pred = &alphaNext[std::size_t(i) * K];
          Real lowest = pred[0];
          for (Index k = 1; k < K; ++k) lowest = std::min(lowest, pred[k]);
          return Index(negative_[i] != 0) & Index(lowest < -tolerance);
        },
        [&](Index begin, Index end) {
          if (classes)
            for (Index i = begin; i < end; ++i) classes_[i] = noFluxClass(in, i);
        },
        blockOffsets_, negativeList_);
  };
  collectNegatives(0, maxIterations_ > 0);
  report.correctedParticles = Index(negativeList_.size());

  const Real* lambda = lambda_.data();
  const Real* before = lambdaBefore_.data();
  for (report.iterations = 0; int(report.iterations) < maxIterations_ && !negativeList_.empty(); ++report.iterations) {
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
      exchanges_[i] = exchangesWith(classes_[i]);
    });
    // The particles whose predictions change are the updated ones and their neighbours; they
    // are re-predicted from the pairs whose lambda_ij changed: alpha~_i += dt sum_j
    // (lambda_ij' - lambda_ij) T_ij.
    // A particle that is not re-predicted keeps its sign, which was non-negative: a negative
    // one was updated.
    const std::uint8_t* classes = classes_.data();
    const std::uint8_t* exchanges = exchanges_.data();
    auto repredict = [&](auto KC, Index i) {
      constexpr Index kc = decltype(KC)::value;
      Real* pred = &alphaNext[std::size_t(i) * K];
      if (lambda[i] == Real(0)) {
        // alpha^n exactly: the incremental sum would leave it within round-off of that, perhaps
        // below zero.
        predictEmptied(in, i, pred);
        negative_[i] = 0;
        return;
      }
      if (keepFluxes_)
        negative_[i] = correctPrediction<kc, true>(in, kernel, i, lambda, before, classes, exchanges,
                                                   fluxes_.data() + pairFluxSlot(neighbors, i) * (K - 1), pred);
      else
        negative_[i] = correctPrediction<kc, false>(in, kernel, i, lambda, before, classes, exchanges, nullptr, pred);
    };
    dispatchPhaseCount(K, [&](auto KC) {
      visitSeedsAndNeighbors(policy, neighbors, n, std::span<const Index>(negativeList_.data(), negatives), marked_,
                             dirtyList_, [&](Index i) { repredict(KC, i); });
    });
    // The lambdas of this round become the reference of the next.
    forEachParticle(policy, negatives, [&](Index t) {
      const Index i = negativeList_[t];
      lambdaBefore_[i] = lambda_[i];
      exchanges_[i] = 0;
    });
    collectNegatives(tolerance_, false);
  }
}

}  // namespace mixsph
