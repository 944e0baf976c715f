#include "experiments/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/simulation.hpp"
#include "mixture/diagnostics.hpp"

namespace mixsph {

namespace {

// A closed box; a column of fluid at rest in it. The viscosity is higher than the shipped
// scenes' (0.2 instead of 0.02): it damps the sloshing modes of a narrow column, which
// otherwise take seconds to die out, and does not enter the drift or the hydrostatic
// pressure (it acts on differences of the mixture velocity only).
const char* kColumn = R"({
  "name": "column",
  "phases": [ {"name": "light", "density": 500}, {"name": "medium", "density": 700}, {"name": "heavy", "density": 1200} ],
  "particles": {"spacing": 0.005},
  "time": {"step": 5e-5, "end": 1, "frame_rate": 100},
  "model": {"type": "dynamic", "viscosity": 0.2, "wall_viscosity": 0.2,
            "drag": {"coefficient": 200, "integration": "explicit"}, "diffusion": 0,
            "transport": {"correction": "lambda", "max_iterations": 2}},
  "domain": {"min": [0, 0, 0], "max": [0.1, 0.4, 0.1]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.3, 0.1],
              "fractions": [0.3333333333333333, 0.3333333333333333, 0.3333333333333334]} ],
  "walls": [ {"type": "tank", "min": [0, 0, 0], "max": [0.1, 0.4, 0.1], "open": []} ]
})";
// Reduced: a narrower, shorter column at twice the spacing (the time step keeps c dt / h).
const std::vector<std::string> kQuickColumn{"particles.spacing=0.01", "time.step=1e-4", "domain.max=[0.06,0.32,0.06]",
                                            "walls[0].max=[0.06,0.32,0.06]", "fluid[0].max=[0.06,0.24,0.06]"};

// A free cube of uniform mixture in empty space, without gravity or walls, so that nothing
// outside acts on its momentum. The drag is strong enough (relaxation time 4.4 ms) for the
// slip to be gone before a uniform slip's own instability grows: with one shared pressure,
// two interpenetrating phases in relative motion are unstable at short wavelengths (the
// two-fluid model's known ill-posedness) and only the drag holds them together; at k_d = 10 a
// closed box filled with such a mixture blew up after 0.045 s.
const char* kFreeCube = R"({
  "name": "slip",
  "phases": [ {"name": "light", "density": 500}, {"name": "heavy", "density": 1000} ],
  "particles": {"spacing": 0.005},
  "time": {"step": 1e-4, "end": 1, "frame_rate": 100},
  "model": {"type": "dynamic", "viscosity": 0, "wall_viscosity": 0.02, "gravity": [0, 0, 0],
            "drag": {"coefficient": 200, "integration": "explicit"}, "diffusion": 0,
            "transport": {"correction": "lambda", "max_iterations": 2}},
  "domain": {"min": [-0.1, -0.1, -0.1], "max": [0.2, 0.2, 0.2]},
  "fluid": [ {"type": "box", "min": [0, 0, 0], "max": [0.1, 0.1, 0.1], "fractions": [0.5, 0.5]} ],
  "walls": []
})";

// Lets a column settle from its initial lattice with the phases locked together (a huge
// implicit drag): the WCSPH column compresses under its weight and its pressure waves die
// down before the experiment's own drag is switched on.
void settle(MixtureSolver& s, double duration) {
  const SolverParams measured = s.params();
  SolverParams locked = measured;
  locked.drag = {1e6, DragIntegration::Implicit};
  locked.separation = 0;  // the equilibrium model's phases locked too
  s.changeParams(locked);
  const double end = s.time() + duration;
  while (s.time() < end) s.step();
  s.changeParams(measured);
}

// Particles whose height lies in [lo, hi).
auto heightBetween(const MixtureSolver& s, double lo, double hi) {
  return [&s, lo, hi](Index i) {
    const Real y = s.store().get(s.fields().x).y[i];
    return y >= lo && y < hi;
  };
}

}  // namespace

const char* integrationName(DragIntegration integration) {
  return integration == DragIntegration::Explicit ? "explicit" : "implicit";
}

