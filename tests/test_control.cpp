// Controls of individual phases (SPEC section 5, control/phase_controls.hpp): a control changes
// only its phase's velocity before the drag and the mixture's momentum by its impulse alone; a
// prescribed velocity holds the particles and moves phase volume along u, conserving each
// phase; the far field pulls its phase's centre towards x0; the pattern field and the control
// particles act where they should; bad controls are refused naming the field.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "control/control_particles.hpp"
#include "control/pattern_field.hpp"
#include "core/error.hpp"
#include "io/simulation.hpp"
#include "render/image.hpp"
#include "render/png_writer.hpp"
#include "test_support.hpp"

using namespace mixsph;

namespace {

// A closed box of 1000 particles, three phases (the last two of different densities), mixed.
const char* kBox = R"({
  "name": "box",
  "phases": [ {"name": "red", "density": 1000}, {"name": "green", "density": 1000},
              {"name": "blue", "density": 700} ],
  "particles": {"spacing": 0.01},
  "time": {"end": 0.2, "frame_rate": 50},
  "model": {"gravity": [0, 0, 0]},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.1, 0.1], "fractions": [0.4, 0.35, 0.25]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.1, 0.1], "open": []} ]
})";

const std::string kAttract =
    R"(controls=[{"type": "attract", "phase": "green", "strength": 0.5, "center": [0.02, 0.05, 0.05]}])";

// Per particle id: alpha_k and u_k (K each).
struct PhaseState {
  std::map<Index, std::vector<Real>> alpha;
  std::map<Index, std::vector<Vec3>> uk;
};

PhaseState phaseState(const MixtureSolver& s) {
  PhaseState st;
  const Index K = s.phases().count();
  const auto id = s.store().get(s.fields().id);
  const auto alpha = s.store().get(s.fields().alpha);
  const auto uk = s.store().get(s.fields().uk);
  for (Index i = 0; i < s.particleCount(); ++i) {
    st.alpha[id[i]].assign(alpha.begin() + std::size_t(i) * K, alpha.begin() + std::size_t(i + 1) * K);
    st.uk[id[i]].assign(uk.begin() + std::size_t(i) * K, uk.begin() + std::size_t(i + 1) * K);
  }
  return st;
}

// sum_i sum_k alpha^n_k rho_k V0 u_k over the particles, alpha from `before`, u_k from `after`.
Vec3d momentum(const MixtureSolver& s, const PhaseState& before, const PhaseState& after) {
  const Index K = s.phases().count();
  const double V0 = s.params().restVolume();
  Vec3d p;
  for (const auto& [id, a] : before.alpha)
    for (Index k = 0; k < K; ++k) p += Vec3d(after.uk.at(id)[k]) * (double(a[k]) * s.phases().restDensities()[k] * V0);
  return p;
}

}  // namespace

