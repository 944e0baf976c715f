#include "transport/phase_transport.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "transport/lambda_correction.hpp"
#include "transport/old_fix.hpp"
#include "transport/outflow_limiter.hpp"

namespace mixsph {

namespace {

// "no fix": the fluxes as they are; the clamp afterwards is the only safeguard.
class NoCorrection final : public TransportScheme {
 public:
  void predict(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
               TransportReport&) override {
    predictUnscaled(policy, in, alphaNext);
  }
};

}  // namespace

std::unique_ptr<TransportScheme> makeTransportScheme(const TransportParams& params) {
  switch (params.correction) {
    case TransportCorrection::Lambda:
      return std::make_unique<LambdaCorrection>(params.maxIterations, params.keepFluxes,
                                                Real(params.negativeTolerance));
    case TransportCorrection::Limiter:
      return std::make_unique<OutflowLimiter>();
    case TransportCorrection::OldFix:
      return std::make_unique<OldFixCorrection>();
    case TransportCorrection::None:
      return std::make_unique<NoCorrection>();
  }
  return nullptr;
}

void predictUnscaled(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Real> alphaNext,
                     std::span<std::uint8_t> negative) {
  const Index K = in.phases;
  const CubicSplineKernel kernel = *in.kernel;
  const bool flag = !negative.empty();
  dispatchPhaseCount(K, [&](auto KC) {
    forEachParticle(policy, in.x.size(), [&](Index i) {
      const bool any = predictParticle<KC>(in, kernel, i, [](Index) { return Real(1); }, &alphaNext[std::size_t(i) * K]);
      if (flag) negative[i] = any;
    });
  });
}

TransportReport PhaseTransport::transport(const ExecutionPolicy& policy, const TransportInputs& in,
                                          std::span<Real> alphaNext) {
  TransportReport report;
  scheme_->predict(policy, in, alphaNext, report);
  clampAndNormalize(policy, in.phases, alphaNext, report);
  return report;
}

void PhaseTransport::carryMomentum(const ExecutionPolicy& policy, const TransportInputs& in, std::span<Vec3> uk,
                                   std::span<const Vec3> u, Real threshold) {
  // u_k,i depends on its neighbours' u_k: the carried velocities are gathered apart, then copied.
  ukNext_.resize(uk.size());
  scheme_->carryMomentum(policy, in, {uk, u, ukNext_, threshold});
  const Index K = in.phases;
  forEachParticle(policy, in.x.size(),
                  [&](Index i) { std::copy_n(&ukNext_[std::size_t(i) * K], K, &uk[std::size_t(i) * K]); });
}

void PhaseTransport::dropBlockedDrift(const ExecutionPolicy& policy, const TransportInputs& in, Real spacing,
                                      std::span<Vec3> uk, std::span<const Vec3> u) {
  const std::span<const Real> lambda = scheme_->fluxScale();
  if (lambda.empty()) return;
  const Index n = in.x.size();
  const CubicSplineKernel kernel = *in.kernel;
  const Real* l = lambda.data();
  const Real perSpacing = in.dt / spacing;
  // Only a particle with lambda_i < 1 or such a neighbour has a pair scaled (mu_i < 1).
  listWhere(
      policy, n, [&](Index i) { return Index(l[i] < Real(1)); }, [](Index, Index) {}, blockOffsets_, scaled_);
  if (scaled_.empty()) return;
  if (marked_.size() != n) marked_.assign(n, 0);  // cleared after every use
  dispatchPhaseCount(in.phases, [&](auto KC) {
    constexpr Index kc = decltype(KC)::value;
    const Index K = phaseCount<kc>(in.phases), D = K - 1;
    const FluxTerms terms{K, D, in.V0, in.alpha.data(), in.drift.data()};
    const Real twoCdV0 = Real(2) * in.diffusion * in.V0, epsH2 = in.epsH2;
    // Reads the drifts (in.drift), writes only particle i's u_k: the same for any thread count.
    visitSeedsAndNeighbors(policy, *in.neighbors, n, scaled_, marked_, dirtyList_, [&](Index i) {
      const Real li = l[i];
      Real mu = 0;
      // lambda_i = 0 holds every pair back: mu = 0. (Its prediction went negative, so it has
      // an outflow: F_ij > 0 for some j, and the sums below would give 0 / F exactly.)
      if (li > Real(0)) {
        const Vec3 xi = in.x[i];
        Real all[kLanes] = {}, passed[kLanes] = {};
        // F_ij over all K phases: the last one's flux is minus the others' sum.
        auto add = [&](int t, Index j, Real w, Real magnitude, Real rest) {
          const Real F = w * (magnitude + std::abs(rest));
          all[t] += F;
          passed[t] += F * std::min(li, l[j]);
        };
        if (kc == 2 && !in.points.empty()) {
          // The records of the transport's points, as the prediction reads them.
          forEachTwoPhaseFlux(
              in, kernel, i, [&](int t, Index j, Real T, Real w) { add(t, j, w, Real(0) + std::abs(T), Real(0) - T); });
        } else {
          forEachNeighborLane(*in.neighbors, i, [&](int t, Index j, Real w) {
            const FluxGeometry geo = fluxGeometry(kernel, twoCdV0, epsH2, xi - in.x[j]);
            Real magnitude = 0, rest = 0;
            forEachPhase<kc ? kc - 1 : 0>(D, [&](Index k) {
              const Real T = pairFlux(terms, geo, i, j, k);
              magnitude += std::abs(T);
              rest -= T;
            });
            add(t, j, w, magnitude, rest);
          });
        }
        const Real total = laneSum(all);
        if (!(total > Real(0))) return;
        mu = std::min(Real(1), laneSum(passed) / total);
        if (mu == Real(1)) return;
      }
      Vec3* v = &uk[std::size_t(i) * K];
      Real fastest = 0;
      for (Index k = 0; k < K; ++k) fastest = std::max(fastest, norm(v[k] - u[i]));
      const Real keep = std::pow(mu, fastest * perSpacing);
      for (Index k = 0; k < K; ++k) v[k] = u[i] + (v[k] - u[i]) * keep;
    });
  });
}

void PhaseTransport::clampAndNormalize(const ExecutionPolicy& policy, Index phases, std::span<Real> alpha,
                                       TransportReport& report) {
  const Index K = phases;
  const Index n = Index(alpha.size() / K);
  const bool clampAboveOne = scheme_->clampsAboveOne();
  // Min and counts do not depend on the order of combination, so neither on the threads.
  partials_.resize(blockCount(n));
  auto& partials = partials_;
  forEachBlock(policy, n, [&](Index begin, Index end, Index b) {
    Partial part;
    std::fill_n(part.minAlpha, K, std::numeric_limits<Real>::max());
    for (Index i = begin; i < end; ++i) {
      Real* a = &alpha[std::size_t(i) * K];
      Real sum = 0;
      bool negative = false;
      for (Index k = 0; k < K; ++k) {
        part.minAlpha[k] = std::min(part.minAlpha[k], a[k]);
        negative |= a[k] < Real(0);
        a[k] = std::max(a[k], Real(0));
        if (clampAboveOne) a[k] = std::min(a[k], Real(1));
        sum += a[k];
      }
      part.negative += negative ? 1 : 0;
      const Real inv = Real(1) / sum;
      for (Index k = 0; k < K; ++k) a[k] *= inv;
    }
    partials[b] = part;
  });
  std::fill_n(report.minPredicted, K, std::numeric_limits<Real>::max());
  report.negativeParticles = 0;
  for (const Partial& part : partials) {
    for (Index k = 0; k < K; ++k) report.minPredicted[k] = std::min(report.minPredicted[k], part.minAlpha[k]);
    report.negativeParticles += part.negative;
  }
}

}  // namespace mixsph