TerminalDrift measureTerminalDrift(DragIntegration integration, bool quick, ExecutionPolicy policy, MixtureModel model,
                                   const std::vector<std::string>& overrides) {
  std::vector<std::string> set{std::string("model.drag.integration=") + integrationName(integration)};
  if (model == MixtureModel::Equilibrium) set.insert(set.end(), {"model.type=equilibrium", "model.separation=0.005"});
  if (quick) set.insert(set.end(), kQuickColumn.begin(), kQuickColumn.end());
  set.insert(set.end(), overrides.begin(), overrides.end());
  Simulation sim(experimentScene(kColumn, set, "terminal-drift"), "terminal-drift", policy);
  MixtureSolver& s = sim.solver();
  const Index K = s.phases().count();
  TerminalDrift r;
  r.kd = s.params().drag.coefficient;
  const double g = s.params().gravity.y, height = sim.scene().fluid[0].max.y;
  const auto& fractions = sim.scene().fluid[0].fractions;
  double rhoM0 = 0;
  for (Index k = 0; k < K; ++k) rhoM0 += fractions[k] * s.phases()[k].restDensity;
  // The slowest phase (the heaviest) relaxes at the rate k_d rho_m / rho_k.
  for (Index k = 0; k < K; ++k)
    r.relaxationTime = std::max(r.relaxationTime, s.phases()[k].restDensity / (r.kd * rhoM0));
  r.history.columns = {"time"};
  for (Index k = 0; k < K; ++k) r.history.columns.push_back("drift_" + s.phases()[k].name);

  // The middle third of the column: far from the floor and the surface, where the phases
  // pile up or run out.
  const auto middle = heightBetween(s, height / 3, 2 * height / 3);
  auto drift = [&](Index k) {
    const auto uk = s.store().get(s.fields().uk);
    const auto u = s.store().get(s.fields().u);
    return meanOver(s.particleCount(), middle, [&](Index i) { return double(uk[std::size_t(i) * K + k].y - u[i].y); });
  };
  auto expected = [&](Index k) {
    const auto rhoM = s.store().get(s.fields().rhoM);
    const double rhoK = s.phases()[k].restDensity;
    return meanOver(s.particleCount(), middle, [&](Index i) { return g * (rhoK - rhoM[i]) / (r.kd * rhoM[i]); });
  };

  settle(s, quick ? 0.3 : 0.4);
  // Five relaxation times to reach the terminal drift, then its average over a window long
  // enough to smooth the column's remaining pressure noise.
  const double start = s.time(), window = quick ? 0.3 : 0.4;
  r.measured.assign(K, 0.0);
  r.expected.assign(K, 0.0);
  std::uint64_t samples = 0, n = 0;
  while (s.time() - start < 5 * r.relaxationTime + window) {
    s.step();
    const bool sampling = s.time() - start >= 5 * r.relaxationTime;
    if (++n % 10 != 0 && !sampling) continue;
    std::vector<double> row{s.time() - start};
    for (Index k = 0; k < K; ++k) row.push_back(drift(k));
    if (n % 10 == 0) r.history.add(row);
    if (!sampling) continue;
    ++samples;
    for (Index k = 0; k < K; ++k) {
      r.measured[k] += row[1 + k];
      r.expected[k] += expected(k);
    }
  }
  r.time = s.time() - start;
  r.window = window;
  for (Index k = 0; k < K; ++k) {
    r.density.push_back(s.phases()[k].restDensity);
    r.measured[k] /= double(samples);
    r.expected[k] /= double(samples);
  }
  return r;
}

