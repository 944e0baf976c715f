// Phase transport (SPEC section 3): antisymmetric fluxes, the sign of drift and diffusion,
// and the four ways of handling fractions that would go negative.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "neighbors/cell_sort.hpp"
#include "test_support.hpp"
#include "transport/lambda_correction.hpp"
#include "transport/old_fix.hpp"
#include "transport/outflow_limiter.hpp"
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

// The two-phase records (TransportInputs::points: x_j and alpha_0,j read a group at a time, and
// without diffusion the drift's flux alone) give the plain pair loop's predictions bit for bit, as
// the solver's runs rely on. Along x: fluid pure in phase 1 and still, then still fluid of varying
// fractions (which only diffusion moves), then mixed fluid that drifts.
TEST(PhaseFluxes, TheRecordsGiveThePlainLoopsPredictionsBitForBit) {
  Block b(10, 2, 9);
  for (Index i = 0; i < b.size(); ++i) {
    const Real x = b.x[i].x;
    const bool pure = x < Real(0.04), still = x < Real(0.07);
    b.alpha[2 * i] = pure ? Real(0) : Real(0.2) + Real(0.6) * b.x[i].y * b.x[i].z / Real(0.01);  // up to 0.8
    b.alpha[2 * i + 1] = 1 - b.alpha[2 * i];
    b.drift[i] = still ? Vec3{} : Vec3(Real(-0.3), Real(0.1), Real(0.05)) * b.alpha[2 * i];
  }
  for (const Real diffusion : {Real(0), Real(1e-4)}) {
    const TransportInputs plain = b.inputs(Real(1e-3), diffusion);
    std::vector<Real> points(std::size_t(b.size()) * kRecordReals);
    writeFluxPoints({}, plain.x, plain.alpha, points);
    TransportInputs records = plain;
    records.points = points;
    std::vector<Real> a(b.alpha.size()), c(b.alpha.size());
    predictUnscaled({}, plain, a);
    predictUnscaled({}, records, c);
    int kept = 0, moved = 0;
    for (std::size_t q = 0; q < a.size(); ++q) {
      EXPECT_TRUE(a[q] == c[q] && std::signbit(a[q]) == std::signbit(c[q]))
          << "value " << q << ": " << a[q] << " against " << c[q] << ", diffusion " << diffusion;
      (c[q] == b.alpha[q] ? kept : moved) += 1;
    }
    // Both kinds are there: fractions that nothing moves, and the moved ones.
    EXPECT_GT(kept, 100);
    EXPECT_GT(moved, 100);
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

// The rounds skip a group of neighbours by bits, one per class of pairs that exchange nothing
// (noFluxClass: k + 2 for a particle pure in phase k, with diffusion); the classes past the bits
// (phases 6 and up) share class 0's bit. A corner pure in phase 0 next to one pure in phase 8,
// both beside fluid whose phase 1 drifts away from them: the pure particles lose the phase 1 they
// do not hold (lambda 0), and a particle pure in phase 8 that was not updated must take back its
// diffusion with an updated neighbour pure in phase 0.
TEST(PhaseTransport, LambdaCorrectionWithPhasesPastTheClassBitsMatchesAlgorithmTwo) {
  constexpr Index K = 10;
  Block b(8, K, 11);
  for (Index i = 0; i < b.size(); ++i) {
    const Vec3 x = b.x[i];
    Real* a = &b.alpha[std::size_t(i) * K];
    if (x.x < Real(0.03)) {
      a[x.y < Real(0.04) ? 0 : 8] = 1;
      continue;
    }
    for (Index k = 0; k < K; ++k) a[k] = Real(1) / Real(K);
    b.drift[std::size_t(i) * (K - 1) + 1] = Vec3(Real(2), 0, 0) * a[1];
    b.drift[std::size_t(i) * (K - 1) + 2] = Vec3(Real(-2), 0, 0) * a[2];
  }
  const TransportInputs in = b.inputs(Real(1e-2), Real(1e-3));
  std::map<unsigned, int> classes;
  for (Index i = 0; i < b.size(); ++i) ++classes[noFluxClass(in, i)];
  ASSERT_EQ(classes.size(), 3u);
  ASSERT_GT(classes[0], 0) << "mixed";
  ASSERT_GT(classes[2], 0) << "pure in phase 0";
  ASSERT_GT(classes[10], 0) << "pure in phase 8";
  for (int iterations : {1, 2}) {
    const std::vector<Real> reference = referenceLambda(in, iterations);
    LambdaCorrection lambda(iterations);
    std::vector<Real> pred(b.alpha.size());
    TransportReport report;
    lambda.predict({}, in, pred, report);
    ASSERT_GT(report.correctedParticles, 0u);
    double worst = 0;
    for (std::size_t q = 0; q < pred.size(); ++q) worst = std::max(worst, double(std::abs(pred[q] - reference[q])));
    EXPECT_LT(worst, 1e-5) << iterations << " iterations";
  }
}

// DFSPH hands the correction its predicted velocities' storage for its per-particle arrays
// (TransportInputs::spare), which the solves overwrite between steps: the same bits as with the
// correction's own arrays, from storage left full of ones, in a correction called again (its
// flags zeroed at each call), and none of those arrays' bytes held by the correction.
TEST(PhaseTransport, LambdaCorrectionInSpareStorageGivesTheSameBits) {
  // Many particles to correct (every particle re-predicted), and few in a corner (only they and
  // their neighbours, marked in a flag).
  Block corner(16, 2, 7);
  for (Index i = 0; i < corner.size(); ++i) {
    const Vec3 x = corner.x[i];
    const bool pure = x.x < Real(0.02) && x.y < Real(0.02) && x.z < Real(0.02);
    corner.alpha[2 * i] = pure ? Real(0) : Real(0.5);
    corner.alpha[2 * i + 1] = 1 - corner.alpha[2 * i];
    corner.drift[i] = Vec3(Real(-2), Real(0.5), 0) * corner.alpha[2 * i];
  }
  const Block stressed = stressedBlock();
  for (const Block* b : std::initializer_list<const Block*>{&stressed, &corner}) {
    const TransportInputs own = b->inputs(Real(b == &corner ? 1e-4 : 1e-2), Real(1e-4));
    const Index n = own.x.size();
    for (const bool keep : {true, false}) {
      LambdaCorrection reference(2, keep), spared(2, keep);
      std::vector<Real> expected(b->alpha.size()), pred(b->alpha.size());
      TransportReport r1, r2;
      reference.predict({}, own, expected, r1);
      std::vector<Real> spare(3 * std::size_t(n));
      TransportInputs in = own;
      in.spare = spare;
      for (int call = 0; call < 2; ++call) {
        std::fill(reinterpret_cast<unsigned char*>(spare.data()),
                  reinterpret_cast<unsigned char*>(spare.data() + spare.size()), static_cast<unsigned char>(1));
        spared.predict({}, in, pred, r2);
        ASSERT_GT(r2.correctedParticles, 0u);
        EXPECT_EQ(r2.correctedParticles, r1.correctedParticles);
        for (std::size_t q = 0; q < pred.size(); ++q) ASSERT_EQ(pred[q], expected[q]) << q << ", keep " << keep;
        for (Index i = 0; i < n; ++i) ASSERT_EQ(spared.lambda()[i], reference.lambda()[i]) << i;
      }
      EXPECT_EQ(spared.lambda().data(), spare.data());
      EXPECT_LE(spared.allocatedBytes() + std::size_t(n) * (2 * sizeof(Real) + 4), reference.allocatedBytes());
      if (b == &corner) {
        EXPECT_LT(r1.correctedParticles * 64, n) << "few to correct";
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

namespace {

// Fronts as in a splash: two phases separating, each particle pure (either phase) or mixed,
// drifting apart at dt |u_mk| / s up to about 0.3 per step.
Block separatingBlock(std::uint32_t seed) {
  Block b(10, 2, seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (Index i = 0; i < b.size(); ++i) {
    const double r = u(rng);
    const Real a0 = r < 0.1 ? Real(0) : r < 0.2 ? Real(1) : Real(u(rng) * u(rng));
    b.alpha[2 * i] = a0;
    b.alpha[2 * i + 1] = 1 - a0;
    // alpha_0 u_m0 with u_m0 = (1 - alpha_0) w: the light phase rises where it is mixed.
    b.drift[i] = Vec3(Real(0.3 * (u(rng) - 0.5)), Real(3), Real(0.3 * (u(rng) - 0.5))) * (a0 * (1 - a0));
  }
  return b;
}

}  // namespace

TEST(PhaseTransport, LambdaCorrectionLeavesOnlyRoundOffToTheClampAndPredictsEmptiedParticlesExactly) {
  const Real tolerance = Real(1e-9);
  auto worstDifference = [](const std::vector<Real>& a, const std::vector<Real>& b) {
    double worst = 0;
    for (std::size_t q = 0; q < a.size(); ++q) worst = std::max(worst, double(std::abs(a[q] - b[q])));
    return worst;
  };
  unsigned tolerantRounds = 0, exactRounds = 0;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    Block b = separatingBlock(seed);
    const TransportInputs in = b.inputs(Real(1e-3), 0);
    std::vector<Real> raw(b.alpha.size());
    predictUnscaled({}, in, raw);
    EXPECT_LT(*std::min_element(raw.begin(), raw.end()), Real(-0.01));  // the test is a real one
    for (const bool keep : {true, false}) {
      // Up to 20 rounds: corrected until no prediction is below -tolerance, against chasing
      // every negative, which the incremental sums keep leaving within round-off of zero.
      LambdaCorrection tolerant(20, keep, tolerance), exact(20, keep, 0);
      std::vector<Real> a(b.alpha.size()), c(b.alpha.size());
      TransportReport ra, rc;
      tolerant.predict({}, in, a, ra);
      exact.predict({}, in, c, rc);
      EXPECT_GE(*std::min_element(a.begin(), a.end()), -tolerance) << seed << ", keep " << keep;
      EXPECT_LT(ra.iterations, 20u) << seed << ", keep " << keep;
      tolerantRounds += ra.iterations;
      exactRounds += rc.iterations;
      EXPECT_LT(worstDifference(a, c), 1e-6) << seed << ", keep " << keep;
      // The paper's two rounds give the same with and without the tolerance.
      LambdaCorrection paperTolerant(2, keep, tolerance), paperExact(2, keep, 0);
      paperTolerant.predict({}, in, a, ra);
      paperExact.predict({}, in, c, rc);
      EXPECT_LT(worstDifference(a, c), 1e-6) << seed << ", keep " << keep;
      // A particle whose lambda fell to zero exchanges nothing: its prediction is alpha^n to the
      // bit (not alpha^n plus the round-off of the sums that took its fluxes back).
      int emptied = 0;
      for (Index i = 0; i < in.x.size(); ++i) {
        if (paperTolerant.lambda()[i] != Real(0)) continue;
        ++emptied;
        for (Index k = 0; k < 2; ++k) EXPECT_EQ(a[std::size_t(i) * 2 + k], b.alpha[std::size_t(i) * 2 + k]);
      }
      EXPECT_GT(emptied, 50) << "pure particles lose a phase they do not hold: " << seed;
    }
  }
  EXPECT_LT(2 * tolerantRounds, exactRounds) << "chasing round-off takes rounds";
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

// ---- The outflow limiter (model.transport.correction = "limiter").

namespace {

// A block whose fractions and drifts drive predictions far below zero: random fractions with
// pure regions (phase k absent where x < (k + 1) s, for the first phases), drifts of random
// direction at dt |u| / s ~ `courant` (at dt = 1e-2), and optional diffusion on top.
Block violentBlock(Index K, std::uint32_t seed, double courant) {
  Block b(8, K, seed);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> a(0.0, 1.0), v(-1.0, 1.0);
  const double speed = courant * b.s / 1e-2;
  for (Index i = 0; i < b.size(); ++i) {
    std::vector<double> f(K);
    double sum = 0;
    for (Index k = 0; k < K; ++k) {
      f[k] = b.x[i].x < Real((k + 1) * b.s) && k + 1 < K ? 0.0 : a(rng);
      sum += f[k];
    }
    for (Index k = 0; k < K; ++k) {
      b.alpha[std::size_t(i) * K + k] = Real(f[k] / sum);
      if (k + 1 < K) {
        const Vec3 u(Real(speed * v(rng)), Real(speed * v(rng)), Real(speed * v(rng)));
        b.drift[std::size_t(i) * (K - 1) + k] = u * b.alpha[std::size_t(i) * K + k];
      }
    }
  }
  return b;
}

// The cases the limiter is held to: K = 2, 3, 4 with drift, with and without diffusion, and
// diffusion alone strong enough to overshoot.
struct LimiterCase {
  Index K;
  double courant, diffusion;
};
const LimiterCase kLimiterCases[] = {{2, 1.0, 0},    {3, 1.0, 0},    {4, 1.0, 0},     {2, 1.0, 1e-3},
                                     {3, 1.0, 1e-3}, {4, 1.0, 1e-3}, {3, 0.0, 1.2e-2}};
std::string describe(const LimiterCase& c) {
  return "K = " + std::to_string(c.K) + ", dt |u| / s = " + std::to_string(c.courant) +
         ", C_d = " + std::to_string(c.diffusion);
}

// The limiter written out plainly: every pair's fluxes from pairFlux (the last phase's minus
// the others'), sums in double, O_k,i = sum_j max(0, -T_k,ij), lambda_i from its definition and
// every prediction made from scratch with lambda_ij = min(lambda_i, lambda_j).
struct LimiterReference {
  std::vector<double> alpha, lambda;
};
LimiterReference referenceLimiter(const TransportInputs& in) {
  const Index n = in.x.size(), K = in.phases, D = K - 1;
  const FluxTerms terms{K, D, in.V0, in.alpha.data(), in.drift.data()};
  auto fluxes = [&](Index i, Index j) {
    const FluxGeometry geo = fluxGeometry(*in.kernel, Real(2) * in.diffusion * in.V0, in.epsH2, in.x[i] - in.x[j]);
    std::vector<double> T(K);
    double rest = 0;
    for (Index k = 0; k < D; ++k) {
      T[k] = pairFlux(terms, geo, i, j, k);
      rest -= T[k];
    }
    T[D] = rest;
    return T;
  };
  LimiterReference r{std::vector<double>(std::size_t(n) * K), std::vector<double>(n, 1.0)};
  for (Index i = 0; i < n; ++i) {
    std::vector<double> O(K, 0.0);
    for (Index j : (*in.neighbors)[i]) {
      const std::vector<double> T = fluxes(i, j);
      for (Index k = 0; k < K; ++k) O[k] += std::max(0.0, -T[k]);
    }
    for (Index k = 0; k < K; ++k)
      if (O[k] > 0)
        r.lambda[i] = std::min(r.lambda[i], std::min(1.0, in.alpha[std::size_t(i) * K + k] / (in.dt * O[k])));
  }
  for (Index i = 0; i < n; ++i) {
    std::vector<double> sum(K, 0.0);
    for (Index j : (*in.neighbors)[i]) {
      const std::vector<double> T = fluxes(i, j);
      for (Index k = 0; k < K; ++k) sum[k] += std::min(r.lambda[i], r.lambda[j]) * T[k];
    }
    for (Index k = 0; k < K; ++k) r.alpha[std::size_t(i) * K + k] = in.alpha[std::size_t(i) * K + k] + in.dt * sum[k];
  }
  return r;
}

}  // namespace

TEST(OutflowLimiter, MatchesTheFormulaWrittenOutPlainly) {
  for (const LimiterCase& c : kLimiterCases) {
    const Block b = violentBlock(c.K, 11 + c.K, c.courant);
    const TransportInputs in = b.inputs(Real(1e-2), Real(c.diffusion));
    const LimiterReference reference = referenceLimiter(in);
    OutflowLimiter limiter;
    std::vector<Real> pred(b.alpha.size());
    TransportReport report;
    limiter.predict({}, in, pred, report);
    // The case is a real one: the unscaled prediction goes well below zero, and a good share
    // of the particles is limited, some to nothing.
    std::vector<Real> raw(b.alpha.size());
    predictUnscaled({}, in, raw);
    EXPECT_LT(*std::min_element(raw.begin(), raw.end()), Real(-0.05)) << describe(c);
    EXPECT_GT(report.correctedParticles, b.size() / 10) << describe(c);
    EXPECT_EQ(report.correctedParticles,
              Index(std::count_if(reference.lambda.begin(), reference.lambda.end(), [](double l) { return l < 1; })))
        << describe(c);
    double worstAlpha = 0, worstLambda = 0;
    for (std::size_t q = 0; q < pred.size(); ++q)
      worstAlpha = std::max(worstAlpha, std::abs(pred[q] - reference.alpha[q]));
    for (Index i = 0; i < b.size(); ++i)
      worstLambda = std::max(worstLambda, std::abs(limiter.lambda()[i] - reference.lambda[i]));
    // Single-precision sums in another order: round-off only.
    EXPECT_LT(worstAlpha, 2e-6) << describe(c);
    EXPECT_LT(worstLambda, 2e-6) << describe(c);
  }
}

TEST(OutflowLimiter, KeepsFractionsNonNegativeAndEveryPhaseAndTheirSumExact) {
  for (const LimiterCase& c : kLimiterCases) {
    const Block b = violentBlock(c.K, 21 + c.K, c.courant);
    const TransportInputs in = b.inputs(Real(1e-2), Real(c.diffusion));
    const auto v0 = b.volumes(b.alpha);
    const double total = double(b.size());
    OutflowLimiter limiter;
    std::vector<Real> pred(b.alpha.size());
    TransportReport report;
    limiter.predict({}, in, pred, report);
    EXPECT_GE(*std::min_element(pred.begin(), pred.end()), Real(-1e-6)) << describe(c);
    const auto v1 = b.volumes(pred);
    for (Index k = 0; k < c.K; ++k) EXPECT_NEAR(v1[k], v0[k], 1e-6 * total) << describe(c) << ", phase " << k;
    double worstSum = 0;
    for (Index i = 0; i < b.size(); ++i) {
      double sum = 0;
      for (Index k = 0; k < c.K; ++k) sum += pred[std::size_t(i) * c.K + k];
      worstSum = std::max(worstSum, std::abs(sum - 1));
    }
    EXPECT_LT(worstSum, 1e-6) << describe(c);
    for (Real l : limiter.lambda()) {
      EXPECT_GE(l, Real(0));
      EXPECT_LE(l, Real(1));
    }

    // After the clamp and normalisation the volumes are still exact, where two rounds of the
    // lambda correction leave negatives for the clamp.
    PhaseTransport limited(TransportParams{TransportCorrection::Limiter});
    std::vector<Real> next(b.alpha.size());
    limited.transport({}, in, next);
    const auto v2 = b.volumes(next);
    for (Index k = 0; k < c.K; ++k) EXPECT_NEAR(v2[k], v0[k], 1e-6 * total) << describe(c) << ", phase " << k;
    LambdaCorrection lambda(2);
    lambda.predict({}, in, pred, report);
    // (With two phases the first round's factors nearly suffice; with more, the phases' factors
    // interfere.)
    if (c.K > 2) {
      EXPECT_LT(*std::min_element(pred.begin(), pred.end()), Real(-1e-3)) << describe(c);
    }
  }
}

TEST(OutflowLimiter, EmptiesAParticleWhoseDriftWouldTakeMoreThanItHolds) {
  for (Index K : {2u, 3u}) {
    // Eight particles on a cube's corners, all neighbours; only particle 0 (the -x, -y, -z
    // corner) drifts, towards +x: it sends phase 0 to the four particles at +x, at ten times
    // the rate its fraction allows.
    Block b(2, K, 1, 0.0);
    for (Index i = 0; i < b.size(); ++i)
      for (Index k = 0; k < K; ++k) b.alpha[std::size_t(i) * K + k] = Real(1.0 / K);
    Index corner = 0;
    for (Index i = 1; i < b.size(); ++i)
      if (b.x[i].x + b.x[i].y + b.x[i].z < b.x[corner].x + b.x[corner].y + b.x[corner].z) corner = i;
    b.alpha[std::size_t(corner) * K] = Real(0.1);
    b.alpha[std::size_t(corner) * K + 1] = Real(1 - 0.1 - (K - 2) / double(K));
    const Real dt = Real(1e-2);
    TransportInputs in = b.inputs(dt, 0);
    // The drift that makes its outflow dt O = 1, ten times its alpha = 0.1: the outflow at
    // alpha u = (1, 0, 0), scaled.
    std::vector<Vec3> probe(b.drift.size());
    probe[std::size_t(corner) * (K - 1)] = Vec3(1, 0, 0);
    const FluxTerms probeTerms{K, K - 1, in.V0, in.alpha.data(), probe.data()};
    double perSpeed = 0;
    for (Index j : b.neighbors[corner]) {
      const FluxGeometry geo = fluxGeometry(b.kernel, 0, in.epsH2, b.x[corner] - b.x[j]);
      perSpeed += std::max(Real(0), -pairFlux(probeTerms, geo, corner, j, 0));
    }
    const Real speed = Real(1.0 / (double(dt) * perSpeed));
    b.drift[std::size_t(corner) * (K - 1)] = Vec3(speed, 0, 0);
    in = b.inputs(dt, 0);
    const auto v0 = b.volumes(b.alpha);

    OutflowLimiter limiter;
    std::vector<Real> pred(b.alpha.size());
    TransportReport report;
    limiter.predict({}, in, pred, report);
    EXPECT_NEAR(limiter.lambda()[corner], 0.1, 1e-6) << "K = " << K;
    EXPECT_NEAR(pred[std::size_t(corner) * K], 0.0, 1e-7) << "K = " << K;
    EXPECT_GE(pred[std::size_t(corner) * K], Real(-1e-7)) << "K = " << K;
    // What left arrived at the four particles at +x, each its flux's share of the 0.1; no one
    // else changed.
    Index receivers = 0;
    for (Index i = 0; i < b.size(); ++i) {
      if (i == corner) continue;
      const Real gain = pred[std::size_t(i) * K] - b.alpha[std::size_t(i) * K];
      if (b.x[i].x > b.x[corner].x + Real(0.5 * b.s)) {
        ++receivers;
        const FluxGeometry geo = fluxGeometry(b.kernel, 0, in.epsH2, b.x[corner] - b.x[i]);
        const double share = -pairFlux(probeTerms, geo, corner, i, 0) / perSpeed;
        EXPECT_GT(share, 0.01);
        EXPECT_NEAR(gain, 0.1 * share, 1e-6) << "K = " << K;
      } else {
        EXPECT_EQ(gain, Real(0)) << "K = " << K;
      }
    }
    EXPECT_EQ(receivers, 4u);
    const auto v1 = b.volumes(pred);
    for (Index k = 0; k < K; ++k) EXPECT_NEAR(v1[k], v0[k], 1e-6);
  }
}

TEST(OutflowLimiter, GivesTheSameBitsOnOneAndTwoThreadsWithManyOrFewLimited) {
  // Many particles limited (every particle visited again) and few (only the listed ones).
  Block few(10, 3, 31);
  randomState(few, 32, 0.3, 1.0, 0.02);
  few.alpha[3 * 500] = Real(1e-4);
  few.alpha[3 * 500 + 1] = 1 - few.alpha[3 * 500] - few.alpha[3 * 500 + 2];
  few.drift[2 * 500] = Vec3(Real(0.05), 0, 0);
  const Block many = violentBlock(3, 33, 1.0);
  for (const Block* b : {static_cast<const Block*>(&few), &many}) {
    const TransportInputs in = b->inputs(Real(1e-2), Real(1e-3));
    std::vector<Real> pred[2];
    Index limited = 0;
    for (int t = 0; t < 2; ++t) {
      OutflowLimiter limiter;
      TransportReport report;
      pred[t].resize(b->alpha.size());
      limiter.predict(ExecutionPolicy{t + 1}, in, pred[t], report);
      limited = report.correctedParticles;
    }
    EXPECT_GT(limited, 0u);
    // And the listed particles (the limited and their neighbours) are all that changed.
    const LimiterReference reference = referenceLimiter(in);
    double worst = 0;
    for (std::size_t q = 0; q < pred[0].size(); ++q) worst = std::max(worst, std::abs(pred[0][q] - reference.alpha[q]));
    EXPECT_LT(worst, 2e-6);
    if (b == &few) {
      EXPECT_LT(std::size_t(limited) * 64, std::size_t(b->size()));
    }
    EXPECT_TRUE(pred[0] == pred[1]) << limited << " limited";
  }
}
