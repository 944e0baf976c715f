#include "transport/lambda_correction.hpp"

#include <algorithm>

namespace mixsph {

void LambdaCorrection::predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                               TransportReport& report) {
  const Index K = in.phases;
  const Index n = in.x.size();
  const CubicSplineKernel kernel = *in.kernel;
  lambda_.assign(n, Real(1));
  negative_.resize(n);
  marked_.assign(n, 0);

  // First prediction, lambda = 1 everywhere.
  dispatchPhaseCount(K, [&](auto KC) {
    forEachParticle(policy, n, [&](Index i) {
      negative_[i] = predictParticle<KC>(in, kernel, i, [](Index) { return Real(1); },
                                         &alphaNext[std::size_t(i) * K]);
    });
  });
  negativeList_.clear();
  for (Index i = 0; i < n; ++i)
    if (negative_[i]) negativeList_.push_back(i);
  report.correctedParticles = Index(negativeList_.size());

  const Real* lambda = lambda_.data();
  for (report.iterations = 0; int(report.iterations) < maxIterations_ && !negativeList_.empty();
       ++report.iterations) {
    // Eq. 21 on the particles that went negative.
    forEachParticle(policy, Index(negativeList_.size()), [&](Index t) {
      const Index i = negativeList_[t];
      const Real* a = &in.alpha[std::size_t(i) * K];
      const Real* pred = &alphaNext[std::size_t(i) * K];
      Real factor = Real(1);
      for (Index k = 0; k < K; ++k)
        if (pred[k] < Real(0)) factor = std::min(factor, a[k] / (a[k] - pred[k]));
      lambda_[i] *= factor;
    });
    // Their predictions and their neighbours' depend on the changed lambdas. Marking is serial
    // (a scatter), in increasing particle order, so the list is the same for any thread count.
    dirtyList_.clear();
    auto mark = [&](Index j) {
      if (!marked_[j]) {
        marked_[j] = 1;
        dirtyList_.push_back(j);
      }
    };
    for (Index i : negativeList_) {
      mark(i);
      for (Index j : (*in.neighbors)[i]) mark(j);
    }
    dispatchPhaseCount(K, [&](auto KC) {
      forEachParticle(policy, Index(dirtyList_.size()), [&](Index t) {
        const Index i = dirtyList_[t];
        const Real li = lambda[i];
        negative_[i] = predictParticle<KC>(
            in, kernel, i, [&](Index j) { return std::min(li, lambda[j]); }, &alphaNext[std::size_t(i) * K]);
      });
    });
    // Only re-predicted particles can have changed sign.
    negativeList_.clear();
    for (Index i : dirtyList_) {
      marked_[i] = 0;
      if (negative_[i]) negativeList_.push_back(i);
    }
  }
}

}  // namespace mixsph