DragRelaxation measureDragRelaxation(DragIntegration integration, bool quick, ExecutionPolicy policy,
                                     const std::vector<std::string>& overrides) {
  std::vector<std::string> set{std::string("model.drag.integration=") + integrationName(integration)};
  if (quick) set.push_back("particles.spacing=0.01");
  set.insert(set.end(), overrides.begin(), overrides.end());
  Simulation sim(experimentScene(kFreeCube, set, "drag-relaxation"), "drag-relaxation", policy);
  MixtureSolver& s = sim.solver();
  const Index n = s.particleCount();
  const double rho1 = s.phases()[0].restDensity, rho2 = s.phases()[1].restDensity;
  const double a1 = 0.5, a2 = 0.5, rhoM = a1 * rho1 + a2 * rho2;
  const double kd = s.params().drag.coefficient, dt = s.params().timeStep;
  DragRelaxation r;
  r.analyticRate = kd * rhoM * (a2 / rho1 + a1 / rho2);
  r.stepFactor = integration == DragIntegration::Explicit ? 1 - r.analyticRate * dt : 1 / (1 + r.analyticRate * dt);

  // An initial slip along x without momentum: alpha_1 rho_1 u_1 + alpha_2 rho_2 u_2 = 0.
  const double slip0 = 0.1, u1 = slip0 * a2 * rho2 / rhoM, u2 = -slip0 * a1 * rho1 / rhoM;
  {
    const auto uk = s.mutableStore().get(s.fields().uk);
    for (Index i = 0; i < n; ++i) {
      uk[std::size_t(i) * 2 + 0] = Vec3(Real(u1), 0, 0);
      uk[std::size_t(i) * 2 + 1] = Vec3(Real(u2), 0, 0);
    }
  }
  auto slip = [&] {
    const auto uk = s.store().get(s.fields().uk);
    return meanOver(
        n, [](Index) { return true; },
        [&](Index i) { return double(uk[std::size_t(i) * 2].x - uk[std::size_t(i) * 2 + 1].x); });
  };
  // Momentum along x, and the scale it is measured against: the phases' momenta together,
  // sum_k |alpha_k rho_k u_k| V0 over the particles.
  const double scale = 2 * a1 * rho1 * std::abs(u1) * double(n) * s.params().restVolume();
  const double momentum0 = diagnose(s).momentum.x;
  r.history.columns = {"time", "slip", "analytic_slip", "momentum_rel_change"};
  r.history.add({0, slip0, slip0, 0});
  const int steps = int(std::lround((quick ? 2.0 : 3.0) / (r.analyticRate * dt)));  // two or three e-foldings
  double previous = slip0, factorSum = 0, previousMomentum = 0;
  for (int step = 1; step <= steps; ++step) {
    s.step();
    ++r.steps;
    r.parts += std::uint64_t(s.lastPressure().substeps);
    const double w = slip();
    factorSum += w / previous;
    previous = w;
    const double momentum = (diagnose(s).momentum.x - momentum0) / scale;
    r.maxMomentumError = std::max(r.maxMomentumError, std::abs(momentum));
    r.maxStepMomentumError = std::max(r.maxStepMomentumError, std::abs(momentum - previousMomentum));
    previousMomentum = momentum;
    if (step % 2 == 0 || step == steps)
      r.history.add({s.time(), w, slip0 * std::exp(-r.analyticRate * s.time()), momentum});
  }
  r.measuredStepFactor = factorSum / steps;
  r.fittedRate = -std::log(previous / slip0) / s.time();
  return r;
}