TEST(Controls, AControlChangesOnlyItsPhaseBeforeTheDragAndTheMomentumByItsImpulse) {
  for (const double kd : {0.0, 10.0}) {
    SCOPED_TRACE(kd);
    const std::string drag = "model.drag.coefficient=" + std::to_string(kd);
    // Two runs of the same control, the second's ending after three steps: identical to then, the
    // fourth step with the control and without it from the same state.
    Simulation steered(test::sceneFromJson(kBox, {drag, kAttract}), "steered");
    MixtureSolver& b = steered.solver();
    const std::string end = "controls[0].end=" + std::to_string(2.5 * b.params().timeStep);
    Simulation twin(test::sceneFromJson(kBox, {drag, kAttract, end}), "twin");
    MixtureSolver& c = twin.solver();
    for (int n = 0; n < 3; ++n) {
      b.step();
      c.step();
    }
    ASSERT_EQ(phaseState(b).uk, phaseState(c).uk);
    const PhaseState before = phaseState(b);
    b.step();
    c.step();
    const PhaseState withControl = phaseState(b), without = phaseState(c);
    // The control field: phase 1 (green) only.
    const auto accel = b.store().get(b.fields().control);
    const Index K = 3;
    double impulseWeight = 0;
    Vec3d impulse;
    const auto id = b.store().get(b.fields().id);
    const double V0 = b.params().restVolume(), dt = b.params().timeStep;
    for (Index i = 0; i < b.particleCount(); ++i) {
      EXPECT_EQ(accel[std::size_t(i) * K + 0], Vec3{});
      EXPECT_EQ(accel[std::size_t(i) * K + 2], Vec3{});
      const Vec3d ai(accel[std::size_t(i) * K + 1]);
      impulse += ai * (double(before.alpha.at(id[i])[1]) * 1000.0 * V0 * dt);
      impulseWeight += norm(ai);
    }
    ASSERT_GT(impulseWeight, 0.0);
    if (kd == 0) {
      // No drag: the other phases' velocities bit for bit, the green one changed.
      std::size_t changed = 0;
      for (const auto& [pid, u] : without.uk) {
        EXPECT_EQ(withControl.uk.at(pid)[0], u[0]);
        EXPECT_EQ(withControl.uk.at(pid)[2], u[2]);
        changed += withControl.uk.at(pid)[1] != u[1];
      }
      EXPECT_GT(changed, without.uk.size() / 2);
    }
    // With or without drag, the phases' momentum differs by the impulse alone.
    const Vec3d dp = momentum(b, before, withControl) - momentum(b, before, without);
    RecordProperty("momentum_over_impulse_kd" + std::to_string(int(kd)), std::to_string(dp.x / impulse.x));
    EXPECT_LT(norm(dp - impulse), 1e-4 * norm(impulse)) << "dp " << dp.x << " " << dp.y << " " << dp.z << ", impulse "
                                                       << impulse.x << " " << impulse.y << " " << impulse.z;
  }
}

TEST(Controls, AttractionPullsItsPhasesCentreTowardsTheCentreAtEveryFrame) {
  // A closed box without gravity: the green phase's centre of volume moves towards x0 = (0.02,
  // 0.05, 0.05) at every frame, the red's away (the box is full).
  Simulation sim(test::sceneFromJson(kBox, {kAttract}), "attract");
  const Vec3d x0(0.02, 0.05, 0.05);
  auto centre = [&](Index k) {
    const MixtureDiagnostics d = diagnose(sim.solver());
    return d.centroid[k];
  };
  std::vector<double> distance{norm(centre(1) - x0)};
  const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
    if (f.frame > 0) distance.push_back(norm(centre(1) - x0));
  });
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_GE(distance.size(), 10u);
  for (std::size_t f = 1; f < distance.size(); ++f) EXPECT_LT(distance[f], distance[f - 1]) << "frame " << f;
  RecordProperty("distance_start_end_mm",
                 std::to_string(1e3 * distance.front()) + " -> " + std::to_string(1e3 * distance.back()));
  EXPECT_LT(distance.back(), 0.9 * distance.front());
  for (double e : r.maxVolumeError) EXPECT_LT(e, 1e-5);
}

namespace {

// Two phases split at x = 0.1 (red on the left), held in place, u along +x.
const char* kHeld = R"({
  "name": "held",
  "phases": [ {"name": "red", "density": 1000}, {"name": "green", "density": 1000} ],
  "particles": {"spacing": 0.01},
  "time": {"end": 0.5, "frame_rate": 10},
  "model": {"diffusion": 0.0001},
  "domain": {"min": [0, 0, 0], "max": [0.2, 0.06, 0.06]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.2, 0.06, 0.06], "fractions_below": [1, 0],
              "fractions_above": [0, 1], "plane": {"point": [0.1, 0, 0], "normal": [1, 0, 0]}} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.2, 0.06, 0.06], "open": []} ],
  "controls": [ {"type": "prescribed_velocity", "phase": "red",
                 "keyframes": [ {"time": 0, "velocity": [0.2, 0, 0]}, {"time": 0.25, "velocity": [0.2, 0, 0]},
                                {"time": 0.26, "velocity": [-0.2, 0, 0]} ]} ]
})";

}  // namespace

