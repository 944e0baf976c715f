// Phase transport (SPEC section 3): antisymmetric fluxes, the sign of drift and diffusion,
// and the three ways of handling fractions that would go negative.

#include <gtest/gtest.h>

#include <random>

#include "neighbors/cell_sort.hpp"
#include "test_support.hpp"
#include "transport/lambda_correction.hpp"
#include "transport/old_fix.hpp"
#include "transport/phase_transport.hpp"

using namespace mixsph;

namespace {

// A jittered lattice of n^3 particles at spacing s with given fractions and drift fluxes.
struct Block {
  double s = 0.01;
  CubicSplineKernel kernel{Real(0.02)};
  Vec3Columns x;
  std::vector<Real> alpha;
  std::vector<Vec3> drift;
  NeighborList neighbors;
  Index K = 2;

  Block(int n, Index phases, std::uint32_t seed, double jitter = 0.1) : K(phases) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter * s, jitter * s);
    std::vector<Vec3> pts;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          pts.push_back({Real((i + 0.5) * s + u(rng)), Real((j + 0.5) * s + u(rng)), Real((k + 0.5) * s + u(rng))});
    const UniformGrid grid(Vec3d(-0.1, -0.1, -0.1), Vec3d(1, 1, 1), 2 * s);
    CellSort sort;
    sort.sort({}, grid, Box{{-0.1, -0.1, -0.1}, {1, 1, 1}}, Vec3Columns(pts).view());
    for (Index i : sort.order()) x.push_back(pts[i]);
    neighbors.build({}, grid, Real(2 * s), x.view(), x.view(), sort.cellStart(), true);
    alpha.assign(std::size_t(x.size()) * K, Real(0));
    drift.assign(std::size_t(x.size()) * (K - 1), Vec3{});  // phases 0..K-2; the last is minus their sum
  }
  Index size() const { return x.size(); }

  TransportInputs inputs(Real dt, Real diffusion) const {
    TransportInputs in;
    in.phases = K;
    in.dt = dt;
    in.V0 = Real(s * s * s);
    in.diffusion = diffusion;
    in.epsH2 = Real(0.01 * 4 * s * s);
    in.kernel = &kernel;
    in.neighbors = &neighbors;
    in.x = x.view();
    in.alpha = alpha;
    in.drift = drift;
    return in;
  }
  std::vector<double> volumes(const std::vector<Real>& a) const {
    std::vector<double> v(K, 0.0);
    for (Index i = 0; i < size(); ++i)
      for (Index k = 0; k < K; ++k) v[k] += a[std::size_t(i) * K + k];
    return v;
  }
};

// Gives each particle fractions in [lo, hi] (summing to 1) and drift fluxes for all phases
// but the last (whose flux is minus their sum, as sum_k alpha_k u_mk = 0 requires).
void randomState(Block& b, std::uint32_t seed, double lo, double hi, double speed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> a(lo, hi), v(-speed, speed);
  for (Index i = 0; i < b.size(); ++i) {
    double sum = 0;
    std::vector<double> f(b.K);
    for (double& x : f) sum += (x = a(rng));
    for (Index k = 0; k < b.K; ++k) {
      b.alpha[std::size_t(i) * b.K + k] = Real(f[k] / sum);
      if (k + 1 < b.K) {
        const Vec3 q(Real(v(rng)), Real(v(rng)), Real(v(rng)));
        b.drift[std::size_t(i) * (b.K - 1) + k] = q * b.alpha[std::size_t(i) * b.K + k];
      }
    }
  }
}

double variance(const Block& b, const std::vector<Real>& a, Index k) {
  double mean = 0, sq = 0;
  for (Index i = 0; i < b.size(); ++i) mean += a[std::size_t(i) * b.K + k];
  mean /= b.size();
  for (Index i = 0; i < b.size(); ++i) sq += std::pow(a[std::size_t(i) * b.K + k] - mean, 2);
  return sq / b.size();
}

}  // namespace

TEST(PhaseFluxes, AreExactlyAntisymmetricForEveryPair) {
  const CubicSplineKernel W(Real(0.02));
  const Vec3 xi(Real(0.0013), Real(0.0021), Real(-0.004)), xj(Real(0.009), Real(-0.003), Real(0.002));
  const FluxGeometry gij = fluxGeometry(W, Real(3e-9), Real(4e-6), xi - xj);
  const FluxGeometry gji = fluxGeometry(W, Real(3e-9), Real(4e-6), xj - xi);
  EXPECT_EQ(gij.gradW.x, -gji.gradW.x);
  EXPECT_EQ(gij.gradW.y, -gji.gradW.y);
  EXPECT_EQ(gij.diffusion, gji.diffusion);
  // Diffusion: x_ij . grad W_ij < 0, so the richer particle loses.
  EXPECT_LT(gij.diffusion, Real(0));
}

