// The hot stages of a step, each timed alone on a block of fluid at rest-like density:
// a jittered lattice of N particles with two phases of random fractions and drift, no walls.
// Counters report particles per second; run with --benchmark_counters_tabular=true.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "boundaries/particle_walls.hpp"
#include "mixture/density_pressure.hpp"
#include "mixture/mixture_solver.hpp"
#include "mixture/pair_forces.hpp"
#include "mixture/pressure_solve.hpp"
#include "neighbors/cell_sort.hpp"
#include "transport/lambda_correction.hpp"
#include "transport/outflow_limiter.hpp"

using namespace mixsph;

namespace {

// A cube of about n particles at spacing 0.005, with 1% jitter, a mixture whose fractions
// vary smoothly through the block (with pure regions, so the correction has work to do); a
// few steps are taken so the drift is developed.
std::unique_ptr<MixtureSolver> makeBlock(Index n, TransportCorrection correction) {
  const int side = int(std::round(std::cbrt(double(n))));
  const double s = 0.005;
  SolverParams p;
  p.spacing = s;
  p.timeStep = 1e-4;
  p.drag.coefficient = 0.01;
  p.diffusion = 0.001;
  p.transport.correction = correction;
  p.gravity = {0, -9.81, 0};
  p.domain = Box{{-0.1, -0.1, -0.1}, {side * s + 0.1, side * s + 0.1, side * s + 0.1}};
  InitialFluid fluid;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.01 * s, 0.01 * s);
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        fluid.x.emplace_back(Real((i + 0.5) * s + jitter(rng)), Real((j + 0.5) * s + jitter(rng)),
                             Real((k + 0.5) * s + jitter(rng)));
        fluid.u.emplace_back();
        const double a = std::clamp(0.5 + 0.8 * std::sin(0.3 * i) * std::cos(0.2 * j + 0.1 * k), 0.0, 1.0);
        fluid.alpha.push_back(Real(a));
        fluid.alpha.push_back(Real(1 - a));
      }
  PhaseTable phases({Phase{"light", 500, {}}, Phase{"heavy", 1000, {}}});
  auto solver =
      std::make_unique<MixtureSolver>(p, phases, fluid, std::make_unique<ParticleWalls>(BoundaryParticles()));
  for (int i = 0; i < 3; ++i) solver->step();
  return solver;
}

MixtureSolver& block(Index n, TransportCorrection c = TransportCorrection::Lambda) {
  static std::map<std::pair<Index, int>, std::unique_ptr<MixtureSolver>> cache;
  auto& s = cache[{n, int(c)}];
  if (!s) s = makeBlock(n, c);
  return *s;
}

