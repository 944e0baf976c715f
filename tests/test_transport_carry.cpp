// carry_momentum (momentum_carry.hpp): the transported volume brings its phase velocity, so one
// transport step keeps every phase's momentum, and a receiver's velocity is the volume-weighted
// mean of what it held and what came in. drop_blocked_drift (PhaseTransport::dropBlockedDrift):
// a drift the correction holds back decays at a rate that does not depend on the step, a drift
// it lets through stays.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "test_support.hpp"
#include "transport/phase_transport.hpp"

using namespace mixsph;

namespace {

// A solver of the given particles (free, no gravity), whose fields the tests set by hand
// before one transport step is taken on them alone.
struct Particles {
  std::unique_ptr<MixtureSolver> solver;
  Index K;

  Particles(const std::vector<Vec3>& x, Index phases) : K(phases) {
    SolverParams p;
    p.spacing = 0.01;
    p.gravity = {0, 0, 0};
    InitialFluid fluid;
    fluid.x = x;
    fluid.u.assign(x.size(), Vec3{});
    for (std::size_t i = 0; i < x.size(); ++i)
      for (Index k = 0; k < K; ++k) fluid.alpha.push_back(Real(1.0 / K));
    std::vector<Phase> list;
    for (Index k = 0; k < K; ++k) list.push_back({"phase" + std::to_string(k), 500.0 + 400.0 * k, {}});
    solver = test::freeParticles(p, list, fluid);
  }
  Index size() const { return solver->particleCount(); }
  std::span<Real> alpha() { return solver->mutableStore().get(solver->fields().alpha); }
  std::span<Vec3> uk() { return solver->mutableStore().get(solver->fields().uk); }
  std::span<Vec3> u() { return solver->mutableStore().get(solver->fields().u); }
  std::span<Vec3> drift() { return solver->mutableStore().get(solver->fields().drift); }
  ConstVec3ArrayView x() const { return solver->store().get(solver->fields().x); }

  // The mixture velocity u = sum_k alpha_k u_k, the mixture's rest density and the drifts
  // alpha_k (u_k - u) of phases 0..K-2 from the fractions and phase velocities set.
  void deriveMixture() {
    const auto a = alpha();
    const auto v = uk();
    const auto q = drift();
    const auto rhoM = solver->mutableStore().get(solver->fields().rhoM);
    for (Index i = 0; i < size(); ++i) {
      Vec3 um{};
      for (Index k = 0; k < K; ++k) um += v[i * K + k] * a[i * K + k];
      u()[i] = um;
      rhoM[i] = solver->phases().mixtureRestDensity(&a[i * K]);
      for (Index k = 0; k + 1 < K; ++k) q[i * (K - 1) + k] = (v[i * K + k] - um) * a[i * K + k];
    }
  }

  TransportInputs inputs(Real dt, Real diffusion) const {
    TransportInputs in = solver->prepareTransport();
    in.dt = dt;
    in.diffusion = diffusion;
    return in;
  }

  // One transport step (and the decay of blocked drift and the carry, if asked): returns
  // alpha^{n+1}; uk() is then u_k^{n+1}.
  std::vector<Real> transport(TransportCorrection correction, bool carry, Real dt, Real diffusion = 0,
                              bool dropBlocked = false) {
    PhaseTransport t(TransportParams{correction, 2, false, carry});
    const TransportInputs in = inputs(dt, diffusion);
    std::vector<Real> next(in.alpha.size());
    t.transport({}, in, next);
    if (dropBlocked) t.dropBlockedDrift({}, in, Real(solver->params().spacing), uk(), u());
    if (carry) t.carryMomentum({}, in, uk(), u(), Real(solver->params().phaseThreshold));
    return next;
  }

  // sum_i alpha_k,i u_k,i of each phase (its momentum over rho_k V0), and sum_i |alpha u|.
  std::vector<Vec3d> momenta(std::span<const Real> a, double* scale = nullptr) {
    std::vector<Vec3d> p(K, Vec3d{});
    double sum = 0;
    for (Index i = 0; i < size(); ++i)
      for (Index k = 0; k < K; ++k) {
        p[k] += Vec3d(uk()[i * K + k]) * double(a[i * K + k]);
        sum += norm(Vec3d(uk()[i * K + k])) * double(a[i * K + k]);
      }
    if (scale) *scale = sum;
    return p;
  }
};

std::vector<Vec3> lattice(int n, double s, double jitter, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-jitter * s, jitter * s);
  std::vector<Vec3> x;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) x.emplace_back(Real(i * s + d(rng)), Real(j * s + d(rng)), Real(k * s + d(rng)));
  return x;
}

