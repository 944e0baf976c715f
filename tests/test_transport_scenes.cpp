// The outflow limiter in whole runs: a three-phase, diffusive dam break keeps every phase's
// volume to 1e-6 with no fraction below -1e-6 before the clamp, where two rounds of the lambda
// correction lose volume; runs with the limiter and with carry_momentum are the same on one
// thread and two, bit for bit.
//
// drop_blocked_drift in transport_small.json: the settled tank throws no drops, the separation
// under WCSPH and DFSPH is the same with it, and it gives the same bits on one thread and two.
//
// Built twice: reduced here (labels physics), and at full length (20,000 steps, minutes; label
// slow) with MIXSPH_FULL_LENGTH.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "io/ply_writer.hpp"
#include "io/simulation.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

// scenes/transport_three_phases.json, the three-phase row of `mixsph experiment correction`:
// densities 600, 1000 and 1400 kg/m^3, a third each, k_d = 1, C_d = 0.0005, 3,600 particles,
// 20,000 steps of 0.1 ms.

// Reduced: 1,000 particles at s = 0.02 to 0.5 s (the collapse and the first impact on the far wall).
#ifdef MIXSPH_FULL_LENGTH
const std::vector<std::string> kSize{};
#else
const std::vector<std::string> kSize{"particles.spacing=0.02", "fluid[0].max=[0.2,0.2,0.2]",
                                     "domain.max=[0.52,0.4,0.2]", "walls[0].max=[0.52,0.4,0.2]", "time.end=0.5"};
#endif

Scene threePhases(const std::string& correction, const std::string& more = {}) {
  std::vector<std::string> set = kSize;
  set.insert(set.end(), {"model.transport.correction=" + correction, "output.formats=[]"});
  if (!more.empty()) set.push_back(more);
  return test::sceneFile("scenes/transport_three_phases.json", set);
}

std::string sci(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

struct Outcome {
  double volumeError = 0, minPredicted = 1;
};
Outcome run(const Scene& scene) {
  Simulation sim(scene, "transport_three_phases");
  Outcome o;
  const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
    for (double a : f.minAlpha) o.minPredicted = std::min(o.minPredicted, a);
  });
  EXPECT_TRUE(r.completed) << r.failure;
  o.volumeError = *std::max_element(r.maxVolumeError.begin(), r.maxVolumeError.end());
  return o;
}

// The limiter within 1e-6 where two rounds of lambda lose volume.
void expectTheLimiterKeepsEveryPhase() {
  const Outcome limiter = run(threePhases("limiter"));
  ::testing::Test::RecordProperty("limiter_volume_error", sci(limiter.volumeError));
  ::testing::Test::RecordProperty("limiter_min_alpha", sci(limiter.minPredicted));
  EXPECT_LE(limiter.volumeError, 1e-6);
  EXPECT_GE(limiter.minPredicted, -1e-6);
  // The scene is a test: two rounds of the paper's correction, which corrects every negative
  // however small (negative_tolerance 0), leave negatives for the clamp.
  const Outcome paper = run(threePhases("lambda", "model.transport.negative_tolerance=0"));
  ::testing::Test::RecordProperty("paper_lambda_volume_error", sci(paper.volumeError));
  ::testing::Test::RecordProperty("paper_lambda_min_alpha", sci(paper.minPredicted));
  EXPECT_GT(paper.volumeError, 10 * std::max(limiter.volumeError, 1e-7));
  EXPECT_LT(paper.minPredicted, -1e-5);
  // So do they with the default tolerance (after a round, what is within 1e-9 of zero goes to
  // the clamp). Volume lost: at reduced size 1.6e-6 against 9.6e-6 without the tolerance (the
  // lowest fraction -3.0e-5 against -1.2e-4; main's code before the change: 2.5e-5 and -2.4e-4),
  // at full length 1.2e-2 against 9.5e-3. With three phases neither is a remedy, the limiter is.
  const Outcome lambda = run(threePhases("lambda"));
  ::testing::Test::RecordProperty("lambda_volume_error", sci(lambda.volumeError));
  ::testing::Test::RecordProperty("lambda_min_alpha", sci(lambda.minPredicted));
  EXPECT_LT(lambda.minPredicted, -1e-6);
}

}  // namespace

#ifdef MIXSPH_FULL_LENGTH
// Named apart from the reduced test, so that ctest tells the two (and their labels) apart.
TEST(ThreePhaseDamBreak, AtFullLengthTheLimiterKeepsEveryPhaseToOneInAMillion) {
  expectTheLimiterKeepsEveryPhase();
}
#else
TEST(ThreePhaseDamBreak, TheLimiterKeepsEveryPhaseToOneInAMillion) {
  expectTheLimiterKeepsEveryPhase();
}