void report(benchmark::State& state, Index n) {
  state.counters["particles/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["N"] = double(n);
}

void BM_Step(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  for (auto _ : state) s.step();
  report(state, s.particleCount());
}

void BM_CellSort(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  const auto x = s.store().get(s.fields().x);
  CellSort sort;
  const double h = s.params().supportRadius();
  const UniformGrid grid(s.params().domain.lo, s.params().domain.hi, h);
  for (auto _ : state) {
    sort.sort(s.policy(), grid, s.params().domain, x);
    benchmark::DoNotOptimize(sort.order().data());
  }
  report(state, s.particleCount());
}

void BM_NeighborList(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  const auto x = s.store().get(s.fields().x);
  const double h = s.params().supportRadius();
  const UniformGrid grid(s.params().domain.lo, s.params().domain.hi, h);
  CellSort sort;
  sort.sort(s.policy(), grid, s.params().domain, x);  // already sorted: identity order
  NeighborList list;
  for (auto _ : state) list.buildSorted(s.policy(), grid, Real(h), x, sort.cellStart(), x, sort.cellStart(), true);
  report(state, s.particleCount());
  state.counters["pairs/particle"] = double(list.pairCount()) / s.particleCount();
}

void BM_Density(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  std::vector<Real> ratio(s.particleCount());
  for (auto _ : state)
    computeDensityRatio(s.policy(), s.kernel(), Real(s.params().restVolume()), s.neighbors(),
                        s.store().get(s.fields().x), ratio);
  report(state, s.particleCount());
}

std::vector<Real> solvePoints(const MixtureSolver& s) {
  const FieldStore& st = s.store();
  const FluidFields& f = s.fields();
  std::vector<Real> points(std::size_t(s.particleCount()) * kSolvePointReals);
  writeSolvePoints(s.policy(), Real(s.params().restVolume()), st.get(f.x), st.get(f.rho), st.get(f.rhoM), points);
  return points;
}

void BM_PairForces(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  const FieldStore& st = s.store();
  const FluidFields& f = s.fields();
  std::vector<Vec3> force(s.particleCount());
  const Real h = s.kernel().supportRadius();
  const PairForceParams c{Real(0.02), Real(0.01) * h * h, Real(s.params().restVolume())};
  // The records of x_j and V_j, as the solver passes them (the transport's with WCSPH).
  const std::vector<Real> records = solvePoints(s);
  for (auto _ : state)
    computePairForces(s.policy(), s.kernel(), c, s.neighbors(), st.get(f.x), st.get(f.u), st.get(f.rho), st.get(f.p),
                      st.get(f.rhoM), force, records);
  report(state, s.particleCount());
}

// The two pair loops that DFSPH's solves evaluate once each per iteration, on the block's
// pressures and velocities: the pressure force and the divergence of the predicted velocities.
void BM_SolvePressureForce(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  const std::vector<Real> points = solvePoints(s);
  std::vector<Vec3> force(s.particleCount());
  for (auto _ : state)
    computePressureForce(s.policy(), s.kernel(), s.neighbors(), points, s.store().get(s.fields().p), force);
  report(state, s.particleCount());
}

void BM_SolveDivergence(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  const std::vector<Real> points = solvePoints(s);
  const std::vector<Vec3> wallGrad(s.particleCount());
  std::vector<Real> div(s.particleCount());
  // The block's velocities as the solves' velocity records.
  const auto u = s.store().get(s.fields().u);
  std::vector<Real> v(std::size_t(s.particleCount()) * kVelocityRecordReals);
  for (Index i = 0; i < s.particleCount(); ++i) setVelocityRecord(v, i, u[i]);
  for (auto _ : state)
    computeVelocityDivergence(s.policy(), s.kernel(), Real(s.params().restVolume()), s.neighbors(), points, v, wallGrad,
                              {}, div);
  report(state, s.particleCount());
}

void BM_TransportNone(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  const TransportInputs in = s.prepareTransport();
  std::vector<Real> next(in.alpha.size());
  for (auto _ : state) predictUnscaled(s.policy(), in, next);
  report(state, s.particleCount());
}

// The lambda correction on `in`; keep: the first prediction's fluxes kept for the corrections,
// or evaluated again (the default).
void timeLambda(benchmark::State& state, const MixtureSolver& s, const TransportInputs& in, bool keep) {
  std::vector<Real> next(in.alpha.size());
  LambdaCorrection lambda(2, keep);
  TransportReport r;
  for (auto _ : state) lambda.predict(s.policy(), in, next, r);
  report(state, s.particleCount());
  state.counters["corrected"] = r.correctedParticles;
}

template <bool Keep>
void BM_TransportLambda(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  timeLambda(state, s, s.prepareTransport(), Keep);
}

// The one-pass outflow limiter on `in`.
void timeLimiter(benchmark::State& state, const MixtureSolver& s, const TransportInputs& in) {
  std::vector<Real> next(in.alpha.size());
  OutflowLimiter limiter;
  TransportReport r;
  for (auto _ : state) limiter.predict(s.policy(), in, next, r);
  report(state, s.particleCount());
  state.counters["corrected"] = r.correctedParticles;
}

void BM_TransportLimiter(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  timeLimiter(state, s, s.prepareTransport());
}

// The correction where a quarter of the particles would go negative (as in a splash: at 0.5 s
// transport.json has a third): the block's drift replaced by one of random direction at
// 60 m/s times alpha_0, which pushes the phases out of the particles they are scarce in.
std::vector<Vec3> splashDrift(const TransportInputs& in) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  std::vector<Vec3> drift(in.drift.size());
  for (std::size_t i = 0; i < drift.size(); ++i) {
    const Vec3 d(g(rng), g(rng), g(rng));
    drift[i] = d * (Real(60) * in.alpha[2 * i] / norm(d));
  }
  return drift;
}

template <bool Keep>
void BM_TransportLambdaSplash(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  TransportInputs in = s.prepareTransport();
  const std::vector<Vec3> drift = splashDrift(in);
  in.drift = drift;
  timeLambda(state, s, in, Keep);
}

// The limiter on the same splash (its "corrected" counter: the particles it limits).
void BM_TransportLimiterSplash(benchmark::State& state) {
  MixtureSolver& s = block(Index(state.range(0)));
  TransportInputs in = s.prepareTransport();
  const std::vector<Vec3> drift = splashDrift(in);
  in.drift = drift;
  timeLimiter(state, s, in);
}

constexpr int64_t k65K = 65600, k1M = 1000000;

}  // namespace

BENCHMARK(BM_Step)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CellSort)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_NeighborList)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Density)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PairForces)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SolvePressureForce)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SolveDivergence)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransportNone)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransportLambda<true>)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransportLambda<false>)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransportLambdaSplash<true>)->Arg(k65K)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransportLambdaSplash<false>)->Arg(k65K)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransportLimiter)->Arg(k65K)->Arg(k1M)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TransportLimiterSplash)->Arg(k65K)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
