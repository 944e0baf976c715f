// Inter-phase drag (Eq. 3, 16) on an isolated particle: no neighbours, no gravity, so the
// shared forces vanish and only the drag acts on an initial slip between the phases.

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "mixture/phase_velocities.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

std::unique_ptr<MixtureSolver> slippingParticle(DragIntegration integration, double kd, double dt,
                                                std::vector<double> alpha, std::vector<double> rho,
                                                std::vector<Vec3> u) {
  SolverParams p;
  p.spacing = 0.01;
  p.timeStep = dt;
  p.gravity = {0, 0, 0};
  p.drag = {kd, integration};
  InitialFluid fluid;
  fluid.x.emplace_back();
  fluid.u.emplace_back();
  for (double a : alpha) fluid.alpha.push_back(Real(a));
  std::vector<Phase> phases;
  for (std::size_t k = 0; k < rho.size(); ++k) phases.push_back({std::string(1, char('a' + k)), rho[k], {}});
  auto s = test::freeParticles(p, phases, fluid);
  auto uk = s->mutableStore().get(s->fields().uk);
  for (std::size_t k = 0; k < u.size(); ++k) uk[k] = u[k];
  return s;
}

Vec3 phaseVelocity(const MixtureSolver& s, Index k) {
  return s.store().get(s.fields().uk)[k];
}

}  // namespace

TEST(Drag, ExplicitRelaxesTheSlipByTheExactPerStepFactor) {
  const double kd = 10, dt = 1e-3, a1 = 0.3, a2 = 0.7, r1 = 500, r2 = 1000;
  auto s = slippingParticle(DragIntegration::Explicit, kd, dt, {a1, a2}, {r1, r2},
                            {Vec3(Real(1), Real(0.5), 0), Vec3(0, 0, Real(-0.2))});
  const double rhoM = a1 * r1 + a2 * r2;
  const double factor = 1 - kd * dt * rhoM * (a2 / r1 + a1 / r2);
  const Vec3d p0 = test::phaseMomentum(*s);
  for (int n = 0; n < 20; ++n) {
    const Vec3d before = Vec3d(phaseVelocity(*s, 0) - phaseVelocity(*s, 1));
    s->step();
    const Vec3d after = Vec3d(phaseVelocity(*s, 0) - phaseVelocity(*s, 1));
    EXPECT_NEAR(after.x, factor * before.x, 1e-6);
    EXPECT_NEAR(after.y, factor * before.y, 1e-6);
    EXPECT_NEAR(after.z, factor * before.z, 1e-6);
  }
  const Vec3d p1 = test::phaseMomentum(*s);
  EXPECT_NEAR(p1.x, p0.x, 1e-6 * norm(p0));
  EXPECT_NEAR(p1.y, p0.y, 1e-6 * norm(p0));
  EXPECT_NEAR(p1.z, p0.z, 1e-6 * norm(p0));
}

TEST(Drag, SlipDecaysAtTheAnalyticRate) {
  // Over t = 0.1 s with small steps both integrations follow exp(-k_d rho_m (a2/r1 + a1/r2) t).
  const double kd = 10, dt = 1e-4, a1 = 0.5, a2 = 0.5, r1 = 500, r2 = 1000;
  const double rate = kd * (a1 * r1 + a2 * r2) * (a2 / r1 + a1 / r2);
  for (DragIntegration integration : {DragIntegration::Explicit, DragIntegration::Implicit}) {
    auto s = slippingParticle(integration, kd, dt, {a1, a2}, {r1, r2}, {Vec3(Real(1), 0, 0), Vec3{}});
    for (int n = 0; n < 1000; ++n) s->step();
    const double slip = phaseVelocity(*s, 0).x - phaseVelocity(*s, 1).x;
    EXPECT_NEAR(slip, std::exp(-rate * 0.1), 0.005 * std::exp(-rate * 0.1));
  }
}