// Random fractions (some phases absent in places) and phase velocities of up to `speed`.
void randomPhases(Particles& p, std::uint32_t seed, double speed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> a(0.0, 1.0), v(-speed, speed);
  const auto alpha = p.alpha();
  const auto uk = p.uk();
  for (Index i = 0; i < p.size(); ++i) {
    std::vector<double> f(p.K);
    double sum = 0;
    for (double& x : f) sum += (x = a(rng) < 0.2 ? 0.0 : a(rng));
    if (sum == 0) sum = f[0] = 1;
    for (Index k = 0; k < p.K; ++k) {
      alpha[i * p.K + k] = Real(f[k] / sum);
      uk[i * p.K + k] = Vec3(Real(v(rng)), Real(v(rng)), Real(v(rng)));
    }
  }
  p.deriveMixture();
}

std::string sci(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

double largestChange(const std::vector<Vec3d>& before, const std::vector<Vec3d>& after) {
  double worst = 0;
  for (std::size_t k = 0; k < before.size(); ++k) worst = std::max(worst, norm(after[k] - before[k]));
  return worst;
}

}  // namespace

TEST(CarryMomentum, KeepsEveryPhaseMomentumWithTheLimiterAndOnlyWithTheCarry) {
  for (Index K : {2u, 3u}) {
    for (const double diffusion : {0.0, 1e-3}) {
      double moved[2] = {0, 0};
      for (const bool carry : {true, false}) {
        Particles p(lattice(8, 0.01, 0.1, 3), K);
        randomPhases(p, 4 + K, 1.0);  // dt |u| / s up to 1: the limiter acts on many particles
        double scale = 0;
        const std::vector<Real> a0(p.alpha().begin(), p.alpha().end());
        const auto before = p.momenta(a0, &scale);
        const std::vector<Real> a1 = p.transport(TransportCorrection::Limiter, carry, Real(1e-2), Real(diffusion));
        moved[carry] = largestChange(before, p.momenta(a1)) / scale;
      }
      std::string key = "K";
      key += std::to_string(K);
      if (diffusion > 0) key += "_diffusion";
      RecordProperty(key + "_carry_on", sci(moved[1]));
      RecordProperty(key + "_carry_off", sci(moved[0]));
      const std::string label = "K = " + std::to_string(K) + ", C_d = " + std::to_string(diffusion);
      EXPECT_LT(moved[1], 1e-6) << label;  // round-off of single precision
      EXPECT_GT(moved[0], 1e-3) << label;  // the fractions moved, the velocities not
    }
  }
}

TEST(CarryMomentum, AReceiverTakesTheVolumeWeightedMeanAndADonorKeepsItsVelocity) {
  for (const TransportCorrection c : {TransportCorrection::None, TransportCorrection::Limiter}) {
    // Two particles; phase 0 drifts from j into i, so phase 1 goes the other way.
    Particles p({Vec3(0, 0, 0), Vec3(Real(0.01), 0, 0)}, 2);
    const Index i = p.x()[0].x < p.x()[1].x ? 0 : 1, j = 1 - i;
    const auto alpha = p.alpha();
    const auto uk = p.uk();
    alpha[2 * i] = Real(0.4), alpha[2 * i + 1] = Real(0.6);
    alpha[2 * j] = Real(0.7), alpha[2 * j + 1] = Real(0.3);
    uk[2 * i] = Vec3(1, 0, 0), uk[2 * i + 1] = Vec3(0, 1, 0);
    uk[2 * j] = Vec3(-2, 0, 0), uk[2 * j + 1] = Vec3(0, 0, 3);  // phase 0 of j moves towards i (-x)
    p.deriveMixture();
    const std::vector<Vec3> u0(uk.begin(), uk.end());
    const Real dt = Real(1e-3);
    const TransportInputs in = p.inputs(dt, 0);
    const FluxTerms terms{2, 1, in.V0, in.alpha.data(), in.drift.data()};
    const Real F = pairFlux(terms, fluxGeometry(*in.kernel, 0, in.epsH2, p.x()[i] - p.x()[j]), i, j, 0);
    ASSERT_GT(F, Real(0));  // into i
    const double Fdt = double(F) * dt;
    ASSERT_LT(Fdt, 0.3);  // no limiting

    const std::vector<Real> a1 = p.transport(c, true, dt);
    const auto expectMean = [&](Index r, Index d, Index k) {
      const double ar = alpha[2 * r + k];
      const Vec3d mean = (Vec3d(u0[2 * r + k]) * ar + Vec3d(u0[2 * d + k]) * Fdt) * (1 / (ar + Fdt));
      for (int c3 = 0; c3 < 3; ++c3) EXPECT_NEAR(uk[2 * r + k][c3], mean[c3], 1e-6) << "receiver, phase " << k;
      // The donor's velocity is unchanged, to the bit.
      EXPECT_TRUE(uk[2 * d + k] == u0[2 * d + k]) << "donor, phase " << k;
    };
    expectMean(i, j, 0);
    expectMean(j, i, 1);
    EXPECT_NEAR(a1[2 * i], 0.4 + Fdt, 1e-6);
  }
}

