// The energy in the statistics: kinetic energy with the phase velocities, potential energy above
// the domain's lowest corner, both as stats.csv has them (checked against the PLY frames), a
// dropped block in a closed tank whose total energy does not grow, and the growth warning.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/energy_watch.hpp"
#include "io/simulation.hpp"
#include "io/stats_reader.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

// A 6 x 6 x 6 cm mixture released 10 cm above the floor of a closed tank: it falls for 0.14 s,
// splashes and settles.
const char* kDrop = R"({
  "name": "drop",
  "phases": [ {"name": "light", "density": 500}, {"name": "heavy", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"step": 1e-4, "end": 0.4, "frame_rate": 100},
  "model": {"drag": {"coefficient": 10, "integration": "explicit"}},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.2, 0.1]},
  "fluid": [ {"type": "box", "min": [0.02, 0.1, 0.02], "max": [0.08, 0.16, 0.08], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.2, 0.1], "open": []} ]
})";

std::unique_ptr<MixtureSolver> particles(const std::vector<Vec3>& x, const std::vector<Real>& alpha, Vec3d g) {
  SolverParams p;
  p.spacing = 0.01;
  p.gravity = g;
  InitialFluid fluid;
  fluid.x = x;
  fluid.u.assign(x.size(), Vec3{});
  fluid.alpha = alpha;
  return test::freeParticles(p, {{"light", 500, {}}, {"heavy", 1000, {}}}, fluid);
}

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Energy, KineticEnergyIsOfThePhaseVelocitiesNotTheMixtureVelocity) {
  auto s = particles({{0, 0, 0}, {0.5f, 0, 0}}, {0.5f, 0.5f, 0.25f, 0.75f}, {0, 0, 0});
  auto uk = s->mutableStore().get(s->fields().uk);
  auto u = s->mutableStore().get(s->fields().u);
  const auto id = s->store().get(s->fields().id);
  // Particle 0: phases moving apart, u = 0.5 * 2 - 0.5 * 1 = 0.5 m/s; particle 1: only the light one moves.
  const Vec3 phaseVelocities[2][2] = {{{2, 0, 0}, {-1, 0, 0}}, {{0, 0, 4}, {0, 0, 0}}};
  const Vec3 mixtureVelocities[2] = {{0.5f, 0, 0}, {0, 0, 1}};
  for (Index i = 0; i < 2; ++i) {
    for (int k = 0; k < 2; ++k) uk[2 * i + k] = phaseVelocities[id[i]][k];
    u[i] = mixtureVelocities[id[i]];
  }
  const double V0 = 1e-6;
  // 1/2 V0 sum_k alpha_k rho_k |u_k|^2: (0.5 * 500 * 4 + 0.5 * 1000 * 1) and (0.25 * 500 * 16).
  const double expected = 0.5 * V0 * ((1000 + 500) + 2000);
  const MixtureDiagnostics d = diagnose(*s);
  EXPECT_NEAR(d.kineticEnergy, expected, 1e-12 * expected);
  // The mixture velocities alone would give 1/2 m u^2 = 1/2 V0 (750 * 0.25 + 875 * 1), far less.
  EXPECT_GT(d.kineticEnergy, 3 * 0.5 * V0 * (750 * 0.25 + 875));
  EXPECT_NEAR(d.mass, V0 * (750 + 875), 1e-12);
  EXPECT_EQ(d.potentialEnergy, 0);  // no gravity
}

TEST(Energy, PotentialEnergyIsAboveTheDomainCornerLowestAlongGravity) {
  const Box box{{-1, 2, 0}, {3, 5, 1}};
  EXPECT_EQ(potentialReference(box, {0, -9.81, 0}), Vec3d(-1, 2, 0));
  EXPECT_EQ(potentialReference(box, {2, 0, -1}), Vec3d(3, 2, 0));
  EXPECT_EQ(potentialReference(box, {-1, 3, 4}), Vec3d(-1, 5, 1));
  for (const Vec3d g : {Vec3d(0, -9.81, 0), Vec3d(2, 0, -1), Vec3d(-1, 3, 4)})
    for (int c = 0; c < 8; ++c) {  // >= 0 at every corner, 0 at the reference
      const Vec3d corner(c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y, c & 4 ? box.hi.z : box.lo.z);
      EXPECT_GE(dot(g, potentialReference(box, g) - corner), 0);
    }

  // freeParticles' domain reaches 0.5 m around the particles: its corner lowest along
  // g = (3, -4, 0) is (max x + 0.5, min y - 0.5, min z - 0.5) = (0.7, -0.5, -0.5).
  auto s = particles({{0, 0, 0}, {0.2f, 0.1f, 0}}, {1, 0, 0.4f, 0.6f}, {3, -4, 0});
  const double V0 = 1e-6, m0 = 500 * V0, m1 = (0.4 * 500 + 0.6 * 1000) * V0;
  // -g . (x - x_ref) = -3 (x - 0.7) + 4 (y + 0.5)
  const double expected = m0 * (-3 * (0 - 0.7) + 4 * 0.5) + m1 * (-3 * (0.2 - 0.7) + 4 * 0.6);
  const MixtureDiagnostics d = diagnose(*s);
  EXPECT_NEAR(d.potentialEnergy, expected, 1e-6 * expected);
  EXPECT_EQ(d.kineticEnergy, 0);
}