TEST(PhaseFluxes, DriftCarriesAPhaseTowardsWhereItDrifts) {
  Block b(2, 2, 1, 0.0);
  // All of phase 0 drifts in +x: particles on the -x side lose it, those on the +x side gain.
  for (Index i = 0; i < b.size(); ++i) {
    b.alpha[2 * i] = b.alpha[2 * i + 1] = Real(0.5);
    b.drift[i] = Vec3(Real(0.05), 0, 0);  // phase 1's is minus this
  }
  std::vector<Real> next(b.alpha.size());
  predictUnscaled({}, b.inputs(Real(1e-3), 0), next);
  for (Index i = 0; i < b.size(); ++i) {
    const Real change = next[2 * i] - b.alpha[2 * i];
    if (b.x[i].x < Real(0.01)) {
      EXPECT_LT(change, Real(0));
    } else {
      EXPECT_GT(change, Real(0));
    }
  }
}

TEST(PhaseTransport, FluxesConserveEveryPhaseWhenNoCorrectionIsNeeded) {
  for (Index K : {2u, 3u, 5u}) {
    Block b(10, K, 3);
    randomState(b, 4, 0.3, 1.0, 0.02);
    const auto v0 = b.volumes(b.alpha);
    std::vector<Real> next(b.alpha.size());
    predictUnscaled({}, b.inputs(Real(1e-4), Real(1e-3)), next);
    const auto v1 = b.volumes(next);
    for (Index k = 0; k < K; ++k) EXPECT_NEAR(v1[k], v0[k], 1e-6 * v0[k]) << "K = " << K << ", phase " << k;
    for (Real a : next) EXPECT_GE(a, Real(0));
    // And the fluxes did move something.
    double moved = 0;
    for (std::size_t q = 0; q < next.size(); ++q) moved += std::abs(next[q] - b.alpha[q]);
    EXPECT_GT(moved, 1e-3);
  }
}

TEST(PhaseTransport, DiffusionAloneSmoothsAndKeepsVolume) {
  Block b(10, 2, 5);
  randomState(b, 6, 0.0, 1.0, 0.0);
  std::vector<Real> a = b.alpha, next(a.size());
  const auto v0 = b.volumes(a);
  const double var0 = variance(b, a, 0);
  PhaseTransport transport(TransportParams{TransportCorrection::Lambda, 2});
  for (int step = 0; step < 20; ++step) {
    b.alpha = a;
    transport.transport({}, b.inputs(Real(1e-3), Real(1e-3)), next);
    a = next;
  }
  const auto v1 = b.volumes(a);
  EXPECT_LT(variance(b, a, 0), 0.5 * var0);
  for (Index k = 0; k < 2; ++k) EXPECT_NEAR(v1[k], v0[k], 1e-5 * v0[k]);
}

namespace {

// A block with an empty corner region next to fluid that drifts into it hard: predictions
// go negative there without correction.
Block stressedBlock() {
  Block b(8, 2, 7);
  for (Index i = 0; i < b.size(); ++i) {
    const bool pure = b.x[i].x < Real(0.03);
    b.alpha[2 * i] = pure ? Real(0) : Real(0.5);
    b.alpha[2 * i + 1] = 1 - b.alpha[2 * i];
    // Phase 0 drifts towards -x (into the region without it), phase 1 balances it.
    b.drift[i] = Vec3(Real(-2), Real(0.5), 0) * b.alpha[2 * i];
  }
  return b;
}

}  // namespace

namespace {

// Algorithm 2 written out plainly: every prediction recomputed from scratch with lambda_ij.
std::vector<Real> referenceLambda(const TransportInputs& in, int maxIterations) {
  const Index n = in.x.size(), K = in.phases;
  std::vector<Real> lambda(n, Real(1)), pred(std::size_t(n) * K);
  auto predictAll = [&] {
    bool any = false;
    for (Index i = 0; i < n; ++i)
      any |= predictParticle<0>(
          in, *in.kernel, i, [&](Index j) { return std::min(lambda[i], lambda[j]); }, &pred[std::size_t(i) * K]);
    return any;
  };
  bool negative = predictAll();
  for (int l = 0; l < maxIterations && negative; ++l) {
    for (Index i = 0; i < n; ++i) {
      Real factor = 1;
      for (Index k = 0; k < K; ++k) {
        const Real a = in.alpha[std::size_t(i) * K + k], p = pred[std::size_t(i) * K + k];
        if (p < 0) factor = std::min(factor, a / (a - p));
      }
      lambda[i] *= factor;
    }
    negative = predictAll();
  }
  return pred;
}

double negativeMass(const std::vector<Real>& a) {
  double m = 0;
  for (Real v : a) m += std::min(0.0, double(v));
  return m;
}

}  // namespace

