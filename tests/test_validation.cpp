// The model against analytic results, at the reduced sizes of `mixsph experiment --quick`
// (docs/validation.md shows the full-size runs).

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>

#include "experiments/validation.hpp"

using namespace mixsph;

namespace {
std::string paramName(const ::testing::TestParamInfo<DragIntegration>& p) {
  std::string name = integrationName(p.param);
  name[0] = char(std::toupper(name[0]));
  return name;
}
}  // namespace

class TerminalDriftTest : public ::testing::TestWithParam<DragIntegration> {};

TEST_P(TerminalDriftTest, EachOfThreePhasesDriftsAtTheAnalyticVelocity) {
  const TerminalDrift r = measureTerminalDrift(GetParam(), true);
  ASSERT_EQ(r.measured.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_GT(std::abs(r.expected[k]), 1e-3) << "phase " << k;  // a drift worth measuring
    EXPECT_NEAR(r.measured[k] / r.expected[k], 1.0, 0.05) << "phase " << k << " (density " << r.density[k] << ")";
  }
}
INSTANTIATE_TEST_SUITE_P(Drag, TerminalDriftTest,
                         ::testing::Values(DragIntegration::Explicit, DragIntegration::Implicit), paramName);

TEST(TerminalDrift, TheEquilibriumModelAtSeparationOneOverKdDriftsAsTheDynamicOne) {
  // C_m = 1 / k_d = 0.005 s: the equilibrium drift of a column at rest is the dynamic model's
  // terminal drift (SPEC section 6).
  const TerminalDrift r = measureTerminalDrift(DragIntegration::Implicit, true, {}, MixtureModel::Equilibrium);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(r.measured[k] / r.expected[k], 1.0, 0.05) << "phase " << k;
}

class DragRelaxationTest : public ::testing::TestWithParam<DragIntegration> {};

TEST_P(DragRelaxationTest, SlipDecaysAtTheAnalyticRateAndMomentumIsKept) {
  const DragRelaxation r = measureDragRelaxation(GetParam(), true);
  EXPECT_NEAR(r.fittedRate / r.analyticRate, 1.0, 0.05);
  EXPECT_NEAR(r.measuredStepFactor, r.stepFactor, 1e-4 * (1 - r.stepFactor) + 1e-6);
  EXPECT_LT(r.maxStepMomentumError, 1e-7);
  EXPECT_LT(r.maxMomentumError, 2e-6);
}
INSTANTIATE_TEST_SUITE_P(Drag, DragRelaxationTest,
                         ::testing::Values(DragIntegration::Explicit, DragIntegration::Implicit), paramName);

TEST(Hydrostatic, OneLayerPressureFollowsTheWeightAndFractionsStay) {
  const Hydrostatic r = measureHydrostatic(false, true);
  EXPECT_LT(r.maxRelativeError, 0.05);
  EXPECT_LT(r.maxAlphaChange, 1e-6);
  EXPECT_LT(std::abs(r.meanDensityError), 0.01);
}

TEST(Hydrostatic, TwoLayersPressureFollowsTheWeightAndFractionsStay) {
  const Hydrostatic r = measureHydrostatic(true, true);
  EXPECT_LT(r.maxRelativeError, 0.05);
  EXPECT_LT(r.maxAlphaChange, 1e-6);
}