TEST(Controls, APrescribedVelocityHoldsTheParticlesAndMovesPhaseVolumeAlongU) {
  Simulation sim(test::sceneFromJson(kHeld), "held");
  MixtureSolver& s = sim.solver();
  std::map<Index, Vec3> start;
  std::map<Index, Real> startDensity;
  {
    const auto x = s.store().get(s.fields().x);
    const auto rho = s.store().get(s.fields().rho);
    const auto id = s.store().get(s.fields().id);
    for (Index i = 0; i < s.particleCount(); ++i) {
      start[id[i]] = x[i];
      startDensity[id[i]] = rho[i];
    }
  }
  const MixtureDiagnostics d0 = diagnose(s);
  std::vector<double> redX{d0.centroid[0].x};
  const RunResult r = sim.run({}, nullptr, nullptr, [&](const FrameRecord& f) {
    if (f.frame == 0) return;
    EXPECT_TRUE(s.heldLastStep());
    const auto x = s.store().get(s.fields().x);
    const auto u = s.store().get(s.fields().u);
    const auto rho = s.store().get(s.fields().rho);
    const auto id = s.store().get(s.fields().id);
    for (Index i = 0; i < s.particleCount(); ++i) {
      ASSERT_EQ(x[i], start.at(id[i])) << "particle " << id[i] << " moved";
      ASSERT_EQ(u[i], Vec3{});
      // The frames show the densities of frame 0 (a held step computes none, and its sort must
      // not leave its order in rho's storage).
      ASSERT_EQ(rho[i], startDensity.at(id[i])) << "particle " << id[i];
    }
    const MixtureDiagnostics d = diagnose(s);
    for (Index k = 0; k < 2; ++k) EXPECT_LT(std::abs(d.volume[k] / d0.volume[k] - 1), 1e-6) << "phase " << k;
    redX.push_back(d.centroid[0].x);
  });
  ASSERT_TRUE(r.completed) << r.failure;
  ASSERT_EQ(redX.size(), 6u);  // t = 0, 0.1, ..., 0.5
  // Along +x while u points along +x (to 0.25 s), back once it is reversed (at s = 0.01 m: 50.0,
  // 50.8, 54.6, 55.2, 51.1, 50.3 mm; slow at first, while the diffusion makes the band where
  // the phases mix, in which alone they move).
  RecordProperty("red_centroid_x_mm", std::to_string(1e3 * redX[0]) + " " + std::to_string(1e3 * redX[2]) + " " +
                                          std::to_string(1e3 * redX[5]));
  EXPECT_GT(redX[1], redX[0] + 5e-4);
  EXPECT_GT(redX[2], redX[1] + 5e-4);
  EXPECT_GT(redX[2], redX[0] + 3e-3);
  EXPECT_LT(redX[4], redX[3] - 5e-4);
  EXPECT_LT(redX[5], redX[4] - 5e-4);
  // The transport alone costs: no density, momentum time.
  EXPECT_EQ(s.lastStepTimes().momentum, 0.0);
}