TEST(Energy, SumsAreTheSameForOneAndTwoThreads) {
  // 21^3 = 9261 particles: three reduction blocks, split between the threads.
  SolverParams p;
  p.spacing = 0.01;
  InitialFluid fluid;
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j)
      for (int k = 0; k < 21; ++k) {
        fluid.x.push_back(Vec3(Real(0.01 * i), Real(0.01 * j), Real(0.01 * k)));
        fluid.u.emplace_back();
        const Real a = Real((7 * i + 3 * j + k) % 11) / 10;
        fluid.alpha.insert(fluid.alpha.end(), {a, 1 - a});
      }
  MixtureDiagnostics d[2];
  for (int t = 0; t < 2; ++t) {
    auto s = test::freeParticles(p, {{"light", 500, {}}, {"heavy", 1000, {}}}, fluid, ExecutionPolicy{t + 1});
    auto uk = s->mutableStore().get(s->fields().uk);
    const auto id = s->store().get(s->fields().id);
    for (Index i = 0; i < s->particleCount(); ++i)
      for (Index k = 0; k < 2; ++k) uk[2 * i + k] = Vec3(Real(std::sin(id[i] + k)), Real(k), Real(0.1 * (id[i] % 13)));
    d[t] = diagnose(*s);
  }
  EXPECT_GT(d[0].kineticEnergy, 0);
  EXPECT_GT(d[0].potentialEnergy, 0);
  EXPECT_EQ(d[0].kineticEnergy, d[1].kineticEnergy);
  EXPECT_EQ(d[0].potentialEnergy, d[1].potentialEnergy);
}

// The columns of every frame against the sums computed afresh from its PLY file.
TEST(Energy, StatsColumnsMatchTheFramesAndTheTotalNeverGrowsInAClosedTank) {
  const std::string dir = test::testPath("drop");
  Simulation sim(test::sceneFromJson(kDrop), "drop");
  RunResult result;
  {
    RunOutput output(dir, sim.scene());
    result = sim.run({}, &output);
  }
  ASSERT_TRUE(result.completed) << result.failure;
  const StatsTable t = StatsTable::read(dir + "/stats.csv");
  ASSERT_EQ(t.rows(), 41u);
  const auto kinetic = t.column("kinetic_energy"), potential = t.column("potential_energy");
  const double V0 = 1e-6, rho[2] = {500, 1000}, g = 9.81;
  for (std::size_t f = 0; f < t.rows(); f += 5) {
    const test::Ply ply = test::decodePly(fileText(dir + "/frames/" + frameFileName(f, "ply")));
    const std::size_t y = ply.column("y");
    double K = 0, P = 0;
    for (const std::vector<double>& v : ply.rows)
      for (int k = 0; k < 2; ++k) {
        const std::size_t a = ply.column("alpha_" + std::to_string(k));
        const double m = v[a] * rho[k] * V0;
        K += 0.5 * m * (v[a + 1] * v[a + 1] + v[a + 2] * v[a + 2] + v[a + 3] * v[a + 3]);
        P += m * g * (v[y] - 0.0);  // the domain's floor is at y = 0
      }
    EXPECT_NEAR(kinetic[f], K, 1e-6 * (K + P)) << "frame " << f;
    EXPECT_NEAR(potential[f], P, 1e-6 * P) << "frame " << f;
  }

  // E(0): 216 particles of 0.75 g at 0.13 m on average, 0.162 kg * 9.81 m/s^2 * 0.13 m.
  const double E0 = kinetic[0] + potential[0];
  EXPECT_NEAR(potential[0], 0.162 * 9.81 * 0.13, 1e-3 * E0);
  EXPECT_EQ(kinetic[0], 0);
  double maxKinetic = 0, rises = 0;
  for (std::size_t f = 0; f < t.rows(); ++f) {
    const double E = kinetic[f] + potential[f];
    EXPECT_LE(E, E0 * (1 + 1e-6)) << "frame " << f;
    if (f > 0) rises += std::max(0.0, E - (kinetic[f - 1] + potential[f - 1]));
    maxKinetic = std::max(maxKinetic, kinetic[f]);
  }
  // The frame-to-frame rises (elastic energy given back after the impact) add up to little.
  EXPECT_LT(rises, 0.01 * E0);
  // It did fall (potential into kinetic: a fall of 0.09 m before the impact) and lost energy after.
  EXPECT_GT(maxKinetic, 0.4 * E0);
  EXPECT_LT(kinetic[t.rows() - 1] + potential[t.rows() - 1], 0.8 * E0);
  EXPECT_TRUE(result.warnings.empty());
  EXPECT_NEAR(result.energy.initial, E0, 1e-9 * E0);  // stats.csv has 10 digits
  EXPECT_LE(result.energy.largestGrowth, 1e-6);
}