Hydrostatic measureHydrostatic(bool twoLayers, bool quick, ExecutionPolicy policy,
                               const std::vector<std::string>& overrides) {
  // One layer: a 1:1 mixture of two phases of equal density. Two layers: pure heavy under
  // pure light. In neither may the fractions change at rest.
  std::vector<std::string> set{"model.drag.coefficient=10", "model.drag.integration=implicit",
                               R"(phases=[{"name":"a","density":1000},{"name":"b","density":1000}])",
                               "fluid[0].fractions=[0.5,0.5]"};
  if (twoLayers)
    set = {"model.drag.coefficient=10",
           "model.drag.integration=implicit",
           R"(phases=[{"name":"light","density":500},{"name":"heavy","density":1000}])",
           "fluid[0].fractions=[0,1]",
           "fluid[0].max=[0.1,0.15,0.1]",
           R"(fluid[1]={"type":"box","min":[0,0.15,0],"max":[0.1,0.3,0.1],"fractions":[1,0]})"};
  if (quick) set.insert(set.end(), {"particles.spacing=0.01", "time.step=1e-4"});
  set.insert(set.end(), overrides.begin(), overrides.end());
  Simulation sim(experimentScene(kColumn, set, "hydrostatic"), "hydrostatic", policy);
  MixtureSolver& s = sim.solver();
  const Index n = s.particleCount();
  const double g = -s.params().gravity.y, h = s.params().supportRadius();
  const double surface = twoLayers ? sim.scene().fluid[1].max.y : sim.scene().fluid[0].max.y;
  const double interface = twoLayers ? sim.scene().fluid[0].max.y : surface;
  const double rhoTop = s.phases()[0].restDensity, rhoBottom = s.phases()[twoLayers ? 1 : 0].restDensity;
  auto expectedPressure = [&](double y) {
    return y >= interface ? rhoTop * g * (surface - y)
                          : rhoTop * g * (surface - interface) + rhoBottom * g * (interface - y);
  };
  // Fractions at the start, by particle id: the solver reorders the particles every step.
  const Index K = s.phases().count();
  std::vector<Real> alpha0(std::size_t(n) * K);
  {
    const auto alpha = s.store().get(s.fields().alpha);
    const auto id = s.store().get(s.fields().id);
    for (Index i = 0; i < n; ++i)
      for (Index k = 0; k < K; ++k) alpha0[std::size_t(id[i]) * K + k] = alpha[std::size_t(i) * K + k];
  }

  // Time-averaged pressure in layers one support radius thick (two layers of particles: on a
  // lattice, alternate layers of particles settle at alternately higher and lower pressure),
  // over the second half of the run, and the expected pressure averaged over the same
  // particles.
  const double duration = quick ? 0.4 : 0.6;
  const Index bins = Index(std::ceil(surface / h));
  std::vector<double> pSum(bins, 0.0), expectedSum(bins, 0.0), ySum(bins, 0.0), count(bins, 0.0);
  double samples = 0, densityErrorSum = 0;
  Hydrostatic r;
  while (s.time() < duration) {
    s.step();
    const auto alpha = s.store().get(s.fields().alpha);
    const auto id = s.store().get(s.fields().id);
    for (Index i = 0; i < n; ++i)
      for (Index k = 0; k < K; ++k)
        r.maxAlphaChange = std::max(
            r.maxAlphaChange, double(std::abs(alpha[std::size_t(i) * K + k] - alpha0[std::size_t(id[i]) * K + k])));
    if (s.time() < duration / 2) continue;
    const auto x = s.store().get(s.fields().x);
    const auto p = s.store().get(s.fields().p);
    for (Index i = 0; i < n; ++i) {
      const Index b = std::min(bins - 1, Index(std::max(0.0, double(x.y[i]) / h)));
      pSum[b] += p[i];
      expectedSum[b] += expectedPressure(x.y[i]);
      ySum[b] += x.y[i];
      count[b] += 1;
    }
    const MixtureDiagnostics d = diagnose(s);
    densityErrorSum += d.meanDensityError;
    r.maxSpeed = std::max(r.maxSpeed, d.maxSpeed);
    samples += 1;
  }
  r.meanDensityError = densityErrorSum / samples;
  r.profile.columns = {"height", "pressure", "expected_pressure"};
  for (Index b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    const double y = ySum[b] / count[b], p = pSum[b] / count[b], expected = expectedSum[b] / count[b];
    r.profile.add({y, p, expected});
    // Below the surface layer (two support radii deep).
    if (y < surface - 2 * h) r.maxRelativeError = std::max(r.maxRelativeError, std::abs(p - expected) / expected);
  }
  return r;
}

Separation measureSeparation(const MixtureSolver& s) {
  const MixtureDiagnostics d = diagnose(s);
  const auto x = s.store().get(s.fields().x);
  const auto a = s.store().get(s.fields().alpha);
  const Index K = s.phases().count();
  double above = 0, total = 0;
  for (Index i = 0; i < s.particleCount(); ++i) {
    const double light = a[std::size_t(i) * K];
    total += light;
    if (x.y[i] > d.centroid[1].y) above += light;
  }
  return {total > 0 ? above / total : 0, d.centroid[0].y - d.centroid[1].y};
}

double massAbove(const MixtureSolver& s, double height) {
  const auto x = s.store().get(s.fields().x);
  const auto a = s.store().get(s.fields().alpha);
  const auto rhoK = s.phases().restDensities();
  const Index K = s.phases().count();
  double mass = 0;
  for (Index i = 0; i < s.particleCount(); ++i)
    if (x.y[i] > height)
      for (Index k = 0; k < K; ++k) mass += double(a[std::size_t(i) * K + k]) * double(rhoK[k]);
  return mass * s.params().restVolume();
}

UnmixingStart measureUnmixingStart(MixtureSolver& s, double sprayHeight) {
  UnmixingStart r{std::numeric_limits<double>::infinity(), 0};
  for (int step = 1; s.time() < 0.4 - 1e-9; ++step) {
    s.step();
    if (step % 20 == 0 && !std::isfinite(r.separationTime) && measureSeparation(s).lightAboveHeavy >= 0.95)
      r.separationTime = s.time();
  }
  r.sprayMass = massAbove(s, sprayHeight);
  return r;
}

}  // namespace mixsph
