// The incompressible pressure solves (model.pressure = "dfsph", mixture/incompressible_step.cpp)
// against the analytic checks WCSPH passes and the dam break's density and volume errors (the
// tank at rest is in test_walls.cpp, with WCSPH's).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "experiments/validation.hpp"
#include "test_support.hpp"

namespace mixsph {
namespace {

// DFSPH with a largest step of 1 ms (ten times the columns' WCSPH step) for the columns of the
// validation experiments, which give time.step.
const std::vector<std::string> kDfsph{"model.pressure=dfsph", "time.step=0.001"};

// The pressure of a column follows its weight once the density solve is converged to 1e-5: at
// the default 1e-4 the solve stops where the mean compression is small enough, and in this
// narrow column (four particles between the walls' supports) the pressure at the floor then
// read 0.55 to 0.8 of rho g H while the fluid stayed at rest (docs/performance.md, DFSPH).
const std::vector<std::string> kConverged{"model.pressure=dfsph", "time.step=0.001",
                                          "model.incompressible.density_tolerance=1e-5"};

TEST(Incompressible, OneLayerPressureFollowsTheWeightAndFractionsStay) {
  const Hydrostatic r = measureHydrostatic(false, true, {}, kConverged);
  RecordProperty("max_relative_error", std::to_string(r.maxRelativeError));
  EXPECT_LT(r.maxRelativeError, 0.05);
  EXPECT_LT(r.maxAlphaChange, 1e-6);
}

TEST(Incompressible, TwoLayersPressureFollowsTheWeightAndFractionsStay) {
  const Hydrostatic r = measureHydrostatic(true, true, {}, kConverged);
  RecordProperty("max_relative_error", std::to_string(r.maxRelativeError));
  EXPECT_LT(r.maxRelativeError, 0.05);
  EXPECT_LT(r.maxAlphaChange, 1e-6);
}

TEST(Incompressible, ThreePhasesReachTheirTerminalDrift) {
  const TerminalDrift r = measureTerminalDrift(DragIntegration::Implicit, true, {}, MixtureModel::Dynamic, kDfsph);
  for (std::size_t k = 0; k < 3; ++k) {
    RecordProperty("measured_over_expected_" + std::to_string(k), std::to_string(r.measured[k] / r.expected[k]));
    EXPECT_NEAR(r.measured[k] / r.expected[k], 1.0, 0.05) << "phase " << k;
  }
}

TEST(Incompressible, TheEquilibriumModelDriftsAsTheDynamicOne) {
  // The equilibrium model keeps the viscous force apart for its drift, which reads the whole
  // acceleration, the divergence solve's impulse with it (11.5 % too fast while that was left
  // out); the dynamic model applies both to the phases before the density solve.
  const TerminalDrift r =
      measureTerminalDrift(DragIntegration::Implicit, true, {}, MixtureModel::Equilibrium, kDfsph);
  for (std::size_t k = 0; k < 3; ++k) {
    RecordProperty("measured_over_expected_" + std::to_string(k), std::to_string(r.measured[k] / r.expected[k]));
    EXPECT_NEAR(r.measured[k] / r.expected[k], 1.0, 0.05) << "phase " << k;
  }
}

TEST(Incompressible, SlipDecaysAtTheAnalyticRateAndMomentumIsKept) {
  // The free cube of WCSPH's check at its step: the drag's factor per step is the measure.
  // (One part per step: the factor is the step's.)
  const DragRelaxation r =
      measureDragRelaxation(DragIntegration::Explicit, true, {}, {"model.pressure=dfsph", "time.step=1e-4"});
  EXPECT_EQ(r.parts, r.steps);
  EXPECT_NEAR(r.fittedRate / r.analyticRate, 1.0, 0.05);
  EXPECT_NEAR(r.measuredStepFactor, r.stepFactor, 1e-4 * (1 - r.stepFactor) + 1e-6);
  EXPECT_LT(r.maxMomentumError, 2e-6);
}

struct DamBreak {
  double meanCompression = 0, maxVolumeError = 0;
  std::uint64_t parts = 0;
  double densityEvaluationsPerPart = 0;
};

// transport_small.json's first `end` seconds under DFSPH with a largest step of 2 ms (or `step`): the mean
// compression, mean max(0, rho / rho_m - 1) over the particles and the steps, and the largest
// volume error of a phase.
DamBreak runDamBreak(double end, ExecutionPolicy policy = {}, const std::string& extra = "",
                     const std::string& step = "time.step=0.002") {
  std::vector<std::string> overrides{"model.pressure=dfsph", "time.cfl=null", step, "time.end=" + std::to_string(end)};
  if (!extra.empty()) overrides.push_back(extra);
  Simulation sim(test::sceneFile("scenes/transport_small.json", overrides), "transport_small", policy);
  MixtureSolver& s = sim.solver();
  DamBreak r;
  std::vector<double> v0(s.phases().count(), 0.0);
  const auto volumes = [&](std::vector<double>& v) {
    const auto alpha = s.store().get(s.fields().alpha);
    std::fill(v.begin(), v.end(), 0.0);
    for (Index i = 0; i < s.particleCount(); ++i)
      for (Index k = 0; k < s.phases().count(); ++k) v[k] += alpha[std::size_t(i) * s.phases().count() + k];
  };
  volumes(v0);
  std::vector<double> v(v0.size());
  const PressureReport before = s.lastPressure();
  while (s.time() < end - 1e-9) {
    s.step();
    volumes(v);
    for (std::size_t k = 0; k < v.size(); ++k)
      r.maxVolumeError = std::max(r.maxVolumeError, std::abs(v[k] / v0[k] - 1));
  }
  // The compression the solver measures at the start of each part, from the density estimate.
  const PressureReport& after = s.lastPressure();
  r.parts = after.parts - before.parts;
  r.meanCompression = (after.compressionSum - before.compressionSum) / double(r.parts);
  r.densityEvaluationsPerPart =
      double(after.densityIterationsTotal - before.densityIterationsTotal) / double(r.parts);
  return r;
}

TEST(Incompressible, TheDamBreakKeepsItsDensityAndEveryPhaseItsVolume) {
  const DamBreak r = runDamBreak(0.6);
  RecordProperty("mean_compression", std::to_string(r.meanCompression));
  std::ostringstream volume;
  volume << r.maxVolumeError;
  RecordProperty("max_volume_error", volume.str());
  RecordProperty("parts", std::to_string(r.parts));
  EXPECT_LT(r.meanCompression, 1e-3);  // the issue's 0.1 %
  EXPECT_LT(r.maxVolumeError, 1e-4);
  // WCSPH's acoustic step is 0.18 ms here (3,300 steps in 0.6 s); the velocities allow fewer parts.
  EXPECT_LT(r.parts, 1500u);
}

// In the collapse the pressure of whole regions is missing at the start of a part, which the
// relaxed Jacobi removes by about 1 % an evaluation: transport_small.json's first 0.2 s took 14.3
// density evaluations per part with it alone and 7.4 with the Chebyshev semi-iteration, at the
// same mean compression (1.25e-4 and 1.20e-4).
TEST(Incompressible, TheChebyshevSemiIterationHalvesTheEvaluationsOfTheCollapse) {
  const DamBreak jacobi = runDamBreak(0.2, {}, "model.incompressible.chebyshev=0");
  const DamBreak chebyshev = runDamBreak(0.2);
  RecordProperty("evaluations_per_part_jacobi", std::to_string(jacobi.densityEvaluationsPerPart));
  RecordProperty("evaluations_per_part_chebyshev", std::to_string(chebyshev.densityEvaluationsPerPart));
  EXPECT_GT(jacobi.densityEvaluationsPerPart, 10.0);
  EXPECT_LT(chebyshev.densityEvaluationsPerPart, 0.6 * jacobi.densityEvaluationsPerPart);
  EXPECT_LT(chebyshev.meanCompression, 1.1 * jacobi.meanCompression);
  EXPECT_LT(chebyshev.maxVolumeError, 1e-4);
}

// A step of a frame (40 ms) with parts of at most 2 ms: the parts end on the step once a frame
// instead of every 2 ms, so each is nearly as long as the velocities allow (transport_small.json's
// collapse, its first 0.2 s).
TEST(Incompressible, AFramesStepTakesPartsNoLongerThanMaxPartAndFewerOfThem) {
  const std::string frame = "model.incompressible.max_part=0.002";
  Simulation sim(test::sceneFile("scenes/transport_small.json",
                                 {"model.pressure=dfsph", "time.cfl=null", "time.step=0.04", frame, "time.end=0.2"}),
                 "transport_small");
  sim.solver().step();
  // At rest the velocities allow the whole step: max_part alone divides it.
  EXPECT_EQ(sim.solver().lastPressure().substeps, 20);
  const DamBreak windows = runDamBreak(0.2);
  const DamBreak frames = runDamBreak(0.2, {}, frame, "time.step=0.04");
  RecordProperty("parts_in_2ms_steps", std::to_string(windows.parts));
  RecordProperty("parts_in_40ms_steps", std::to_string(frames.parts));
  EXPECT_LT(double(frames.parts), 0.95 * double(windows.parts));
  EXPECT_LT(frames.meanCompression, 1e-3);
  EXPECT_LT(frames.maxVolumeError, 1e-4);
}

// Each part is counted by the bound that set its length, and the counts add up to the parts.
// transport_small.json in steps of a frame with parts of at most 2 ms: at rest max_part divides
// the step; as the column collapses the mixture's speed sets the parts; with the drift CFL made 40
// times as strict (0.05 s a part), the phases' drift against the mixture sets them.
TEST(Incompressible, EachPartIsCountedByTheBoundThatSetIt) {
  auto run = [](const std::string& driftCfl) {
    Simulation sim(
        test::sceneFile("scenes/transport_small.json", {"model.pressure=dfsph", "time.cfl=null", "time.step=0.04",
                                                        "model.incompressible.max_part=0.002", driftCfl, "time.end=1"}),
        "transport_small");
    MixtureSolver& s = sim.solver();
    std::vector<PressureReport> reports;
    while (s.time() < 0.24 - 1e-9) {
      s.step();
      reports.push_back(s.lastPressure());
    }
    return reports;
  };
  auto count = [](const PressureReport& r, PartBound b) { return r.partsSetBy[std::size_t(b)]; };
  auto total = [](const PressureReport& r) {
    std::uint64_t sum = 0;
    for (std::uint64_t c : r.partsSetBy) sum += c;
    return sum;
  };
  const std::vector<PressureReport> usual = run("model.incompressible.drift_cfl=2");
  // The first step, at rest: max_part alone, the step's last part too.
  EXPECT_EQ(usual.front().parts, 20u);
  EXPECT_EQ(count(usual.front(), PartBound::MaxPart), 20u);
  // From 0.12 s, the collapse's speed.
  const PressureReport &early = usual[2], &late = usual.back();
  EXPECT_EQ(total(late), late.parts);
  const std::uint64_t parts = late.parts - early.parts;
  const std::uint64_t byVelocity = count(late, PartBound::Velocity) - count(early, PartBound::Velocity);
  RecordProperty("parts_from_0.12_s", std::to_string(parts));
  RecordProperty("parts_set_by_velocity", std::to_string(byVelocity));
  EXPECT_GT(byVelocity, parts * 3 / 4);
  EXPECT_EQ(count(late, PartBound::Viscosity), 0u);  // the dynamic model sub-steps its viscosity
  EXPECT_EQ(count(late, PartBound::Step), 0u);

  const PressureReport strict = run("model.incompressible.drift_cfl=0.05").back();
  EXPECT_EQ(total(strict), strict.parts);
  RecordProperty("strict_parts", std::to_string(strict.parts));
  RecordProperty("strict_parts_set_by_drift", std::to_string(count(strict, PartBound::Drift)));
  EXPECT_GT(count(strict, PartBound::Drift), strict.parts / 2);
  EXPECT_GT(count(strict, PartBound::Drift), 10 * count(late, PartBound::Drift) + 10);
}

TEST(Incompressible, TheRunIsTheSameWhateverTheThreadCount) {
  auto state = [](int threads) {
    Simulation sim(test::sceneFile("scenes/transport_small.json",
                                   {"model.pressure=dfsph", "time.cfl=null", "time.step=0.002", "time.end=0.1"}),
                   "transport_small", ExecutionPolicy{threads});
    MixtureSolver& s = sim.solver();
    for (int n = 0; n < 20; ++n) s.step();
    const auto x = s.store().get(s.fields().x);
    const auto p = s.store().get(s.fields().p);
    std::vector<float> out;
    for (Index i = 0; i < s.particleCount(); ++i) out.insert(out.end(), {x.x[i], x.y[i], x.z[i], p[i]});
    return out;
  };
  EXPECT_EQ(state(1), state(3));
}

TEST(Incompressible, ARunResumedFromItsStateGoesOnBitForBit) {
  // The solves start from the last step's pressures, scaled by the last part's step: both are
  // part of the state.
  const std::vector<std::string> set{"model.pressure=dfsph", "time.cfl=null", "time.step=0.002", "time.end=0.5"};
  Simulation a(test::sceneFile("scenes/transport_small.json", set), "transport_small");
  Simulation b(test::sceneFile("scenes/transport_small.json", set), "transport_small");
  // 0.3 s: in the splash, where a step is taken in two or three parts.
  for (int n = 0; n < 150; ++n) a.solver().step();
  ASSERT_GT(a.solver().lastPressure().substeps, 1);
  ByteWriter out;
  a.solver().saveState(out);
  ByteReader in(out.bytes());
  b.solver().loadState(in);
  for (int n = 0; n < 10; ++n) {
    a.solver().step();
    b.solver().step();
  }
  const auto xa = a.solver().store().get(a.solver().fields().x);
  const auto xb = b.solver().store().get(b.solver().fields().x);
  ASSERT_EQ(a.solver().particleCount(), b.solver().particleCount());
  for (Index i = 0; i < a.solver().particleCount(); ++i) ASSERT_EQ(xa[i], xb[i]) << "particle " << i;
}

TEST(Incompressible, TheAcousticStepIsRefused) {
  const std::string message = test::inputErrorOf(R"({
    "name": "s",
    "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 500} ],
    "particles": {"spacing": 0.02},
    "time": {"cfl": 0.9, "end": 0.1},
    "model": {"pressure": "dfsph"},
    "domain": {"min": [0, 0, 0], "max": [0.2, 0.2, 0.2]},
    "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.1, 0.1], "fractions": [1, 0]} ]
  })");
  EXPECT_NE(message.find("time.cfl"), std::string::npos) << message;
}

}  // namespace
}  // namespace mixsph
