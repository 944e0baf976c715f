// Walls (SPEC section 4): impacts at edges and corners push no harder than at a flat wall,
// walls are frictionless unless friction is asked for, and no particle passes a wall at the
// paper's time step. (The tank at rest is in test_physics.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <string>

#include "boundaries/particle_walls.hpp"
#include "boundaries/wall_sampling.hpp"
#include "experiments/walls.hpp"
#include "neighbors/cell_sort.hpp"

using namespace mixsph;

// A frictionless wall beside the block is a mirror: the block against one side wall hits the
// front wall as a block twice as wide in the middle would, and against two side walls (a
// corner) as one four times as large. So each impact is compared with its mirror image. The
// water hammer rho c U = 88.5 kPa is the scale. Measured: edge 89.8 against 85.6 kPa (1.05),
// corner 110 against 92.5 kPa (1.19); each particle's pressure mirrored (the first walls),
// frictionless too, gives 1.09 and 1.30. (With their default friction the side walls slowed
// the block before the impact, which no mirror would.)
TEST(Walls, ImpactsAtEdgesAndCornersPushNoHarderThanAtAFlatWall) {
  const Impact flat2 = measureImpact(ImpactCase::EdgeMirror, {});
  const Impact edge = measureImpact(ImpactCase::Edge, {});
  const Impact flat4 = measureImpact(ImpactCase::CornerMirror, {});
  const Impact corner = measureImpact(ImpactCase::Corner, {});
  RecordProperty("edge_over_flat", std::to_string(edge.pressure / flat2.pressure));
  RecordProperty("corner_over_flat", std::to_string(corner.pressure / flat4.pressure));
  EXPECT_NEAR(flat2.pressure, 1000 * 88.5, 0.15 * 1000 * 88.5);  // the water hammer
  EXPECT_LT(edge.pressure, 1.1 * flat2.pressure);
  EXPECT_LT(corner.pressure, 1.25 * flat4.pressure);
  // No particle reaches the first layer of boundary particles (s/2 beyond the wall faces),
  // and none is lost.
  for (const Impact& i : {flat2, edge, flat4, corner}) {
    EXPECT_LT(i.outside, 0.005);
    EXPECT_FALSE(i.lostParticles);
  }
}

// Frictionless by default: a block sliding along the floor of a long tank (gravity pressing it
// down, nothing ahead of it for the test's time) keeps its momentum along the floor; only the
// fluid's own viscosity acts inside it, which conserves momentum. Friction, asked for, brakes it.
TEST(Walls, AreFrictionlessUnlessFrictionIsAskedFor) {
  const double frictionless = measureSlide({}), friction = measureSlide({"model.wall_viscosity=0.02"});
  RecordProperty("frictionless", std::to_string(frictionless));
  RecordProperty("friction", std::to_string(friction));
  EXPECT_NEAR(frictionless, 1.0, 0.01);
  EXPECT_LT(friction, frictionless - 0.05);
}

// The dam break of the transport scene (reduced): the surge front with the default walls runs
// within 3 % of the front with frictionless walls (wall_viscosity 0), while the first walls'
// friction (0.02) held it 10 % back at 0.3 s (0.625 against 0.691 m). No particle leaves the tank.
TEST(Walls, DefaultWallsDoNotBrakeADamBreakFront) {
  const std::string scenes = std::string(MIXSPH_SOURCE_DIR) + "/scenes";
  const double defaults = measureDamBreakFront(scenes, 0.3, {});
  const double frictionless = measureDamBreakFront(scenes, 0.3, {"model.wall_viscosity=0"});
  const double friction = measureDamBreakFront(scenes, 0.3, {"model.wall_viscosity=0.02"});
  RecordProperty("front_default_m", std::to_string(defaults));
  RecordProperty("front_friction_m", std::to_string(friction));
  EXPECT_NEAR(defaults, frictionless, 0.03 * frictionless);
  EXPECT_LT(friction, 0.97 * frictionless);  // the measure sees friction
}

// The tank of the issue that set the walls' contract: 0.2 x 0.15 x 0.2 m filled from wall to
// wall at s = 0.01 m, every default (c_CFL 0.9): over [0.5, 1] s no particle is faster than
// 0.05 m/s and no pressure exceeds 2 rho g H. The first walls reached 0.48 m/s and 13 rho g H.
// The same bounds hold under DFSPH at a step of 1 ms (ten times WCSPH's).
class RestTankTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RestTankTest, ATankFilledFromWallToWallStaysAtRest) {
  const std::vector<std::string> set =
      std::string(GetParam()) == "dfsph"
          ? std::vector<std::string>{"model.pressure=dfsph", "time.cfl=null", "time.step=0.001"}
          : std::vector<std::string>{};
  const RestTank r = measureRestTank(set, 1.0);
  RecordProperty("max_speed", std::to_string(r.maxSpeed));
  RecordProperty("max_pressure_rhogh", std::to_string(r.maxPressure));
  std::ostringstream growth;
  growth << r.energyGrowth;
  RecordProperty("energy_growth", growth.str());
  EXPECT_LT(r.maxSpeed, 0.05);
  EXPECT_LT(r.maxPressure, 2.0);
  EXPECT_LT(r.maxEdgePressure, 2.0);
  // A closed tank can only lose energy (the first walls fed it 9.5e-3 J/kg).
  EXPECT_LT(r.energyGrowth, 1e-5);
}
INSTANTIATE_TEST_SUITE_P(Walls, RestTankTest, ::testing::Values("wcsph", "dfsph"),
                         [](const ::testing::TestParamInfo<const char*>& p) { return std::string(p.param); });