TEST(CarryMomentum, StaysWithinTheVelocitiesItMixesInEveryMode) {
  for (const TransportCorrection c : {TransportCorrection::Lambda, TransportCorrection::Limiter,
                                      TransportCorrection::OldFix, TransportCorrection::None}) {
    Particles p(lattice(7, 0.01, 0.1, 5), 3);
    randomPhases(p, 6, 2.0);  // outflows far beyond what the particles hold, where not limited
    const std::vector<Vec3> u0(p.uk().begin(), p.uk().end()), um(p.u().begin(), p.u().end());
    p.transport(c, true, Real(1e-2), Real(1e-3));
    const auto& neighbors = p.solver->neighbors();
    Index changed = 0;
    for (Index i = 0; i < p.size(); ++i) {
      for (Index k = 0; k < p.K; ++k) {
        // Each component within those of the particle's own phase velocity, its neighbours'
        // and the mixture velocity (which a vanishing phase takes).
        Vec3 lo = cwiseMin(u0[i * p.K + k], um[i]), hi = cwiseMax(u0[i * p.K + k], um[i]);
        for (Index j : neighbors[i]) {
          lo = cwiseMin(lo, u0[j * p.K + k]);
          hi = cwiseMax(hi, u0[j * p.K + k]);
        }
        const Vec3 v = p.uk()[i * p.K + k];
        ASSERT_TRUE(isFinite(v));
        for (int d = 0; d < 3; ++d) {
          EXPECT_GE(v[d], lo[d] - Real(1e-5)) << "mode " << int(c);
          EXPECT_LE(v[d], hi[d] + Real(1e-5)) << "mode " << int(c);
        }
        changed += v == u0[i * p.K + k] ? 0 : 1;
      }
    }
    EXPECT_GT(changed, p.size());
  }
}

TEST(CarryMomentum, TheSolverKeepsTheMomentumOfAFreeMixtureOnlyWithTheCarry) {
  // A free cube without gravity, pressure or viscosity (whose forces, divided by each particle's
  // own volume, do not keep sum_k alpha_k rho_k V0 u_k exactly), whose phases slip against each
  // other: the drag keeps the momentum; the transport keeps it only if the moving volume carries
  // its own.
  double change[2] = {0, 0};
  for (const bool carry : {false, true}) {
    Particles p(lattice(10, 0.01, 0.05, 7), 3);
    SolverParams params = p.solver->params();
    params.transport.correction = TransportCorrection::Limiter;
    params.transport.carryMomentum = carry;
    params.drag.coefficient = 50;
    params.stiffness = 1e-12;
    params.viscosity = 0;
    params.diffusion = 1e-4;
    params.timeStep = 1e-4;
    p.solver->changeParams(params);
    randomPhases(p, 8, 0.5);
    const Vec3d before = test::phaseMomentum(*p.solver);
    // The scale: sum_i sum_k alpha_k rho_k V0 |u_k|.
    double scale = 0;
    for (Index i = 0; i < p.size(); ++i)
      for (Index k = 0; k < p.K; ++k)
        scale += p.alpha()[i * p.K + k] * p.solver->phases()[k].restDensity * norm(Vec3d(p.uk()[i * p.K + k]));
    scale *= p.solver->params().restVolume();
    for (int step = 0; step < 20; ++step) p.solver->step();
    change[carry] = norm(test::phaseMomentum(*p.solver) - before) / scale;
  }
  RecordProperty("change_carry_off", sci(change[0]));
  RecordProperty("change_carry_on", sci(change[1]));
  EXPECT_LT(change[1], 1e-5) << "carry on";
  EXPECT_GT(change[0], 10 * change[1]) << "carry off";
}

namespace {

// A 6 x 6 x 6 lattice at s = 0.01 m, every particle at rest but those of layer y = 3 (of 0..5),
// whose phases slip at 1 m/s, phase 0 up and phase 1 down (u = 0): the layer a mixture of
// `mixed` (alpha_0), the layers below of `below`, those above of `above`.
Particles slippingLayer(double mixed, double below, double above) {
  Particles p(lattice(6, 0.01, 0.0, 1), 2);
  const auto alpha = p.alpha();
  const auto uk = p.uk();
  for (Index i = 0; i < p.size(); ++i) {
    const long layer = std::lround(p.x()[i].y / 0.01);
    const double a = layer < 3 ? below : layer > 3 ? above : mixed;
    alpha[2 * i] = Real(a), alpha[2 * i + 1] = Real(1 - a);
    uk[2 * i] = layer == 3 ? Vec3(0, 1, 0) : Vec3{};
    uk[2 * i + 1] = layer == 3 ? Vec3(0, -1, 0) : Vec3{};
  }
  p.deriveMixture();
  return p;
}

bool inLayer(const Particles& p, Index i) {
  return std::lround(p.x()[i].y / 0.01) == 3;
}

}  // namespace