TEST(Controls, ThePatternFieldFollowsTheImage) {
  // A 4 x 2 image, dark on its left half: c is 0 there, 1 on the right, and grad c points right.
  GreyImage img{4, 2, {0, 0, 1, 1, 0, 0, 1, 1}};
  PatternPlane plane{{0, 0, 0}, {1, 0, 0}, {0, 0, -1}, 0.4, 0.2};
  const PatternField field(img, plane, 0.0);
  EXPECT_NEAR(field.value({0.05, 0, -0.1}), 0.0, 1e-9);
  EXPECT_NEAR(field.value({0.35, 0.3, -0.1}), 1.0, 1e-9);  // the height above the plane does not matter
  EXPECT_NEAR(field.value({0.2, 0, -0.1}), 0.5, 1e-6);
  const Vec3d g = field.gradient({0.2, 0, -0.1});
  EXPECT_GT(g.x, 1.0);
  EXPECT_NEAR(g.y, 0.0, 1e-12);
  EXPECT_NEAR(g.z, 0.0, 1e-9);
  EXPECT_EQ(field.gradient({0.5, 0, -0.1}), Vec3d{});  // beyond the image
  // The rows run down the image, v up it: an image dark at its bottom row pulls towards -v.
  // (Filled by a loop: GCC 12's SLP vectoriser at -march=native with AVX-512 turns the
  // initializer list {1, 1, 1, 1, 0, 0, 0, 0} into eight ones.)
  GreyImage rows{2, 4, std::vector<float>(8, 0.0f)};
  for (int i = 0; i < 4; ++i) rows.value[i] = 1.0f;
  const PatternField up(rows, PatternPlane{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.2, 0.4}, 0.0);
  EXPECT_GT(up.gradient({0.1, 0.2, 0}).y, 1.0);
  // Blurring keeps the mean and smooths the step.
  const GreyImage b = blurred(img, 1.0, 0.0);
  EXPECT_GT(b.at(1, 0), 0.0);
  EXPECT_LT(b.at(2, 0), 1.0);
}

TEST(Controls, APatternPngIsReadAsGreyLevels) {
  const GreyImage img = readGreyPng(test::sourceDir() + "/data/pattern.png");
  EXPECT_EQ(img.width, 512);
  EXPECT_EQ(img.height, 256);
  double dark = 0;
  for (float v : img.value) dark += v < 0.5f;
  // The word covers some, not most, of the image.
  EXPECT_GT(dark / img.value.size(), 0.05);
  EXPECT_LT(dark / img.value.size(), 0.5);
  EXPECT_THROW(readGreyPng(test::sourceDir() + "/data/missing.png"), InputError);
}

namespace {

// The near field of `cp` on fluid particles at `points` (sorted by cell into `sorted`) holding
// phase 0 at the fractions `alpha`: the acceleration of phase 0 of each sorted particle (that of
// phase 1 must stay zero).
std::vector<Vec3> nearField(ControlParticles& cp, const UniformGrid& grid, const CubicSplineKernel& kernel, double t,
                            const std::vector<Vec3>& points, const std::vector<Real>& alpha, Vec3Columns& sorted,
                            int threads = 0) {
  CellSort sort;
  Vec3Columns raw(points);
  sort.sort({threads}, grid, Box{{-1e9, -1e9, -1e9}, {1e9, 1e9, 1e9}}, raw.view());
  sorted = Vec3Columns();
  const std::size_t n = points.size();
  std::vector<Real> a(2 * n), rhoM(n, 1000), rho(n, 1000);
  for (std::size_t k = 0; k < n; ++k) {
    const Index i = sort.order()[k];
    sorted.push_back(raw[i]);
    a[2 * k] = alpha[i], a[2 * k + 1] = 1 - alpha[i];
  }
  std::vector<Vec3> uk(2 * n), accel(2 * n);
  const std::vector<Real> rhoK{1000, 1000};
  ControlState s;
  s.time = t;
  s.phases = 2;
  s.rhoK = rhoK;
  s.threshold = Real(1e-6);
  s.V0 = Real(1e-6);
  s.grid = &grid;
  s.kernel = &kernel;
  s.x = sorted.view();
  s.cellStart = sort.cellStart();
  s.alpha = a;
  s.rhoM = rhoM;
  s.rho = rho;
  s.uk = uk;
  cp.add({threads}, s, 0, Real(1), accel);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(accel[2 * i + 1], Vec3{});
    out.push_back(accel[2 * i]);
  }
  return out;
}

}  // namespace

