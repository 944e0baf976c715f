// A fluid that starts settled: lattices that fit their containers, layers compressed to the
// hydrostatic pressure of their depth (scene/initial_fluid.hpp, the scene's `initial`).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "io/simulation.hpp"
#include "scene/initial_fluid.hpp"
#include "scene/scene_builder.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

WallSpec tank(const Vec3d& lo, const Vec3d& hi, std::vector<std::string> open = {"+y"}) {
  WallSpec w;
  w.type = "tank";
  w.min = lo;
  w.max = hi;
  w.open = std::move(open);
  return w;
}

// The fluid filling unmixing_small's 0.3 m tank from wall to wall at its spacing, 0.2 m high.
const char* kFilledTank = R"({
  "name": "filled",
  "phases": [ {"name": "light", "density": 500}, {"name": "heavy", "density": 1000} ],
  "particles": {"spacing": 0.0107},
  "time": {"cfl": 0.9, "end": 0.1},
  "domain": {"min": [0, 0, 0], "max": [0.3, 0.4, 0.3]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.3, 0.2, 0.3], "fractions": [0.5, 0.5]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.3, 0.4, 0.3]} ]
})";

}  // namespace

TEST(InitialFluid, ContactsAreTheClosedFacesOfContainersAndTheFacesOfSolidBoxes) {
  const double s = 0.01;
  const BoxContact inTank = wallContacts({0, 0, 0}, {0.3, 0.2, 0.3}, {tank({0, 0, 0}, {0.3, 0.5, 0.3})}, s);
  for (int d : {0, 2}) EXPECT_TRUE(inTank.minus[d] && inTank.plus[d]);
  EXPECT_TRUE(inTank.minus[1]);
  EXPECT_FALSE(inTank.plus[1]);  // the free surface
  // The open top of a tank filled to the brim is no wall either.
  EXPECT_FALSE(wallContacts({0, 0, 0}, {0.3, 0.5, 0.3}, {tank({0, 0, 0}, {0.3, 0.5, 0.3})}, s).plus[1]);
  EXPECT_TRUE(wallContacts({0, 0, 0}, {0.3, 0.5, 0.3}, {tank({0, 0, 0}, {0.3, 0.5, 0.3}, {})}, s).plus[1]);
  // A block in the middle of the tank's floor touches the floor only.
  const BoxContact middle = wallContacts({0.1, 0, 0.1}, {0.2, 0.1, 0.2}, {tank({0, 0, 0}, {0.3, 0.5, 0.3})}, s);
  EXPECT_TRUE(middle.minus[1]);
  EXPECT_FALSE(middle.minus[0] || middle.plus[0] || middle.minus[2] || middle.plus[2] || middle.plus[1]);
  // Against a solid box's face, if the face covers the fluid's.
  WallSpec solid;
  solid.type = "solid_box";
  solid.min = {0.2, 0, 0};
  solid.max = {0.3, 0.1, 0.1};
  EXPECT_TRUE(wallContacts({0, 0, 0}, {0.2, 0.1, 0.1}, {solid}, s).plus[0]);
  EXPECT_FALSE(wallContacts({0, 0, 0.2}, {0.2, 0.1, 0.3}, {solid}, s).plus[0]);
}

TEST(InitialFluid, TheLatticeSitsAtTheSameDistanceFromTheWallsItTouches) {
  // 0.3 / 0.0107 = 28.04: between two walls the lattice takes the container's step, 0.3 / 28,
  // and continues its lattice at both walls.
  const double s = 0.0107;
  BoxContact both;
  both.minus[0] = both.plus[0] = true;
  const FluidLattice lattice = sampleFluidBox({0, 0, 0}, {0.3, s, s}, s, both);
  ASSERT_EQ(lattice.points.size(), 28u);
  EXPECT_NEAR(lattice.step.x, 0.3 / 28, 1e-12);
  EXPECT_NEAR(lattice.points.front().x, 0.5 * 0.3 / 28, 1e-7);
  EXPECT_NEAR(lattice.points.back().x, 0.3 - 0.5 * 0.3 / 28, 1e-7);
  EXPECT_EQ(lattice.step.y, s);
  // Against one wall only, the lattice starts half a spacing from it, whichever side it is.
  BoxContact plusOnly;
  plusOnly.plus[0] = true;
  EXPECT_NEAR(sampleFluidBox({0, 0, 0}, {0.3, s, s}, s, plusOnly).points.back().x, 0.3 - 0.5 * s, 1e-6);
  EXPECT_NEAR(sampleFluidBox({0, 0, 0}, {0.3, s, s}, s).points.front().x, 0.5 * s, 1e-6);
  // The container's samples continue it across the wall at spacing s.
  const WallSamples walls = sampleContainer({0, 0, 0}, {0.3, 0.3, 0.3}, s, 2, {BoxFace::PlusY});
  double nearest = 1;
  for (const Vec3& b : walls.x)
    if (b.x < 0 && std::abs(b.y - 0.15) < s) nearest = std::min(nearest, double(-b.x));
  EXPECT_NEAR(nearest, 0.5 * s, 1e-7);
}