TEST(ThreePhaseDamBreak, LimiterAndCarriedMomentumGiveTheSameBitsOnOneAndTwoThreads) {
  for (const bool carry : {false, true}) {
    Scene scene = threePhases("limiter");
    scene.solver.transport.carryMomentum = carry;
    std::string frames[2];
    for (int t = 0; t < 2; ++t) {
      Simulation sim(scene, "transport_three_phases", ExecutionPolicy{t + 1});
      for (int n = 0; n < 100; ++n) sim.solver().step();
      frames[t] = encodePly(sim.solver());
    }
    EXPECT_TRUE(frames[0] == frames[1]) << "carry_momentum " << carry;
  }
}

// transport_small.json (11K particles, k_d = 0.01, lambda). From 1.6 s on the tank sloshes in a
// layer 4 cm deep. Without the decay, particles mixed at the interface of the separated
// layers, at rest, hold phase velocities that buoyancy raises step after step against the weak
// drag while the correction holds their fluxes back; when one loses its heavy phase it leaves
// at its light phase's velocity. Measured (DFSPH, whole): the fastest particle of those frames
// 3.0 m/s without, 1.1 with; 2,353 parts against 1,755.
Scene smallTransport(bool dfsph, bool drop, const std::string& end = "2.5") {
  std::vector<std::string> set{"output.formats=[]", "time.end=" + end};
  if (dfsph) set.insert(set.end(), {"model.pressure=dfsph", "time.cfl=null", "time.step=0.002"});
  Scene scene = test::sceneFile("scenes/transport_small.json", set);
  scene.solver.transport.dropBlockedDrift = drop;
  return scene;
}

TEST(BlockedDrift, TheSettledTankOfTransportSmallThrowsNoDrops) {
  double fastest[2] = {0, 0}, parts[2] = {0, 0}, volume[2] = {0, 0};
  for (const bool drop : {false, true}) {
    Simulation sim(smallTransport(true, drop), "transport_small");
    const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
      if (f.time >= 1.6) fastest[drop] = std::max(fastest[drop], f.maxSpeed);
      parts[drop] += f.parts;
    });
    ASSERT_TRUE(r.completed) << r.failure;
    volume[drop] = *std::max_element(r.maxVolumeError.begin(), r.maxVolumeError.end());
  }
  ::testing::Test::RecordProperty("fastest_after_1_6_s_keep", sci(fastest[0]));
  ::testing::Test::RecordProperty("fastest_after_1_6_s_drop", sci(fastest[1]));
  EXPECT_GT(fastest[0], 2.0);  // the drops thrown without it
  EXPECT_LT(fastest[1], 1.5);
  EXPECT_LT(parts[1], 0.85 * parts[0]);  // the drops set the parts' length
  EXPECT_LT(volume[1], 1e-6);
}

TEST(BlockedDrift, SeparatesAlikeUnderWcsphAndDfsph) {
  // The decay's rate does not depend on the step: at 0.4 s, after the collapse, WCSPH (steps of
  // 0.18 ms) and DFSPH (parts of at most 2 ms) leave as many particles mixed (alpha_0 between 5 %
  // and 95 %). Measured: 633 and 628 (371 and 378 without the decay). Scaled by the share let
  // through once a step instead, transport.json kept 17,991 particles mixed with WCSPH against
  // 5,647 with DFSPH.
  Index mixed[2] = {0, 0};
  for (const bool dfsph : {false, true}) {
    Simulation sim(smallTransport(dfsph, true, "0.4"), "transport_small");
    ASSERT_TRUE(sim.run({}).completed);
    const MixtureSolver& s = sim.solver();
    const auto alpha = s.store().get(s.fields().alpha);
    for (Index i = 0; i < s.particleCount(); ++i) mixed[dfsph] += alpha[2 * i] > 0.05 && alpha[2 * i] < 0.95;
  }
  ::testing::Test::RecordProperty("mixed_wcsph", int(mixed[0]));
  ::testing::Test::RecordProperty("mixed_dfsph", int(mixed[1]));
  EXPECT_GT(mixed[0], 100u);
  EXPECT_NEAR(double(mixed[1]), double(mixed[0]), 0.15 * double(mixed[0]));
}

TEST(BlockedDrift, GivesTheSameBitsOnOneAndTwoThreads) {
  std::string frames[2];
  for (int t = 0; t < 2; ++t) {
    Simulation sim(smallTransport(true, true), "transport_small", ExecutionPolicy{t + 1});
    for (int n = 0; n < 150; ++n) sim.solver().step();
    frames[t] = encodePly(sim.solver());
  }
  EXPECT_TRUE(frames[0] == frames[1]);
}
#endif
