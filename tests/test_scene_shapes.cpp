// Walls and fluids of any shape in scene files (sphere, cylinder, revolution, mesh): a glass of
// revolution filled at rest stays at rest, a sealed mesh container keeps its fluid, and bad
// shapes are refused naming the wall and the reason.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "geometry/revolution_shape.hpp"
#include "geometry/transform.hpp"
#include "geometry/triangle_mesh.hpp"
#include "io/simulation.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

// A glass (a floor and a bowl widening upwards, 2 spacings of wall) holding a frustum of fluid
// 0.06 m deep, at s = 0.005 m.
const char* kGlass = R"({
  "name": "glass",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.005},
  "time": {"end": 0.3, "frame_rate": 20},
  "domain": {"min": [0, 0, 0], "max": [0.12, 0.16, 0.12]},
  "fluid": [ {"type": "revolution", "profile": [{"r": 0, "h": 0}, {"r": 0.03, "h": 0}, {"r": 0.035, "h": 0.06}],
              "translate": [0.06, 0.02, 0.06], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "revolution", "side": "outside", "thickness": 0.01,
              "profile": [{"r": 0, "h": 0}, {"r": 0.03, "h": 0}, {"r": 0.035, "h": 0.06}, {"r": 0.045, "h": 0.12}],
              "translate": [0.06, 0.02, 0.06]} ]
})";

// The bunny of data/bunny.obj scaled to 0.135 m, sealed, filled with fluid.
std::string bunnyScene(const std::string& file) {
  return R"({
  "name": "bunny",
  "phases": [ {"name": "a", "density": 1000}, {"name": "b", "density": 1000} ],
  "particles": {"spacing": 0.005},
  "time": {"end": 0.3, "frame_rate": 20},
  "domain": {"min": [0, 0, 0], "max": [0.16, 0.16, 0.14]},
  "fluid": [ {"type": "mesh", "file": ")" +
         file + R"(", "scale": [0.014, 0.014, 0.014], "translate": [0.08, 0.01, 0.07], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "mesh", "side": "inside", "file": ")" +
         file + R"(", "scale": [0.014, 0.014, 0.014], "translate": [0.08, 0.01, 0.07]} ]
})";
}

}  // namespace

// How long the fills are watched: 0.4 s in the default suite, the issue's 2 s under `slow`.
#ifdef MIXSPH_FULL_LENGTH
constexpr double kWatch = 2.0;
#else
constexpr double kWatch = 0.4;
#endif

// A filled container watched for kWatch s: the fastest particle over the second half, the
// largest pressure over that time in units of rho g H (H the fill's depth), and whether every
// particle stayed inside (the test's own inside check).
struct Watched {
  double lateMaxSpeed = 0, latePressure = 0;
  Index escaped = 0;
};

template <class Inside>
Watched watch(MixtureSolver& s, double depth, Inside inside) {
  Watched w;
  while (s.time() < kWatch - 1e-9) {
    s.step();
    if (s.time() < 0.5 * kWatch) continue;
    const auto u = s.store().get(s.fields().u);
    const auto p = s.store().get(s.fields().p);
    for (Index i = 0; i < s.particleCount(); ++i) {
      w.lateMaxSpeed = std::max(w.lateMaxSpeed, double(norm(u[i])));
      w.latePressure = std::max(w.latePressure, double(p[i]) / (1000 * 9.81 * depth));
    }
  }
  const auto x = s.store().get(s.fields().x);
  for (Index i = 0; i < s.particleCount(); ++i) w.escaped += inside(Vec3d(x[i])) ? 0 : 1;
  w.escaped += s.initialParticleCount() - s.particleCount();
  return w;
}

// No two particles of a fill closer than 0.9 s (they start on the lattice).
double closestPair(const MixtureSolver& s) {
  const auto x = s.store().get(s.fields().x);
  double best = 1e30;
  for (Index i = 0; i < s.particleCount(); ++i)
    for (Index j : s.neighbors()[i]) best = std::min(best, double(norm(x[i] - x[j])));
  return best;
}