TEST(Controls, ControlParticlesPullTheirPhaseAndWeakenWhereItGathers) {
  // One control particle at the origin, fluid particles around it: the force on a particle
  // points to the control particle, and an empty neighbourhood (fake density 0) pulls
  // 1 / k3 = 10 times k2, a full one less.
  ControlParticles cp({{0, {{0, 0, 0}}}}, RigidMotion{}, 0, Real(2));
  const CubicSplineKernel kernel(Real(0.02));
  const UniformGrid grid({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, 0.02);
  auto accelerationAt = [&](const std::vector<Vec3>& points, Real alpha) {
    Vec3Columns sorted;
    auto out = nearField(cp, grid, kernel, 0, points, std::vector<Real>(points.size(), alpha), sorted);
    return std::make_pair(out, sorted);
  };
  const auto [lone, at] = accelerationAt({Vec3(0.01f, 0, 0)}, Real(1));
  EXPECT_NEAR(cp.fakeDensities()[0], 1e-6 * kernel.W(0.01f), 1e-9);
  const double expected = 2.0 / (cp.fakeDensities()[0] + 0.1) * std::cos(M_PI * 0.01 / (4 * 0.02));
  EXPECT_NEAR(lone[0].x, -expected, 1e-4 * expected);
  EXPECT_NEAR(lone[0].y, 0, 1e-9);
  // Beyond h: nothing.
  EXPECT_EQ(accelerationAt({Vec3(0.03f, 0, 0)}, Real(1)).first[0], Vec3{});
  // Surrounded by the phase: the fake density rises and each particle is pulled less.
  std::vector<Vec3> crowd;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -2; k <= 2; ++k)
        if (i || j || k) crowd.push_back(Vec3(0.005f * i, 0.005f * j, 0.005f * k));
  crowd[0] = Vec3(0.01f, 0, 0);
  const auto [crowded, sortedCrowd] = accelerationAt(crowd, Real(1));
  EXPECT_GT(cp.fakeDensities()[0], 0.5);
  for (std::size_t i = 0; i < crowd.size(); ++i)
    if (sortedCrowd[Index(i)] == Vec3(0.01f, 0, 0)) {
      EXPECT_LT(std::abs(crowded[i].x), 0.2 * expected);
    }
}

TEST(Controls, ControlParticlesMatchTheNearFieldSummedPairByPair) {
  // Random fluid with random fractions around two blended targets, one of them a dense
  // cluster whose neighbourhoods hold more candidates than a cell's buffer (the row-by-row
  // path): every fake density and force equals the SPEC sums over all pairs, in double.
  const double h = 0.02;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3d> sphere, cluster;
  for (int k = 0; k < 300; ++k) sphere.push_back({0.1 + 0.08 * u(rng), 0.1 + 0.08 * u(rng), 0.1 + 0.08 * u(rng)});
  for (int k = 0; k < 1500; ++k) cluster.push_back({0.2 + 0.01 * u(rng), 0.1 + 0.01 * u(rng), 0.1 + 0.01 * u(rng)});
  const std::vector<ControlTarget> targets{{0, sphere}, {1.0, cluster}};
  ControlParticles cp(targets, RigidMotion{}, 0.5, Real(3));
  const CubicSplineKernel kernel{Real(h)};
  const UniformGrid grid({0, 0, 0}, {0.3, 0.3, 0.3}, h);
  std::vector<Vec3> points;
  std::vector<Real> alpha;
  for (int k = 0; k < 6000; ++k) {
    points.push_back(Vec3(Real(0.3 * u(rng)), Real(0.3 * u(rng)), Real(0.3 * u(rng))));
    alpha.push_back(k % 7 == 0 ? Real(0) : Real(u(rng)));
  }
  for (const double t : {0.5, 1.2, 1.3}) {  // the sphere alone, then blending: placed, then reweighted
    Vec3Columns sorted;
    const std::vector<Vec3> a = nearField(cp, grid, kernel, t, points, alpha, sorted);
    std::vector<Real> sortedAlpha(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      for (std::size_t q = 0; q < points.size(); ++q)
        if (points[q] == sorted[Index(i)]) sortedAlpha[i] = alpha[q];
    const std::vector<double> w = cp.targetWeights(t);
    std::vector<Vec3d> cx;
    std::vector<double> cw, rho;
    for (std::size_t k = 0; k < targets.size(); ++k)
      if (w[k] > 0)
        for (const Vec3d& p : targets[k].points) cx.push_back(p), cw.push_back(w[k]);
    ASSERT_EQ(cp.positions().size(), Index(cx.size()));
    for (const Vec3d& c : cx) {
      double sum = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double r = norm(Vec3d(sorted[Index(i)]) - c);
        if (r < h) sum += sortedAlpha[i] * double(kernel.W(Real(r)));
      }
      rho.push_back(1e-6 * sum);
    }
    // The solver's control particles are sorted by cell: match them by position.
    std::map<std::array<Real, 3>, std::size_t> slot;
    for (std::size_t j = 0; j < cx.size(); ++j) slot[{Real(cx[j].x), Real(cx[j].y), Real(cx[j].z)}] = j;
    for (Index j = 0; j < cp.positions().size(); ++j) {
      const Vec3 p = cp.positions()[j];
      const std::size_t ref = slot.at({p.x, p.y, p.z});
      EXPECT_NEAR(cp.fakeDensities()[j], rho[ref], 1e-5 * rho[ref] + 1e-9);
      EXPECT_EQ(cp.weights()[j], Real(cw[ref]));
    }
    double worst = 0, largest = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      Vec3d f{};
      const Vec3d xi(sorted[Index(i)]);
      if (sortedAlpha[i] >= Real(1e-6))
        for (std::size_t j = 0; j < cx.size(); ++j) {
          const Vec3d d = xi - cx[j];
          const double r = norm(d);
          if (r < h && r > 1e-6 * h) f -= d * (cw[j] * 3 / (rho[j] + 0.1) * std::cos(M_PI * r / (4 * h)) / r);
        }
      worst = std::max(worst, norm(Vec3d(a[i]) - f));
      largest = std::max(largest, norm(f));
    }
    EXPECT_GT(largest, 1.0) << "t = " << t;
    EXPECT_LT(worst, 1e-4 * largest) << "t = " << t;
  }
}

