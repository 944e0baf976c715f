// Walls that move (boundaries/wall_motion.hpp, moving_walls.hpp): the motions' poses and
// rates, a paddle pushing fluid along its motion, a turning container that drags its fluid
// round only when the walls have friction, and motions the loader refuses.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "boundaries/wall_motion.hpp"
#include "core/error.hpp"
#include "io/simulation.hpp"
#include "mixture/diagnostics.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

double distance(const Vec3d& a, const Vec3d& b) {
  return norm(a - b);
}

// A tank 0.2 x 0.15 x 0.1 m with fluid 0.06 m deep on both sides of a paddle across it, at
// s = 0.005 m.
const char* kPaddle = R"({
  "name": "paddle",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.005},
  "time": {"end": 0.2, "frame_rate": 20},
  "domain": {"min": [0, 0, 0], "max": [0.2, 0.15, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.09, 0.06, 0.1], "fractions": [0.5, 0.5]},
             {"type": "box", "min": [0.11, 0, 0], "max": [0.2, 0.06, 0.1], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.2, 0.15, 0.1]},
             {"type": "solid_box", "min": [0.095, 0, 0], "max": [0.105, 0.12, 0.1]} ]
})";

// A closed can of radius 0.04 m half full, turning about its axis at one turn a second.
const char* kCan = R"({
  "name": "can",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.005},
  "time": {"end": 0.5, "frame_rate": 20},
  "domain": {"min": [0, 0, 0], "max": [0.12, 0.12, 0.12]},
  "fluid": [ {"type": "cylinder", "base": [0.06, 0.02, 0.06], "radius": 0.04, "height": 0.04, "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "cylinder", "side": "inside", "base": [0.06, 0.02, 0.06], "radius": 0.04, "height": 0.08,
              "motion": {"type": "periodic", "angular_speed": 360, "axis": [0, 1, 0], "pivot": [0.06, 0, 0.06]}} ]
})";

// sum over particles and phases of m_k (x - c) x u_k, about the vertical axis through c.
double angularMomentumY(const MixtureSolver& s, const Vec3d& c) {
  const Index K = s.phases().count();
  const auto x = s.store().get(s.fields().x);
  const auto alpha = s.store().get(s.fields().alpha);
  const auto uk = s.store().get(s.fields().uk);
  const double V0 = s.params().restVolume();
  double L = 0;
  for (Index i = 0; i < s.particleCount(); ++i)
    for (Index k = 0; k < K; ++k) {
      const double m = alpha[i * K + k] * s.phases()[k].restDensity * V0;
      const Vec3d r = Vec3d(x[i]) - c, u(uk[i * K + k]);
      L += m * (r.z * u.x - r.x * u.z);
    }
  return L;
}

}  // namespace

TEST(WallMotion, LinearKeyframesMoveAtTheirSegmentsVelocity) {
  const RigidMotion m = RigidMotion::keyframed(
      {{0, {0, 0, 0}, {}}, {1, {0.2, 0, 0}, {}}, {3, {0.2, 0.4, 0}, {}}}, /*smooth=*/false, {});
  EXPECT_LT(distance(m.state(0.5).position({1, 1, 1}), {1.1, 1, 1}), 1e-12);
  EXPECT_LT(distance(m.state(2).position({1, 1, 1}), {1.2, 1.2, 1}), 1e-12);
  EXPECT_LT(distance(m.state(0.5).velocity({1, 1, 1}), {0.2, 0, 0}), 1e-8);
  EXPECT_LT(distance(m.state(2).velocity({1, 1, 1}), {0, 0.2, 0}), 1e-8);
  EXPECT_LT(distance(m.state(5).position({1, 1, 1}), {1.2, 1.4, 1}), 1e-12);  // holds the last pose
  EXPECT_EQ(norm(m.state(5).velocity({1, 1, 1})), 0);
  EXPECT_EQ(norm(m.state(0.5).acceleration({1, 1, 1})), 0);
}