TEST(Drag, ImplicitIsStableAtHugeDragWhereExplicitDiverges) {
  const double kd = 1e6, dt = 1e-4, a1 = 0.5, a2 = 0.5, r1 = 500, r2 = 1000;
  {
    auto s = slippingParticle(DragIntegration::Explicit, kd, dt, {a1, a2}, {r1, r2}, {Vec3(Real(1), 0, 0), Vec3{}});
    // The per-step factor is about -111: the slip explodes and the solver reports it.
    EXPECT_THROW(for (int n = 0; n < 10; ++n) s->step(), BlowUpError);
  }
  auto s = slippingParticle(DragIntegration::Implicit, kd, dt, {a1, a2}, {r1, r2}, {Vec3(Real(1), 0, 0), Vec3{}});
  const Vec3d p0 = test::phaseMomentum(*s);
  const double rhoM = a1 * r1 + a2 * r2;
  const double factor = 1 / (1 + kd * dt * rhoM * (a2 / r1 + a1 / r2));
  double slip = 1;
  for (int n = 0; n < 5; ++n) {
    s->step();
    const double now = phaseVelocity(*s, 0).x - phaseVelocity(*s, 1).x;
    EXPECT_GE(now, 0.0);
    EXPECT_LE(now, slip);  // monotone decay (down to float resolution after a few steps)
    EXPECT_NEAR(now, factor * slip, 1e-6);
    slip = now;
  }
  EXPECT_NEAR(test::phaseMomentum(*s).x, p0.x, 1e-5 * std::abs(p0.x));
  // Both phases end at the momentum-weighted velocity sum alpha rho u / rho_m.
  EXPECT_NEAR(phaseVelocity(*s, 0).x, p0.x / (rhoM * 1e-6), 1e-4);
}

TEST(Drag, ThreePhasesKeepMomentumWithBothIntegrations) {
  for (DragIntegration integration : {DragIntegration::Explicit, DragIntegration::Implicit}) {
    auto s = slippingParticle(integration, 50, 1e-4, {0.2, 0.3, 0.5}, {10, 800, 1200},
                              {Vec3(Real(2), 0, 0), Vec3(0, Real(-1), 0), Vec3(0, 0, Real(0.5))});
    const Vec3d p0 = test::phaseMomentum(*s);
    for (int n = 0; n < 200; ++n) s->step();
    const Vec3d p1 = test::phaseMomentum(*s);
    EXPECT_NEAR(p1.x, p0.x, 1e-5 * norm(p0));
    EXPECT_NEAR(p1.y, p0.y, 1e-5 * norm(p0));
    EXPECT_NEAR(p1.z, p0.z, 1e-5 * norm(p0));
    // The slips have relaxed towards zero.
    const Vec3 u0 = phaseVelocity(*s, 0), u2 = phaseVelocity(*s, 2);
    EXPECT_LT(norm(u0 - u2), Real(0.5) * Real(std::sqrt(4.25)));
  }
}

TEST(Drag, ClosedFormMatchesBackwardEulerDefinition) {
  // u_k = u*_k - beta_k (u_k - u_m) with u_m = sum alpha_k u_k, checked on the result.
  const Real alpha[3] = {Real(0.2), Real(0.3), Real(0.5)}, rhoK[3] = {Real(10), Real(800), Real(1200)};
  const Vec3 star[3] = {Vec3(Real(2), 0, 0), Vec3(0, Real(-1), 0), Vec3(0, 0, Real(0.5))};
  Vec3 u[3] = {star[0], star[1], star[2]};
  const Real kdDt = Real(5), rhoM = Real(0.2 * 10 + 0.3 * 800 + 0.5 * 1200);
  const Vec3 um = applyDrag(DragIntegration::Implicit, 3, alpha, rhoK, kdDt, rhoM, u);
  for (int k = 0; k < 3; ++k) {
    const Real beta = kdDt * rhoM / rhoK[k];
    const Vec3 residual = u[k] - star[k] + (u[k] - um) * beta;
    EXPECT_LT(norm(residual), Real(1e-3)) << k;
  }
}