TEST(Controls, TargetsFollowOneAnotherAndBlend) {
  ControlParticles cp({{0, {{0, 0, 0}}}, {1.0, {{1, 0, 0}}}, {2.0, {{2, 0, 0}}}}, RigidMotion{}, 0.5, Real(1));
  EXPECT_EQ(cp.targetWeights(0.5), (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(cp.targetWeights(1.25), (std::vector<double>{0.5, 0.5, 0}));
  EXPECT_EQ(cp.targetWeights(1.6), (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(cp.targetWeights(3.0), (std::vector<double>{0, 0, 1}));
  const ControlWindow w{1.0, 2.0, 0.25, 0.25};
  EXPECT_EQ(w.weight(0.9), 0.0);
  EXPECT_EQ(w.weight(1.0), 0.0);
  EXPECT_NEAR(w.weight(1.125), 0.5, 1e-12);
  EXPECT_EQ(w.weight(1.5), 1.0);
  EXPECT_NEAR(w.weight(1.875), 0.5, 1e-12);
  EXPECT_EQ(w.weight(2.0), 0.0);
  // A slow fade in, a sudden release.
  const ControlWindow slow{1.0, 2.0, 0.5, 0};
  EXPECT_NEAR(slow.weight(1.25), 0.5, 1e-12);
  EXPECT_EQ(slow.weight(1.999), 1.0);
  EXPECT_EQ(slow.weight(2.0), 0.0);
}

TEST(Controls, BadControlsAreRefusedNamingTheField) {
  const std::string attract = R"(controls=[{"type": "attract", "phase": "red", "strength": 1, "center": [0, 0, 0])";
  struct Case {
    std::vector<std::string> set;
    std::string path, what;
  };
  const std::vector<Case> cases{
      {{attract + "}]", "controls[0].phase=purple"}, "controls[0].phase", "unknown phase \"purple\"; valid: red"},
      {{attract + R"(, "start": 0.5, "end": 0.2}])"}, "controls[0].end", "must be after `start`"},
      {{attract + R"(, "end": 1, "ramp": 0.5, "release": 0.6}])"}, "controls[0].release", "must fit between"},
      {{attract + R"(, "region": [{"type": "box", "min": [0, 0, 0], "max": [0.1, 0, 0.1]}]}])"},
       "controls[0].region[0]", "no volume"},
      {{R"(controls=[{"type": "pattern", "phase": "red", "image": "/nowhere/p.png", "origin": [0, 0, 0],
            "width": 0.1, "height": 0.1, "strength": 1}])"},
       "controls[0].image", "/nowhere/p.png"},
      {{R"(controls=[{"type": "prescribed_velocity", "phase": "red", "velocity": [1, 0, 0]}])"}, "controls[0].type",
       "exactly two phases"},
      {{R"(controls=[{"type": "filter", "phase": "red", "drag": 10, "region": [{"type": "sphere", "center": [0, 0, 0],
            "radius": 0.0}]}])"},
       "controls[0].region[0].radius", ""},
      {{R"(controls=[{"type": "control_particles", "phase": "red", "strength": 1, "targets": [
            {"type": "sphere", "center": [0.05, 0.05, 0.05], "radius": 0.02, "time": 1},
            {"type": "sphere", "center": [0.05, 0.05, 0.05], "radius": 0.02, "time": 0.5}]}])"},
       "controls[0].targets[1].time", "out of time order"},
      {{attract + "}]", "model.type=equilibrium"}, "controls[0]", "dynamic model"},
  };
  for (const Case& c : cases) {
    const std::string e = test::inputErrorOf(kBox, c.set);
    EXPECT_NE(e.find("s.json: " + c.path + ":"), std::string::npos) << e;
    EXPECT_NE(e.find(c.what), std::string::npos) << e;
  }
  // From the command line: exit 2, the path, and no output folder.
  const std::string scene = test::testPath("bad_control.json");
  {
    schema::Json doc = schema::Json::parse(kBox);
    applyOverride(doc, attract + "}]");
    applyOverride(doc, "controls[0].phase=purple");
    std::ofstream(scene) << doc.dump(2);
  }
  const std::string out = test::testPath("bad_control_out");
  std::filesystem::remove_all(out);
  const test::Outcome o = test::runProgram("run '" + scene + "' -o '" + out + "'");
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("controls[0].phase"), std::string::npos) << o.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Controls, OneAndTwoThreadsGiveTheSameStateBitForBit) {
  // Every control is a gather: the far field, the control particles' fake densities and pulls,
  // the pattern's gradient, the filter's drag.
  const std::string controls = R"(controls=[
    {"type": "attract", "phase": "green", "strength": 0.5, "center": [0.02, 0.05, 0.05]},
    {"type": "control_particles", "phase": "red", "strength": 5, "targets": [
      {"type": "sphere", "center": [0.07, 0.05, 0.05], "radius": 0.02}]},
    {"type": "pattern", "phase": "blue", "image": ")" + test::sourceDir() + R"(/data/pattern.png",
     "origin": [0, 0, 0.1], "u_axis": [1, 0, 0], "v_axis": [0, 0, -1], "width": 0.1, "height": 0.05,
     "blur": 0.005, "strength": 0.05},
    {"type": "filter", "phase": "red", "drag": 100, "strength": 2, "region": [
      {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.03, 0.1]}]}])";
  std::vector<std::vector<Vec3>> states;
  for (int threads : {1, 2}) {
    Simulation sim(test::sceneFromJson(kBox, {controls}), "threads", ExecutionPolicy{threads});
    for (int n = 0; n < 30; ++n) sim.solver().step();
    const PhaseState st = phaseState(sim.solver());
    std::vector<Vec3> flat;
    for (const auto& [id, u] : st.uk) flat.insert(flat.end(), u.begin(), u.end());
    states.push_back(flat);
  }
  ASSERT_EQ(states[0].size(), states[1].size());
  for (std::size_t i = 0; i < states[0].size(); ++i) ASSERT_EQ(states[0][i], states[1][i]) << i;
}