TEST(Shapes, AGlassFilledAtRestStaysAtRest) {
  // The fill as cut from the lattice, before it settles.
  const Simulation cut(test::sceneFromJson(kGlass, {"initial.settle=0"}, "glass"), "glass");
  EXPECT_GT(closestPair(cut.solver()), 0.9 * 0.005);
  Simulation sim(test::sceneFromJson(kGlass), "glass");
  MixtureSolver& s = sim.solver();
  // The lattice points of the cavity but for a band 0.1 s deep along the wall: measured 1,588
  // particles for the frustum's 1,596 spacings cubed.
  const double s3 = std::pow(0.005, 3);
  const double cavity = RevolutionShape({{0, 0}, {0.03, 0}, {0.035, 0.06}}, 0).volume() / s3;
  RecordProperty("particles", std::to_string(s.particleCount()));
  EXPECT_NEAR(s.particleCount(), cavity, 0.02 * cavity);
  EXPECT_EQ(s.time(), 0.0);  // the settling steps do not count
  // Every particle inside the bowl: above its floor, within its radius at its height.
  const Watched w = watch(s, 0.06, [](const Vec3d& x) {
    const double h = x.y - 0.02, r = std::hypot(x.x - 0.06, x.z - 0.06);
    return h > 0 && r < 0.03 + std::max(h, 0.0) / 0.06 * 0.005;
  });
  // The rest tank's bounds (tests/test_walls.cpp): see RecordProperty.
  RecordProperty("late_max_speed", std::to_string(w.lateMaxSpeed));
  RecordProperty("late_pressure_rho_g_H", std::to_string(w.latePressure));
  EXPECT_LT(w.lateMaxSpeed, 0.05);
  EXPECT_LT(w.latePressure, 2.0);
  EXPECT_EQ(w.escaped, 0u);
}

// A sealed container of mesh walls, filled, keeps every particle inside it and stays at rest.
TEST(Shapes, ASealedBunnyHoldsItsFluidAtRest) {
  const std::string file = test::sourceDir() + "/data/bunny.obj";
  Simulation sim(test::sceneFromJson(bunnyScene(file)), "bunny");
  MixtureSolver& s = sim.solver();
  const TriangleMesh bunny =
      TriangleMesh::loadObj(file).transformed(Transform::fromParts({0.014, 0.014, 0.014}, {0, 1, 0}, 0, {0.08, 0.01, 0.07}));
  // Within 3 % of the enclosed volume (divergence theorem) over s^3.
  const double volume = bunny.volume() / std::pow(0.005, 3);
  RecordProperty("particles", std::to_string(s.particleCount()));
  RecordProperty("fill_over_volume", std::to_string(s.particleCount() / volume));
  EXPECT_NEAR(s.particleCount(), volume, 0.03 * volume);
  const Watched w = watch(s, 0.135, [&](const Vec3d& x) { return bunny.contains(x); });
  RecordProperty("late_max_speed", std::to_string(w.lateMaxSpeed));
  RecordProperty("late_pressure_rho_g_H", std::to_string(w.latePressure));
  EXPECT_LT(w.lateMaxSpeed, 0.05);
  EXPECT_LT(w.latePressure, 2.0);
  EXPECT_EQ(w.escaped, 0u);
}

TEST(Shapes, AMeshIsFoundBesideTheSceneFile) {
  const std::filesystem::path dir = std::filesystem::path(test::testPath("scene.json")).parent_path();
  std::filesystem::copy_file(test::sourceDir() + "/data/bunny.obj", dir / "bunny.obj",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "scene.json") << bunnyScene("bunny.obj");
  const Scene scene = loadScene((dir / "scene.json").string(), {"time.end=0.001"});
  EXPECT_EQ(scene.walls[0].file, std::filesystem::absolute(dir / "bunny.obj").lexically_normal().string());
  Simulation sim(scene, "scene.json");
  EXPECT_GT(sim.solver().particleCount(), 1000u);
}