TEST(WallMotion, SmoothKeyframesPassThroughTheKeysStartingAndEndingAtRest) {
  const double quarter = std::numbers::pi / 2;
  const RigidMotion m = RigidMotion::keyframed(
      {{0, {0, 0, 0}, {}}, {1, {0.1, 0, 0}, {0, quarter, 0}}, {2, {0.3, 0, 0}, {0, 2 * quarter, 0}}}, true, {0, 0, 0});
  // At t = 1: a quarter turn about y (x -> -z), then the translation.
  EXPECT_LT(distance(m.state(1).position({1, 0, 0}), {0.1, 0, -1}), 1e-12);
  // (At the ends the central difference over 1 us sees the held pose on one side: an error of
  // a * 0.5 us, about 2e-6 m/s here.)
  EXPECT_LT(norm(m.state(0).velocity({1, 0, 0})), 1e-5);
  EXPECT_LT(norm(m.state(2).velocity({1, 0, 0})), 1e-5);
  // The velocity is continuous through the middle keyframe and matches the pose's slope.
  const Vec3d before = m.state(1 - 1e-3).velocity({1, 0, 0}), after = m.state(1 + 1e-3).velocity({1, 0, 0});
  EXPECT_LT(distance(before, after), 0.01 * norm(before));
  const Vec3d slope = (m.state(0.5 + 1e-4).position({1, 0, 0}) - m.state(0.5 - 1e-4).position({1, 0, 0})) / 2e-4;
  EXPECT_LT(distance(m.state(0.5).velocity({1, 0, 0}), slope), 1e-6);
}

TEST(WallMotion, PeriodicMotionHasItsAnalyticVelocityAndAcceleration) {
  const double f = 2, w = 3;  // Hz, rad/s
  const RigidMotion m = RigidMotion::periodic({0.01, 0, 0}, f, {0, 1, 0}, w, {0.5, 0, 0.5});
  const double t = 0.3, wt = 2 * std::numbers::pi * f;
  // A point 0.1 m from the pivot turns at w: speed 0.3 m/s, centripetal acceleration 0.9 m/s^2;
  // the translation adds A wt cos(wt t) and -A wt^2 sin(wt t) along x.
  const Vec3d x0{0.6, 0, 0.5};
  const RigidState s = m.state(t);
  const Vec3d r = s.position(x0) - Vec3d(0.5, 0, 0.5) - Vec3d(0.01 * std::sin(wt * t), 0, 0);
  EXPECT_NEAR(norm(r), 0.1, 1e-12);
  const Vec3d turning = s.velocity(x0) - Vec3d(0.01 * wt * std::cos(wt * t), 0, 0);
  EXPECT_NEAR(norm(turning), 0.3, 1e-7);
  EXPECT_NEAR(dot(turning, r), 0, 1e-7);
  const Vec3d centripetal = s.acceleration(x0) + Vec3d(0.01 * wt * wt * std::sin(wt * t), 0, 0);
  EXPECT_LT(distance(centripetal, r * (-w * w)), 1e-4);
}

// With either pressure solver: DFSPH's divergence solve takes the moving samples' velocities
// (c_i of mixture/pressure_solve.hpp), which no static wall has.
class PaddleTest : public ::testing::TestWithParam<const char*> {};

TEST_P(PaddleTest, APaddlePushesTheFluidAlongItsMotion) {
  // The paddle moves 2 cm along +x (then along -x) in 0.2 s; standing, it leaves the fluid at rest.
  const bool dfsph = std::string(GetParam()) == "dfsph";
  auto run = [&](double dx) {
    std::vector<std::string> set;
    if (dfsph) set = {"model.pressure=dfsph", "time.cfl=null", "time.step=0.002"};
    if (dx != 0)
      set.push_back("walls[1].motion={\"type\":\"keyframes\",\"interpolation\":\"linear\",\"keyframes\":[{\"time\":0},"
                    "{\"time\":0.2,\"translate\":[" +
                    std::to_string(dx) + ",0,0]}]}");
    Simulation sim(test::sceneFromJson(kPaddle, set, "paddle"), "paddle");
    EXPECT_EQ(sim.solver().walls().moves(), dx != 0);
    EXPECT_EQ(sim.energyInput(), dx != 0);
    while (sim.solver().time() < 0.2 - 1e-9) sim.solver().step();
    return test::phaseMomentum(sim.solver());
  };
  const Vec3d still = run(0), forth = run(0.02), back = run(-0.02);
  RecordProperty("momentum_x", std::to_string(forth.x));
  // The fluid's mass is 10.8 kg; the paddle at 0.1 m/s moves a body of it about its own size.
  EXPECT_GT(forth.x, 0.02);
  EXPECT_GT(forth.x, 50 * std::abs(still.x));
  EXPECT_LT(std::abs(forth.z), 0.02 * forth.x);
  // Mirrored motion, mirrored momentum (the scene is symmetric about the paddle's plane).
  EXPECT_NEAR(-back.x, forth.x, 0.01 * forth.x);
}