// DFSPH's solves take the walls' pressure force in two shares (BoundaryModel::ForceInputs): the
// push that does not depend on the fluid's pressure, with the viscous force, and the rest. Their
// sum must be the samples' force: deep in a tank, where no sample's pressure clamps at 0 and the
// rest is -(p_i + c_i) G_i, and at its surface beside a wall, where it clamps and the rest is the
// samples' force less the push. A jittered lattice, a hydrostatic pressure with noise, the top
// layer at p = 0.
TEST(Walls, ThePressureForceInTwoSharesIsTheSamplesForce) {
  const double s = 0.01;
  const CubicSplineKernel W(Real(2 * s));
  const Vec3 g(0, Real(-9.81), 0);
  ParticleWalls walls(BoundaryParticles(sampleContainer({0, 0, 0}, {0.1, 0.1, 0.1}, s, 2, {BoxFace::PlusY})));
  const UniformGrid grid(Vec3d(-0.05, -0.05, -0.05), Vec3d(0.15, 0.15, 0.15), W.supportRadius());
  walls.prepare({}, grid, W, Real(s));

  std::mt19937 rng(7);
  std::uniform_real_distribution<Real> jitter(Real(-0.1 * s), Real(0.1 * s)), noise(Real(0.8), Real(1.2));
  std::vector<Vec3> placed;
  for (int a = 0; a < 10; ++a)
    for (int b = 0; b < 6; ++b)
      for (int c = 0; c < 10; ++c)
        placed.push_back(Vec3(Real((a + 0.5) * s), Real((b + 0.5) * s), Real((c + 0.5) * s)) +
                         Vec3(jitter(rng), jitter(rng), jitter(rng)));
  CellSort sort;
  sort.sort({}, grid, Box{{-0.05, -0.05, -0.05}, {0.15, 0.15, 0.15}}, Vec3Columns(placed).view());
  Vec3Columns x;
  for (Index i : sort.order()) x.push_back(placed[i]);
  const Index n = x.size();
  ASSERT_EQ(n, Index(placed.size()));
  NeighborList fluid;
  fluid.build({}, grid, W.supportRadius(), x.view(), x.view(), sort.cellStart(), true);
  walls.findNeighbors({}, grid, W, x.view(), sort.cellStart());

  const Real rho0 = 1000, top = Real(0.06);
  std::vector<Vec3> u(n);
  std::vector<Real> rho(n), p(n), rhoM(n, rho0);
  Index surface = 0;
  for (Index i = 0; i < n; ++i) {
    rho[i] = rho0 * noise(rng) / noise(rng);
    const bool free = x[i].y > top - Real(s);
    surface += free;
    p[i] = free ? 0 : rho0 * -g.y * (top - x[i].y) * noise(rng);
  }
  ASSERT_GT(surface, Index(50));
  std::vector<Vec3> G(n);
  walls.velocityGradients({}, W, x.view(), G, {});

  BoundaryModel::ForceInputs in{x.view(), u, rho, p, rhoM, &fluid, 0, 0, Real(1e-6), g, true, true, {}};
  std::vector<Vec3> whole(n), shares(n);
  walls.addForces({}, W, in, whole);
  BoundaryModel::ForceInputs rest = in;
  rest.wallGrad = G;
  walls.addForces({}, W, rest, shares);
  BoundaryModel::ForceInputs push{x.view(), u, rho, {}, rhoM, &fluid, 0, 0, Real(1e-6), {}, false, false, {}};
  push.push = g;
  std::vector<Vec3> pushed(n);
  walls.addForces({}, W, push, pushed);

  Real scale = 0, pushScale = 0;
  for (Index i = 0; i < n; ++i) {
    scale = std::max(scale, norm(whole[i]));
    pushScale = std::max(pushScale, norm(pushed[i]));
  }
  ASSERT_GT(pushScale, Real(0.1) * scale);  // the push is a large share: leaving it out would show
  for (Index i = 0; i < n; ++i)
    ASSERT_LT(norm(shares[i] + pushed[i] - whole[i]), Real(2e-5) * scale)
        << "particle " << i << " at " << x[i].x << ", " << x[i].y << ", " << x[i].z;
}
