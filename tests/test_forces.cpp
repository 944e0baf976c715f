// The pair forces of Eq. 13 and 14: signs, antisymmetry, and an expanding compressed block.

#include <gtest/gtest.h>

#include <random>

#include "mixture/density_pressure.hpp"
#include "mixture/pair_forces.hpp"
#include "neighbors/cell_sort.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

struct Cloud {
  Vec3Columns x;
  std::vector<Vec3> u;
  std::vector<Real> rho, p, V, rhoM;
  NeighborList neighbors;
  std::vector<Vec3> f;
};

// Forces on hand-placed particles (no sorting needed for the list: positions are the targets).
void computeForces(Cloud& c, const CubicSplineKernel& W, Real eta) {
  const Index n = c.x.size();
  const UniformGrid grid(Vec3d(-1, -1, -1), Vec3d(1, 1, 1), W.supportRadius());
  CellSort sort;
  sort.sort({}, grid, Box{{-1, -1, -1}, {1, 1, 1}}, c.x.view());
  // Keep the particles in the given order: require it to be the sorted one.
  for (Index i = 0; i < n; ++i) ASSERT_EQ(sort.order()[i], i) << "place test particles in cell order";
  c.neighbors.build({}, grid, W.supportRadius(), c.x.view(), c.x.view(), sort.cellStart(), true);
  c.f.assign(n, Vec3{});
  const Real h = W.supportRadius();
  computePairForces({}, W, PairForceParams{eta, Real(0.01) * h * h, Real(1e-6)}, c.neighbors, c.x.view(), c.u, c.rho,
                    c.p, c.rhoM, c.f);
}

}  // namespace

TEST(PairForces, PositivePressurePushesAPairApart) {
  const CubicSplineKernel W(Real(0.02));
  Cloud c;
  c.x.push_back({Real(0.001), Real(0.001), Real(0.001)});
  c.x.push_back({Real(0.009), Real(0.001), Real(0.001)});
  c.u.assign(2, Vec3{});
  c.rho.assign(2, Real(1000));
  c.p.assign(2, Real(2000));
  c.V.assign(2, Real(1e-6));
  c.rhoM.assign(2, Real(1000));
  computeForces(c, W, Real(0));
  EXPECT_LT(c.f[0].x, Real(0));  // particle 0 is on the -x side: pushed towards -x
  EXPECT_GT(c.f[1].x, Real(0));
  EXPECT_FLOAT_EQ(c.f[0].x, -c.f[1].x);
  EXPECT_EQ(c.f[0].y, Real(0));
  // Zero pressure, no force.
  c.p.assign(2, Real(0));
  computeForces(c, W, Real(0));
  EXPECT_EQ(c.f[0].x, Real(0));
}

TEST(PairForces, ViscosityBrakesApproachingParticlesOnly) {
  const CubicSplineKernel W(Real(0.02));
  Cloud c;
  c.x.push_back({Real(0.001), Real(0.001), Real(0.001)});
  c.x.push_back({Real(0.009), Real(0.001), Real(0.001)});
  c.u = {Vec3(Real(1), 0, 0), Vec3(Real(-1), 0, 0)};  // approaching
  c.rho.assign(2, Real(1000));
  c.p.assign(2, Real(0));
  c.V.assign(2, Real(1e-6));
  c.rhoM.assign(2, Real(1000));
  computeForces(c, W, Real(0.05));
  EXPECT_LT(c.f[0].x, Real(0));  // against particle 0's motion
  EXPECT_GT(c.f[1].x, Real(0));
  c.u = {Vec3(Real(-1), 0, 0), Vec3(Real(1), 0, 0)};  // receding
  computeForces(c, W, Real(0.05));
  EXPECT_EQ(c.f[0].x, Real(0));
}

TEST(PairForces, ConserveMomentumInARandomCloud) {
  const CubicSplineKernel W(Real(0.02));
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> pos(0.f, 0.06f), vel(-1.f, 1.f), pr(0.f, 5000.f), den(950.f, 1050.f);
  std::vector<Vec3> pts(600);
  for (Vec3& q : pts) q = {pos(rng), pos(rng), pos(rng)};
  // Cell order, so that computeForces accepts them.
  const UniformGrid grid(Vec3d(-1, -1, -1), Vec3d(1, 1, 1), 0.02);
  CellSort sort;
  sort.sort({}, grid, Box{{-1, -1, -1}, {1, 1, 1}}, Vec3Columns(pts).view());
  Cloud c;
  for (Index i : sort.order()) c.x.push_back(pts[i]);
  for (Index i = 0; i < c.x.size(); ++i) {
    c.u.push_back({vel(rng), vel(rng), vel(rng)});
    c.rho.push_back(den(rng));
    c.p.push_back(pr(rng));
    c.rhoM.push_back(Real(1000));
    c.V.push_back(Real(1e-6) * c.rhoM.back() / c.rho.back());
  }
  computeForces(c, W, Real(0.05));
  // F_i = V_i f_i; pairwise antisymmetric forces sum to zero.
  Vec3d total, scale;
  for (Index i = 0; i < c.x.size(); ++i) {
    total += Vec3d(c.f[i]) * double(c.V[i]);
    scale += Vec3d(std::abs(c.f[i].x), std::abs(c.f[i].y), std::abs(c.f[i].z)) * double(c.V[i]);
  }
  EXPECT_LT(std::abs(total.x), 1e-5 * scale.x);
  EXPECT_LT(std::abs(total.y), 1e-5 * scale.y);
  EXPECT_LT(std::abs(total.z), 1e-5 * scale.z);
}

TEST(PairForces, ACompressedBlockExpands) {
  // A 6^3 block at 0.8 s is 1.95 times too dense: its pressure must push it apart.
  SolverParams p;
  p.spacing = 0.01;
  p.timeStep = 2e-5;
  p.gravity = {0, 0, 0};
  p.viscosity = 0.02;
  InitialFluid fluid;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        fluid.x.push_back({Real(0.008 * i), Real(0.008 * j), Real(0.008 * k)});
        fluid.u.emplace_back();
        fluid.alpha.insert(fluid.alpha.end(), {Real(1), Real(0)});
      }
  auto s = test::freeParticles(p, {{"a", 1000, {}}, {"b", 1000, {}}}, fluid);
  auto extent = [&] {
    const auto x = s->store().get(s->fields().x);
    double lo = 1e9, hi = -1e9;
    for (Index i = 0; i < x.size(); ++i) {
      lo = std::min(lo, double(x.x[i]));
      hi = std::max(hi, double(x.x[i]));
    }
    return hi - lo;
  };
  const double before = extent();
  EXPECT_GT(diagnose(*s).maxDensityError, 0.3);
  for (int n = 0; n < 50; ++n) s->step();
  EXPECT_GT(extent(), before * 1.01);
}