// The linear keyframes stop the paddle from 0.1 m/s within a step at 0.2 s, and the fluid that
// followed it comes to rest against its back face. From then on nothing puts energy into the
// closed tank: kinetic plus potential energy can only fall. Under DFSPH the pressure that stopped
// the fluid once pushed on for steps after (the solves' warm start, never taken away), five times
// the impulse the stop needed: the energy rose by 7.6e-3 J/kg over the next 10 ms and a sheet
// rose up the back face, 339 particles faster than 0.3 m/s at 0.21 s (the fastest 0.77 m/s).
// Measured now: WCSPH no rise, DFSPH 4.8e-4 J/kg (just after the stop, within the solves'
// tolerance), the fastest particles 0.20 and 0.23 m/s (the impulse at the corner of the face and
// the surface, falling back at once).
TEST_P(PaddleTest, AnAbruptStopPutsNoEnergyIntoTheFluid) {
  std::vector<std::string> set{"walls[1].motion={\"type\":\"keyframes\",\"interpolation\":\"linear\",\"keyframes\":["
                               "{\"time\":0},{\"time\":0.2,\"translate\":[0.02,0,0]}]}"};
  if (std::string(GetParam()) == "dfsph")
    set.insert(set.end(), {"model.pressure=dfsph", "time.cfl=null", "time.step=0.002"});
  Simulation sim(test::sceneFromJson(kPaddle, set, "paddle"), "paddle");
  MixtureSolver& s = sim.solver();
  while (s.time() < 0.2 - 1e-9) s.step();
  s.step();  // the stop
  const MixtureDiagnostics stopped = diagnose(s);
  const double e1 = stopped.kineticEnergy + stopped.potentialEnergy;
  double rise = 0, fastest = 0;
  while (s.time() < 0.3 - 1e-9) {
    s.step();
    const MixtureDiagnostics d = diagnose(s);
    rise = std::max(rise, (d.kineticEnergy + d.potentialEnergy - e1) / stopped.mass);
    fastest = std::max(fastest, d.maxSpeed);
  }
  std::ostringstream r;
  r << rise;
  RecordProperty("energy_rise", r.str());
  RecordProperty("fastest_after_stop", std::to_string(fastest));
  EXPECT_LT(rise, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(MovingWalls, PaddleTest, ::testing::Values("wcsph", "dfsph"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param); });

TEST(MovingWalls, ATurningCanDragsItsFluidRoundOnlyWithFriction) {
  const Vec3d axis{0.06, 0, 0.06};
  auto spin = [&](double friction) {
    Simulation sim(test::sceneFromJson(kCan), "can");
    sim.solver().changeParams([&] {
      SolverParams p = sim.solver().params();
      p.wallViscosity = friction;
      return p;
    }());
    while (sim.solver().time() < 0.5 - 1e-9) sim.solver().step();
    const double mass = diagnose(sim.solver()).mass;
    // Turning with the can as a rigid body: I w = M R^2 / 2 w.
    const double rigid = 0.5 * mass * 0.04 * 0.04 * 2 * std::numbers::pi;
    return angularMomentumY(sim.solver(), axis) / rigid;
  };
  const double frictionless = spin(0), rough = spin(0.4);
  RecordProperty("frictionless", std::to_string(frictionless));
  RecordProperty("rough", std::to_string(rough));
  EXPECT_LT(std::abs(frictionless), 0.02);
  EXPECT_GT(rough, 0.1);
}

TEST(MovingWalls, BadMotionsAreRefusedNamingTheField) {
  EXPECT_NE(test::inputErrorOf(kPaddle, {"walls[1].motion={\"type\":\"keyframes\",\"keyframes\":[{\"time\":1},{\"time\":0.5}]}"})
                .find("walls[1].motion.keyframes[1].time: keyframes out of time order"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPaddle, {"walls[1].motion={\"type\":\"keyframes\"}"}).find("walls[1].motion.keyframes"),
            std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPaddle, {"walls[1].motion={\"type\":\"periodic\"}"}).find("walls[1].motion"), std::string::npos);
  EXPECT_NE(test::inputErrorOf(kPaddle, {"walls[1].motion={\"type\":\"spin\"}"}).find("walls[1].motion.type"), std::string::npos);
}
