// Emitters and sinks (mixture/fluid_sources.hpp): an emitter pours area x speed per second, a
// sink's removal leaves the volume accounting exact, storage grows geometrically, an emitter
// under fluid emits nothing, and bad emitters are refused naming the field.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "core/error.hpp"
#include "io/simulation.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

// A disc of radius 0.04 m pouring downwards at 0.5 m/s into an open tank, at s = 0.01 m.
const char* kPour = R"({
  "name": "pour",
  "phases": [ {"name": "light", "density": 500}, {"name": "heavy", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"end": 1.0, "frame_rate": 10},
  "domain": {"min": [0, 0, 0], "max": [0.4, 0.5, 0.4]},
  "emitters": [ {"shape": "disc", "center": [0.2, 0.4, 0.2], "direction": [0, -1, 0], "radius": 0.04,
                 "speed": 0.5, "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.4, 0.5, 0.4]} ]
})";

Simulation pour(const std::vector<std::string>& set) {
  return Simulation(test::sceneFromJson(kPour, set, "pour"), "pour");
}

}  // namespace

TEST(Emitters, AnEmitterPoursItsAreaTimesItsSpeed) {
  Simulation sim = pour({});
  EXPECT_TRUE(sim.energyInput());
  MixtureSolver& s = sim.solver();
  EXPECT_EQ(s.particleCount(), 0u);
  std::set<std::size_t> footprints;
  std::vector<FrameRecord> frames;
  const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
    frames.push_back(f);
    footprints.insert(s.memoryUse().fields);
  });
  ASSERT_TRUE(r.completed) << r.failure;
  const double expected = std::numbers::pi * 0.04 * 0.04 * 0.5 * 1.0;
  const MixtureDiagnostics d = diagnose(s);
  const double poured = d.volume[0] + d.volume[1];
  RecordProperty("poured_over_expected", std::to_string(poured / expected));
  RecordProperty("particles", std::to_string(s.particleCount()));
  EXPECT_NEAR(poured, expected, 0.02 * expected);
  EXPECT_EQ(s.emittedParticles(), s.particleCount());
  EXPECT_EQ(frames.back().emitted, s.emittedParticles());
  // Half of each: the fractions as given, and the accounting sees no loss.
  EXPECT_NEAR(d.volume[0], d.volume[1], 1e-9);
  for (const FrameRecord& f : frames)
    for (double e : f.volumeRelError) EXPECT_LT(std::abs(e), 1e-6) << "frame " << f.frame;
  // The store grew about 2,500 particles in layers of 49; its columns were reallocated a
  // logarithmic number of times, not at every layer.
  EXPECT_LT(footprints.size(), 20u);
}

TEST(Sinks, ASinksRemovalIsAccountedExactly) {
  // The tank's floor region is a sink: what reaches it is taken out.
  Simulation sim = pour({"sinks=[{\"min\": [0, 0, 0], \"max\": [0.4, 0.1, 0.4]}]", "time.end=0.8"});
  MixtureSolver& s = sim.solver();
  double worst = 0;
  const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
    for (double e : f.volumeRelError) worst = std::max(worst, std::abs(e));
  });
  ASSERT_TRUE(r.completed) << r.failure;
  RecordProperty("sunk", std::to_string(s.sunkParticles()));
  EXPECT_GT(s.sunkParticles(), 500u);
  EXPECT_EQ(s.removedParticles(), 0u);
  EXPECT_EQ(s.particleCount() + s.sunkParticles(), s.emittedParticles());
  // Emitted = in the scene + sunk, per phase, to float's resolution of the fractions.
  const MixtureDiagnostics d = diagnose(s);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(d.volume[k] + s.removedVolume()[k], s.emittedVolume()[k], 1e-9 * s.emittedVolume()[k]);
  EXPECT_LT(worst, 1e-6);
}

TEST(Emitters, AnEmitterUnderFluidEmitsNothing) {
  // The opening lies inside a block of fluid at rest: every point has fluid within 0.9 s.
  Simulation sim = pour({"fluid=[{\"type\": \"box\", \"min\": [0, 0, 0], \"max\": [0.4, 0.2, 0.4], "
                         "\"fractions\": [0.5, 0.5]}]",
                         "emitters[0].center=[0.2, 0.1, 0.2]", "emitters[0].speed=0.05", "time.end=0.1"});
  const Index before = sim.solver().particleCount();
  ASSERT_TRUE(sim.run({}).completed);
  EXPECT_EQ(sim.solver().emittedParticles(), 0u);
  EXPECT_EQ(sim.solver().particleCount(), before);
}

TEST(Emitters, BadEmittersAreRefusedNamingTheField) {
  EXPECT_NE(test::inputErrorOf(kPour, {"emitters[0].direction=[0,0,0]"}).find("emitters[0].direction: must not be zero"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPour, {"emitters[0].radius=0"}).find("emitters[0].radius"), std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPour, {"emitters[0].shape=\"rectangle\""}).find("emitters[0].width"), std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPour, {"emitters[0].fractions=[1]"}).find("emitters[0].fractions"), std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPour, {"emitters[0].start=1", "emitters[0].end=0.5"}).find("emitters[0].end"), std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPour, {"emitters=[]"}).find("fluid: the scene has no fluid"), std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPour, {"sinks=[{\"min\":[0,0,0],\"max\":[0,1,1]}]"}).find("sinks[0]"), std::string::npos);
}