TEST(BlockedDrift, AMixedLayerBetweenPureOnesKeepsNoDriftItCannotMoveAt) {
  // Between pure layers every pair of a mixed particle is scaled by a pure neighbour's lambda = 0
  // (it would lose the phase it does not hold): the layer cannot move its phases, and with the
  // decay its slip goes at once; the mixture velocity stays.
  for (const TransportCorrection c : {TransportCorrection::Lambda, TransportCorrection::Limiter}) {
    for (const bool drop : {false, true}) {
      Particles p = slippingLayer(0.5, 0.0, 1.0);
      const std::vector<Real> a0(p.alpha().begin(), p.alpha().end());
      const std::vector<Vec3> v0(p.uk().begin(), p.uk().end()), u0(p.u().begin(), p.u().end());
      const std::vector<Real> a1 = p.transport(c, false, Real(1e-3), 0, drop);
      double slip = 0, moved = 0, mixture = 0;
      for (Index i = 0; i < p.size(); ++i) {
        Vec3 u{};
        for (Index k = 0; k < 2; ++k) {
          slip = std::max(slip, double(norm(p.uk()[2 * i + k] - p.u()[i])));
          moved = std::max(moved, std::abs(double(a1[2 * i + k]) - a0[2 * i + k]));
          u += p.uk()[2 * i + k] * a0[2 * i + k];
        }
        mixture = std::max(mixture, double(norm(u - u0[i])));
      }
      const std::string label =
          std::string(c == TransportCorrection::Lambda ? "lambda" : "limiter") + (drop ? ", drop" : ", keep");
      EXPECT_LT(moved, 1e-6) << label;  // the correction held every flux back
      if (drop) {
        EXPECT_LT(slip, 1e-6) << label;
        EXPECT_LT(mixture, 1e-6) << label;
      } else {
        EXPECT_TRUE(std::equal(v0.begin(), v0.end(), p.uk().begin())) << label;
        EXPECT_NEAR(slip, 1.0, 1e-6) << label;
      }
    }
  }
}

TEST(BlockedDrift, ADriftTheCorrectionLetsThroughStaysToTheBit) {
  // The same layer within a mixture of the same fractions above and below: it exchanges its
  // phases with its neighbours, no fraction goes negative, no pair is scaled.
  for (const TransportCorrection c : {TransportCorrection::Lambda, TransportCorrection::Limiter}) {
    Particles p = slippingLayer(0.5, 0.5, 0.5);
    const std::vector<Real> a0(p.alpha().begin(), p.alpha().end());
    const std::vector<Vec3> v0(p.uk().begin(), p.uk().end());
    const std::vector<Real> a1 = p.transport(c, false, Real(1e-3), 0, true);
    double moved = 0;
    for (std::size_t i = 0; i < a1.size(); ++i) moved = std::max(moved, std::abs(double(a1[i]) - a0[i]));
    EXPECT_GT(moved, 1e-3);  // phases moved
    EXPECT_TRUE(std::equal(v0.begin(), v0.end(), p.uk().begin()));
  }
}

TEST(BlockedDrift, AHalfBlockedLayerLosesItsSlipAtARateThatDoesNotDependOnTheStep) {
  // Pure phase 0 above, the same mixture below: the pairs above are held back, those below not.
  // The slip that stays after a step of 4 dt is that of four steps of dt (the same share held
  // back), strictly between 0 and 1, the same for both phases.
  double keep[2] = {0, 0};
  const Real dts[2] = {Real(1e-3), Real(4e-3)};
  for (int d = 0; d < 2; ++d) {
    Particles p = slippingLayer(0.5, 0.5, 1.0);
    p.transport(TransportCorrection::Limiter, false, dts[d], 0, true);
    double lowest = 1, highest = 0;
    for (Index i = 0; i < p.size(); ++i) {
      if (!inLayer(p, i)) continue;
      const double up = p.uk()[2 * i].y - p.u()[i].y, down = p.uk()[2 * i + 1].y - p.u()[i].y;
      EXPECT_NEAR(up, -down, 1e-6);
      lowest = std::min(lowest, up);
      highest = std::max(highest, up);
    }
    keep[d] = lowest;
    RecordProperty(d == 0 ? "slip_kept_dt" : "slip_kept_4dt", sci(lowest));
    EXPECT_GT(lowest, 0.0);
    EXPECT_LT(highest, 1.0);
  }
  EXPECT_LT(keep[0], 0.999);
  EXPECT_NEAR(keep[1], std::pow(keep[0], 4.0), 1e-4);
}