TEST(Shapes, BadShapesAreRefusedNamingTheWallAndTheReason) {
  const std::string missing = test::inputErrorOf(bunnyScene("/nonexistent/bunny.obj"), {});
  EXPECT_NE(missing.find("walls[0]"), std::string::npos) << missing;
  EXPECT_NE(missing.find("/nonexistent/bunny.obj"), std::string::npos) << missing;
  const std::string crossing =
      test::inputErrorOf(kGlass, {R"(walls[0].profile=[{"r":0,"h":0},{"r":0.04,"h":0},{"r":0.01,"h":0.05},{"r":0.04,"h":0.01}])"});
  EXPECT_NE(crossing.find("walls[0]"), std::string::npos) << crossing;
  EXPECT_NE(crossing.find("crosses itself"), std::string::npos) << crossing;
  const std::string side = test::inputErrorOf(kGlass, {"walls[0].side=\"middle\""});
  EXPECT_NE(side.find("walls[0].side"), std::string::npos) << side;
  const std::string one = test::inputErrorOf(kGlass, {R"(walls[0].profile=[{"r":0.03,"h":0}])"});
  EXPECT_NE(one.find("walls[0].profile"), std::string::npos) << one;
  const std::string axis = test::inputErrorOf(kGlass, {R"(fluid[0].profile=[{"r":0.03,"h":0},{"r":-0.01,"h":0.03}])"});
  EXPECT_NE(axis.find("fluid[0].profile[1].r"), std::string::npos) << axis;
  // A tetrahedron with a face missing does not bound a solid: no inside to fill.
  const std::string open = test::testPath("open.obj");
  std::ofstream(open) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n";
  schema::Json doc = schema::Json::parse(kGlass);
  doc["fluid"][0] = {{"type", "mesh"}, {"file", open}, {"scale", {0.05, 0.05, 0.05}}, {"fractions", {0.5, 0.5}}};
  const std::string openFill = test::inputErrorOf(doc.dump(), {});
  EXPECT_NE(openFill.find("fluid[0]"), std::string::npos) << openFill;
  EXPECT_NE(openFill.find("not closed"), std::string::npos) << openFill;
  const std::string empty = test::inputErrorOf(kGlass, {"fluid[0].translate=[1,1,1]"});
  EXPECT_NE(empty.find("fluid[0]"), std::string::npos) << empty;
  EXPECT_NE(empty.find("holds no particle"), std::string::npos) << empty;
}

// A two-coloured fill: the fractions of each particle by its side of a plane, for a shape and
// a box alike.
TEST(Shapes, APlaneSplitsAFillIntoTwoColours) {
  for (const char* region : {R"({"type":"box","min":[0.01,0.01,0.01],"max":[0.09,0.09,0.09]})",
                             R"({"type":"sphere","center":[0.05,0.05,0.05],"radius":0.04})"}) {
    schema::Json doc = schema::Json::parse(R"({
      "name": "split", "phases": [ {"name": "red", "density": 1000}, {"name": "green", "density": 1000} ],
      "particles": {"spacing": 0.01}, "domain": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]},
      "fluid": [], "walls": [] })");
    schema::Json fluid = schema::Json::parse(region);
    fluid["fractions_below"] = {1, 0};
    fluid["fractions_above"] = {0, 1};
    fluid["plane"] = {{"point", {0, 0.0512, 0}}, {"normal", {0, 1, 1}}};  // off the lattice points
    doc["fluid"].push_back(fluid);
    Simulation sim(readScene(doc, "split.json"), "split");
    const MixtureSolver& s = sim.solver();
    const auto x = s.store().get(s.fields().x);
    const auto a = s.store().get(s.fields().alpha);
    Index below = 0;
    for (Index i = 0; i < s.particleCount(); ++i) {
      const bool under = (x.y[i] - 0.0512) + x.z[i] < 0;
      EXPECT_EQ(a[2 * i], under ? 1 : 0) << "particle " << i;
      below += under;
    }
    EXPECT_GT(below, 0u);
    EXPECT_LT(below, s.particleCount());
  }
  const std::string both = test::inputErrorOf(kGlass, {"fluid[0].fractions_below=[1,0]", "fluid[0].fractions_above=[0,1]"});
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  const std::string sum = test::inputErrorOf(kGlass, {"fluid[0].fractions=[]", "fluid[0].fractions_below=[1,0]",
                                           "fluid[0].fractions_above=[0.5,0.6]"});
  EXPECT_NE(sum.find("fluid[0].fractions_above: must sum to 1"), std::string::npos) << sum;
}
