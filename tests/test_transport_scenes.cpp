// The outflow limiter in whole runs: a three-phase, diffusive dam break keeps every phase's
// volume to 1e-6 with no fraction below -1e-6 before the clamp, where two rounds of the lambda
// correction lose volume; runs with the limiter and with carry_momentum are the same on one
// thread and two, bit for bit.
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
#endif