TEST(PhaseTransport, LambdaCorrectionMatchesAlgorithmTwoWrittenOutPlainly) {
  Block b = stressedBlock();
  const TransportInputs in = b.inputs(Real(1e-2), Real(1e-4));
  for (const bool keep : {true, false}) {
    for (int iterations : {0, 1, 2, 4}) {
      const std::vector<Real> reference = referenceLambda(in, iterations);
      LambdaCorrection lambda(iterations, keep);
      std::vector<Real> pred(b.alpha.size());
      TransportReport report;
      lambda.predict({}, in, pred, report);
      double worst = 0;
      for (std::size_t q = 0; q < pred.size(); ++q) worst = std::max(worst, double(std::abs(pred[q] - reference[q])));
      // Fluxes evaluated again: the same sums in another order, round-off only. Kept fluxes are
      // rounded to 16 bits; only corrections see that rounding.
      EXPECT_LT(worst, keep ? 5e-3 : 1e-5) << iterations << " iterations, keep " << keep;
      if (iterations > 0 && keep) {
        EXPECT_GT(worst, 1e-5) << "the kept fluxes are rounded";
      }
    }
  }
}

TEST(PhaseTransport, LambdaCorrectionKeepsFractionsNonNegativeAndVolumeExact) {
  Block b = stressedBlock();
  const auto v0 = b.volumes(b.alpha);
  const TransportInputs in = b.inputs(Real(1e-2), 0);
  std::vector<Real> raw(b.alpha.size());
  predictUnscaled({}, in, raw);
  EXPECT_LT(*std::min_element(raw.begin(), raw.end()), Real(-0.01));  // the test is a real one

  for (const bool keep : {true, false}) {
    LambdaCorrection lambda(2, keep);
    std::vector<Real> pred(b.alpha.size());
    TransportReport report;
    lambda.predict({}, in, pred, report);
    EXPECT_GT(report.correctedParticles, 0u);
    // An extreme case (a phase pushed out at dt |u_mk| / s = 2 per step): two iterations
    // remove nearly all of the negative mass, more of them all of it.
    EXPECT_GT(negativeMass(pred), 0.01 * negativeMass(raw));
    LambdaCorrection more(20, keep);
    std::vector<Real> converged(b.alpha.size());
    more.predict({}, in, converged, report);
    EXPECT_GE(*std::min_element(converged.begin(), converged.end()), Real(-1e-6));
    const auto v1 = b.volumes(pred);
    for (Index k = 0; k < 2; ++k) EXPECT_NEAR(v1[k], v0[k], 1e-6 * (v0[0] + v0[1]));
    for (Real l : lambda.lambda()) {
      EXPECT_GE(l, Real(0));
      EXPECT_LE(l, Real(1));
    }
  }

  // Without correction the clamp breaks conservation clearly.
  PhaseTransport none(TransportParams{TransportCorrection::None, 2});
  std::vector<Real> clamped(b.alpha.size());
  none.transport({}, in, clamped);
  const auto v2 = b.volumes(clamped);
  EXPECT_GT(std::abs(v2[0] - v0[0]), 1e-3 * v0[0]);
}

TEST(PhaseTransport, OldFixDropsPairsSymmetricallyButCanStillGoNegative) {
  Block b = stressedBlock();
  const auto v0 = b.volumes(b.alpha);
  const TransportInputs in = b.inputs(Real(1e-2), 0);
  OldFixCorrection old;
  std::vector<Real> pred(b.alpha.size()), raw(b.alpha.size());
  TransportReport report;
  old.predict({}, in, pred, report);
  predictUnscaled({}, in, raw);
  // Before its clamp the old fix still conserves exactly (the dropped fluxes drop on both sides).
  const auto v1 = b.volumes(pred);
  for (Index k = 0; k < 2; ++k) EXPECT_NEAR(v1[k], v0[k], 1e-6 * (v0[0] + v0[1]));
  // It removes part of the negative mass, not all.
  double negRaw = 0, negOld = 0;
  for (std::size_t q = 0; q < raw.size(); ++q) {
    negRaw += std::min(0.0, double(raw[q]));
    negOld += std::min(0.0, double(pred[q]));
  }
  EXPECT_GT(negOld, negRaw);
  EXPECT_LT(negOld, 0.0);
}

TEST(BFloat16, RoundsSymmetricallyToThreeDigits) {
  for (float v : {1.0f, 3.14159f, -2.5e-9f, 7.77e12f, 0.1f}) {
    const float r = float(BFloat16(v));
    EXPECT_EQ(float(BFloat16(-v)), -r);
    EXPECT_LE(std::abs(r - v), std::abs(v) * (1.0f / 256));
  }
  EXPECT_EQ(float(BFloat16(0.0f)), 0.0f);
}