TEST(InitialFluid, AFilledTankStartsAtTheSameDensityAtBothWalls) {
  // Fitted, the first layers at -x and +x are alike and at the bulk's density; from the lower
  // corner (fit_to_walls off) the +x layer sits 0.0004 m farther from its wall and starts
  // under-dense.
  auto layerRatios = [](bool fit) {
    schema::Json doc = schema::Json::parse(kFilledTank);
    applyOverride(doc, std::string("initial.fit_to_walls=") + (fit ? "true" : "false"));
    applyOverride(doc, "initial.hydrostatic=false");
    Simulation sim(readScene(doc, "filled"), "filled");
    const MixtureSolver& s = sim.solver();
    const auto x = s.store().get(s.fields().x);
    const auto rho = s.store().get(s.fields().rho), rhoM = s.store().get(s.fields().rhoM);
    double low = 0, high = 0;
    int nLow = 0, nHigh = 0;
    for (Index i = 0; i < s.particleCount(); ++i) {
      if (x.y[i] < 0.05 || x.y[i] > 0.15 || x.z[i] < 0.05 || x.z[i] > 0.25) continue;  // away from the others
      const double r = rho[i] / rhoM[i];
      if (x.x[i] < 0.0107) low += r, ++nLow;
      if (x.x[i] > 0.3 - 0.0107) high += r, ++nHigh;
    }
    return std::make_pair(low / nLow, high / nHigh);
  };
  const auto [fitLow, fitHigh] = layerRatios(true);
  const auto [cornerLow, cornerHigh] = layerRatios(false);
  EXPECT_NEAR(fitLow, fitHigh, 1e-5);
  EXPECT_GT(cornerLow - cornerHigh, 10 * std::abs(fitLow - fitHigh));
  EXPECT_GT(cornerLow - cornerHigh, 1e-3);
}

TEST(InitialFluid, AColumnIsCompressedToItsHydrostaticPressure) {
  // A column of 20 particles: the gaps shrink by the density of their depth, the lowest stays.
  const double s = 0.01, kappa = 88.5 * 88.5 / 7, g = 9.81, rho = 1000;
  InitialFluid fluid;
  for (int m = 0; m < 20; ++m) {
    fluid.x.emplace_back(0, Real((m + 0.5) * s), 0);
    fluid.alpha.insert(fluid.alpha.end(), {Real(1), Real(0)});
  }
  const PhaseTable phases({Phase{"a", rho}, Phase{"b", 500}});
  const std::vector<LatticeResponse> lattice(fluid.x.size(), {1.0, -1.0});  // gaps as 1 / density
  const double largest = compressHydrostatically(fluid, phases, kappa, {0, -g, 0}, s, lattice);
  // The top particle moves down by what all gaps below it lose, each s (1 - 1/r) with r - 1
  // about g d / c^2 (c^2 = 7 kappa) at the gap's depth d: the 19 gaps between particles at
  // depths j s and the gap to the floor at depth H - s/2 = 19.5 s.
  const double c2 = 7 * kappa, H = 20 * s;
  EXPECT_NEAR(largest, g * s * s * (190 + 19.5) / c2, 0.01 * g * s * s * 209.5 / c2);
  for (int m = 1; m < 20; ++m) {
    const double depth = H - (m + 0.5) * s;  // mid-gap, below particle m ... m-1 above
    const double gap = fluid.x[m].y - fluid.x[m - 1].y;
    const double expected = std::pow(1 + rho * g * (depth + 0.5 * s) / (kappa * rho), 1.0 / 7.0);
    // Float positions near 0.2 m resolve a gap to 3e-6 of itself (two ulps); the compression
    // is 4e-5 at the bottom.
    EXPECT_NEAR(s / gap, expected, 4e-6) << "gap below particle " << m;
  }
  // Without gravity nothing moves.
  InitialFluid still = fluid;
  EXPECT_EQ(compressHydrostatically(still, phases, kappa, {0, 0, 0}, s, lattice), 0.0);
  EXPECT_EQ(still.x, fluid.x);
}

TEST(InitialFluid, AFilledTankStartsAtItsHydrostaticPressure) {
  // Away from the walls and below the free-surface layer, the pressure at frame 0 is within 5 % of
  // rho_m g d (measured: 1-4 %) plus 30 Pa: float positions near 0.2 m are rounded to 1e-8 m,
  // which moves a density by a few 1e-6 and the pressure by some 20 Pa (c = 88.5 m/s), what is
  // left in the top layers. Without the compression the fluid starts at zero pressure (the
  // pressure shock).
  auto worst = [](bool hydrostatic) {
    schema::Json doc = schema::Json::parse(kFilledTank);
    applyOverride(doc, std::string("initial.hydrostatic=") + (hydrostatic ? "true" : "false"));
    Simulation sim(readScene(doc, "filled"), "filled");
    const MixtureSolver& s = sim.solver();
    const auto x = s.store().get(s.fields().x);
    const auto p = s.store().get(s.fields().p), rhoM = s.store().get(s.fields().rhoM);
    double err = 0;
    for (Index i = 0; i < s.particleCount(); ++i) {
      const double depth = 0.2 - x.y[i];
      if (depth < 2 * 0.0107 || x.y[i] < 0.03) continue;
      if (std::min({double(x.x[i]), double(x.z[i]), 0.3 - x.x[i], 0.3 - x.z[i]}) < 0.03) continue;
      const double expected = rhoM[i] * 9.81 * depth;
      err = std::max(err, std::abs(p[i] - expected) / (0.05 * expected + 30));
    }
    return err;
  };
  EXPECT_LT(worst(true), 1.0);
  EXPECT_GT(worst(false), 10.0);
}
