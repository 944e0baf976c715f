// Whole simulations that must show the model's physics, at reduced sizes.

#include <gtest/gtest.h>

#include <algorithm>

#include "experiments/validation.hpp"
#include "io/simulation.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

const char* kTank = R"({
  "name": "rest",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"cfl": 0.5, "end": 1.0, "frame_rate": 20},
  "model": {"viscosity": 0.05, "drag": {"coefficient": 10, "integration": "explicit"}, "diffusion": 0},
  "domain": {"min": [0, 0, 0], "max": [0.12, 0.2, 0.12]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.12, 0.08, 0.12], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.12, 0.2, 0.12], "open": []} ]
})";

Scene tank(const std::vector<std::string>& overrides) {
  schema::Json doc = schema::Json::parse(kTank);
  for (const auto& o : overrides) applyOverride(doc, o);
  return readScene(doc, "tank");
}

struct Extremes {
  double maxSpeedLateHalf = 0, maxPressureLateHalf = 0, maxSpeedEnd = 0, maxDensityError = 0,
         maxAbsMeanDensityError = 0;
  std::vector<double> maxVolumeError;
};

Extremes runAndWatch(Simulation& sim, RunLimits limits = {}) {
  Extremes e;
  const double end = double(sim.totalSteps(limits)) * sim.solver().params().timeStep;
  const RunResult r = sim.run(limits, nullptr, nullptr, [&](const FrameRecord& f) {
    if (f.time > 0.5 * end) {
      e.maxSpeedLateHalf = std::max(e.maxSpeedLateHalf, f.maxSpeed);
      const auto p = sim.solver().store().get(sim.solver().fields().p);
      e.maxPressureLateHalf = std::max(e.maxPressureLateHalf, double(*std::max_element(p.begin(), p.end())));
    }
    e.maxSpeedEnd = f.maxSpeed;
    e.maxDensityError = std::max(e.maxDensityError, f.maxDensityError);
    e.maxAbsMeanDensityError = std::max(e.maxAbsMeanDensityError, std::abs(f.meanDensityError));
  });
  EXPECT_TRUE(r.completed) << r.failure;
  e.maxVolumeError = r.maxVolumeError;
  return e;
}

// Share of phase k's volume above height y (the y axis is up).
double volumeAbove(const MixtureSolver& s, Index k, double y) {
  const auto x = s.store().get(s.fields().x);
  const auto a = s.store().get(s.fields().alpha);
  const Index K = s.phases().count();
  double above = 0, total = 0;
  for (Index i = 0; i < s.particleCount(); ++i) {
    total += a[std::size_t(i) * K + k];
    if (x.y[i] > y) above += a[std::size_t(i) * K + k];
  }
  return above / total;
}

double rmsSpeed(const MixtureSolver& s) {
  const auto u = s.store().get(s.fields().u);
  double sum = 0;
  for (Index i = 0; i < s.particleCount(); ++i) sum += double(squaredNorm(u[i]));
  return std::sqrt(sum / double(s.particleCount()));
}

double medianHeight(const MixtureSolver& s) {
  const auto x = s.store().get(s.fields().x);
  std::vector<Real> y(x.y, x.y + x.size());
  std::nth_element(y.begin(), y.begin() + y.size() / 2, y.end());
  return y[y.size() / 2];
}

}  // namespace