// Work done on the fluid from outside (here: gravity made three times stronger after frame 2)
// raises its total energy; the run warns once, at the frame, and summary.json keeps the warning.
TEST(Energy, ARunWhoseEnergyGrowsWarnsOnceUnlessTheSceneAddsEnergy) {
  for (const bool input : {false, true}) {
    Scene scene = test::sceneFromJson(kDrop);
    scene.time.end = 0.06;
    Simulation sim(scene, "drop");
    EXPECT_FALSE(sim.energyInput());  // no scene adds energy yet
    sim.setEnergyInput(input);
    const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
      if (f.frame != 2) return;
      SolverParams p = sim.solver().params();
      p.gravity = p.gravity * 3.0;
      sim.solver().changeParams(p);
    });
    ASSERT_TRUE(r.completed);
    const schema::Json summary = sim.summary(r);
    EXPECT_EQ(summary["energy"]["growth_checked"], !input);
    EXPECT_GT(summary["energy"]["largest_growth_percent"].get<double>(), 100);
    if (input) {
      EXPECT_TRUE(r.warnings.empty());
      EXPECT_EQ(summary["warnings"], schema::Json::array());
      continue;
    }
    ASSERT_EQ(r.warnings.size(), 1u);
    // The potential energy triples with g, at the first frame measured with it.
    EXPECT_NE(r.warnings[0].find("at frame 3 (t = 0.03 s)"), std::string::npos) << r.warnings[0];
    EXPECT_EQ(summary["warnings"], schema::Json::array({r.warnings[0]}));
  }
}

TEST(EnergyWatch, ConversionAndLossesAreQuietGrowthWarnsOnceAtItsFrame) {
  EnergyWatch watch(10.0, 0.5);
  EXPECT_EQ(watch.reference(), 10.0);
  // Potential into kinetic (the total kept) and dissipation: quiet.
  const double totals[] = {10.0, 10.0, 9.5, 9.9, 10.05, 10.09};
  for (std::uint64_t frame = 0; frame < 6; ++frame)
    EXPECT_FALSE(watch.observe(frame, 0.01 * double(frame), totals[frame])) << frame;
  EXPECT_NEAR(watch.largestGrowth(), 0.009, 1e-12);
  const auto warning = watch.observe(6, 0.06, 10.15);
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("grew by 1.5 % at frame 6 (t = 0.06 s): 10.15 J, from 10 J"), std::string::npos) << *warning;
  EXPECT_FALSE(watch.observe(7, 0.07, 10.3));  // once
  EXPECT_FALSE(watch.observe(8, 0.08, 10.0));
  EXPECT_NEAR(watch.largestGrowth(), 0.03, 1e-12);
  EXPECT_EQ(watch.last(), 10.0);
}

TEST(EnergyWatch, AnInitialEnergyNearZeroIsMeasuredAgainstTheFloor) {
  // A layer resting on the domain's floor: E(0) = 1 mJ, M |g| h = 2 kg * 9.81 m/s^2 * 0.02 m.
  const double floor = EnergyWatch::referenceFloor(2, 9.81, 0.02);
  EXPECT_DOUBLE_EQ(floor, 0.3924);
  EnergyWatch watch(0.001, floor);
  EXPECT_EQ(watch.reference(), floor);
  // Four times E(0), but 0.76 % of the floor: quiet.
  EXPECT_FALSE(watch.observe(1, 0.01, 0.004));
  const auto warning = watch.observe(2, 0.02, 0.006);
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("grew by 1.27 % of M |g| h = 0.3924 J"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("at frame 2 (t = 0.02 s)"), std::string::npos) << *warning;

  // No gravity and no motion: nothing to convert, any gain is reported.
  EnergyWatch still(0.0, EnergyWatch::referenceFloor(2, 0.0, 0.02));
  EXPECT_FALSE(still.observe(1, 0.01, 0.0));
  EXPECT_EQ(still.growth(0.0), 0);
  const auto moved = still.observe(2, 0.02, 1e-9);
  ASSERT_TRUE(moved);
  EXPECT_NE(moved->find("grew from 0 J to 1e-09 J at frame 2"), std::string::npos) << *moved;
}