class TankAtRest : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(TankAtRest, StaysAtRest) {
  Simulation sim(tank(GetParam()), "tank");
  const Vec3d c0 = diagnose(sim.solver()).centroid[0];
  const Extremes e = runAndWatch(sim);
  // Filled from wall to wall and started at its hydrostatic density, the fluid stays at rest,
  // edges and corners included: every particle slower than 0.05 m/s over [0.5, 1] s (measured
  // up to 0.036: the lattice's top layer settles into the one below), no pressure above
  // 2 rho g H (measured 0.57 of it). The first walls (pressure mirrored from each particle)
  // drove 0.135 m/s and 3.5 times this pressure at the edges of the floor (docs/validation.md).
  const double H = 0.08, rhoGH = 1000 * 9.81 * H;
  EXPECT_LT(e.maxSpeedLateHalf, 0.05);
  EXPECT_LT(e.maxPressureLateHalf, 2 * rhoGH);
  EXPECT_LT(rmsSpeed(sim.solver()), 0.01);
  EXPECT_LT(e.maxDensityError, 0.005);
  EXPECT_LT(e.maxAbsMeanDensityError, 0.03);
  const MixtureDiagnostics d = diagnose(sim.solver());
  EXPECT_LT(norm(d.centroid[0] - c0), 0.002);
  EXPECT_EQ(d.fluidCount, sim.solver().initialParticleCount());
  // Equal densities never slip: fractions stay as they were.
  const double a0 = sim.scene().fluid[0].fractions[0];
  EXPECT_NEAR(d.minAlpha[0], a0, 1e-5);
  EXPECT_NEAR(d.volume[0] / (d.volume[0] + d.volume[1]), a0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Drag, TankAtRest,
                         ::testing::Values(std::vector<std::string>{"model.drag.integration=explicit"},
                                           std::vector<std::string>{"model.drag.integration=implicit"},
                                           std::vector<std::string>{"fluid[0].fractions=[1,0]"},
                                           std::vector<std::string>{"model.drag.integration=implicit",
                                                                    "model.drag.coefficient=1e6"}));

TEST(Stratification, HeavyUnderLightStaysStratifiedAndPurifies) {
  // Two slightly mixed layers: 10% light in the heavy bottom layer, 10% heavy in the light top.
  Simulation sim(tank({"phases[0].density=500", "fluid[0].max=[0.12,0.04,0.12]", "fluid[0].fractions=[0.1,0.9]",
                       R"(fluid[1]={"type":"box","min":[0,0.04,0],"max":[0.12,0.08,0.12],"fractions":[0.9,0.1]})",
                       "time.end=0.6"}),
                 "layers");
  const double lightBelowBefore = 1 - volumeAbove(sim.solver(), 0, 0.04);
  const Extremes e = runAndWatch(sim);
  const MixtureDiagnostics d = diagnose(sim.solver());
  EXPECT_GT(d.centroid[0].y - d.centroid[1].y, 0.03);
  // Light phase has left the bottom layer rather than the reverse.
  const double lightBelowAfter = 1 - volumeAbove(sim.solver(), 0, 0.04);
  EXPECT_LT(lightBelowAfter, 0.5 * lightBelowBefore);
  for (double err : e.maxVolumeError) EXPECT_LT(err, 1e-4);
}

TEST(Unmixing, TheSmallSceneSeparatesLightAboveHeavy) {
  Scene scene = test::sceneFile("scenes/unmixing_small.json", {"time.end=0.6"});
  Simulation sim(scene, "unmixing_small");
  const Extremes e = runAndWatch(sim);
  const Separation d = measureSeparation(sim.solver());
  // Light phase 0, heavy phase 1: centroids apart by several particle spacings ...
  EXPECT_GT(d.centroidGap, 0.04);
  // ... nearly all light volume above the heavy centroid, and most of it in the upper half.
  EXPECT_GT(d.lightAboveHeavy, 0.95);
  EXPECT_GT(volumeAbove(sim.solver(), 0, medianHeight(sim.solver())), 0.9);
  for (double err : e.maxVolumeError) EXPECT_LT(err, 1e-4);
}

TEST(Unmixing, TheSmallSceneSeparatesUnderDfsphToo) {
  Scene scene = test::sceneFile("scenes/unmixing_small.json",
                                {"time.end=0.6", "model.pressure=dfsph", "time.cfl=null", "time.step=0.002"});
  Simulation sim(scene, "unmixing_small");
  const Extremes e = runAndWatch(sim);
  const Separation d = measureSeparation(sim.solver());
  RecordProperty("centroid_gap_m", std::to_string(d.centroidGap));
  RecordProperty("light_above_heavy", std::to_string(d.lightAboveHeavy));
  EXPECT_GT(d.centroidGap, 0.04);
  EXPECT_GT(d.lightAboveHeavy, 0.95);
  EXPECT_GT(volumeAbove(sim.solver(), 0, medianHeight(sim.solver())), 0.9);
  for (double err : e.maxVolumeError) EXPECT_LT(err, 1e-4);
}

TEST(Unmixing, TheSmallSceneThrowsNoSprayAndSeparatesAsTheFirstWallsDid) {
  // The first round's walls threw 105 g of fluid above 0.35 m by 0.4 s, from jets at the
  // tank's edges, and separated at 0.218 s (docs/validation.md, walls).
  Simulation sim(test::sceneFile("scenes/unmixing_small.json", {}), "unmixing_small");
  const UnmixingStart u = measureUnmixingStart(sim.solver(), 0.35);
  RecordProperty("spray_g", std::to_string(1000 * u.sprayMass));
  RecordProperty("separation_s", std::to_string(u.separationTime));
  EXPECT_LT(u.sprayMass, 0.005);
  EXPECT_NEAR(u.separationTime, 0.218, 0.1 * 0.218);
}

TEST(Unmixing, TheDynamicModelSeparatesSoonerThanTheEquilibriumModel) {
  // The time at which 95 % of the light phase's volume lies above the heavy phase's centroid,
  // sampled every 20 steps (4.4 ms): the paper's Fig. 9 comparison (C_m = 0.05), reduced.
  auto separationTime = [](const std::string& model) {
    Simulation sim(test::sceneFile("scenes/unmixing_small.json", {"model.type=" + model}), "unmixing_small");
    MixtureSolver& s = sim.solver();
    for (int step = 1; s.time() < 0.6; ++step) {
      s.step();
      if (step % 20 == 0 && measureSeparation(s).lightAboveHeavy >= 0.95) return s.time();
    }
    return 1e9;
  };
  const double dynamic = separationTime("dynamic"), equilibrium = separationTime("equilibrium");
  RecordProperty("dynamic_s", std::to_string(dynamic));
  RecordProperty("equilibrium_s", std::to_string(equilibrium));
  EXPECT_LT(dynamic, 0.4);
  EXPECT_LT(dynamic, equilibrium - 0.01) << "dynamic " << dynamic << " s, equilibrium " << equilibrium << " s";
}

TEST(DamBreak, VolumeErrorOrdersTheCorrectionsLambdaBelowOldBelowNone) {
  auto run = [](const std::string& mode) {
    Scene scene =
        test::sceneFile("scenes/transport_small.json", {"time.end=0.5", "model.transport.correction=" + mode});
    Simulation sim(scene, "transport_small");
    double minPredicted = 1;
    const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
      for (double a : f.minAlpha) minPredicted = std::min(minPredicted, a);
    });
    EXPECT_TRUE(r.completed) << r.failure;
    const MixtureDiagnostics d = diagnose(sim.solver());
    for (double a : d.minAlpha) EXPECT_GE(a, 0.0);
    return std::make_pair(*std::max_element(r.maxVolumeError.begin(), r.maxVolumeError.end()), minPredicted);
  };
  const auto [lambdaError, lambdaMin] = run("lambda");
  const auto [oldError, oldMin] = run("old");
  const auto [noneError, noneMin] = run("none");
  (void)oldMin;
  EXPECT_LT(lambdaError, 1e-4);
  EXPECT_GT(lambdaMin, -1e-4);  // the clamp after the correction removes next to nothing
  EXPECT_GT(oldError, lambdaError);
  EXPECT_GT(noneError, oldError);
  EXPECT_GT(noneError, 1e-3);
  EXPECT_GT(noneError, 100 * lambdaError);
  EXPECT_LT(noneMin, -1e-3);
}
