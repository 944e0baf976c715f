#include "mixture/mixture_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "mixture/density_pressure.hpp"
#include "mixture/pair_forces.hpp"
#include "mixture/phase_velocities.hpp"
#include "mixture/pressure_solve.hpp"

namespace mixsph {

namespace {

// The grid covers the domain and a margin for the walls around it (they may lie outside).
UniformGrid makeGrid(const SolverParams& params, ConstVec3ArrayView wallPoints) {
  Vec3d lo = params.domain.lo, hi = params.domain.hi;
  for (Index b = 0; b < wallPoints.size(); ++b) {
    lo = cwiseMin(lo, Vec3d(wallPoints[b]));
    hi = cwiseMax(hi, Vec3d(wallPoints[b]));
  }
  const double h = params.supportRadius();
  return UniformGrid(lo - Vec3d(2 * h, 2 * h, 2 * h), hi + Vec3d(2 * h, 2 * h, 2 * h), h);
}

}  // namespace

MixtureSolver::MixtureSolver(const SolverParams& params, PhaseTable phases, InitialFluid fluid,
                             std::unique_ptr<BoundaryModel> walls, ExecutionPolicy policy)
    : params_(params),
      phases_(std::move(phases)),
      policy_(policy),
      kernel_(Real(params.supportRadius())),
      walls_(std::move(walls)),
      transport_(params.transport),
      dt_(params.timeStep),
      dtLast_(params.timeStep) {
  const Index K = phases_.count();
  fields_.x = store_.addColumns("x");
  fields_.alpha = store_.add<Real>("alpha", K);
  fields_.uk = store_.add<Vec3>("uk", K);
  fields_.u = store_.add<Vec3>("u");
  fields_.rhoM = store_.add<Real>("rhoM");
  fields_.id = store_.add<Index>("id");
  fields_.rho = store_.add<Real>("rho", 1, FieldRole::Scratch);
  // DFSPH keeps the pressure from step to step: the density solve starts from a share of it.
  fields_.p = store_.add<Real>("p", 1, params_.pressure == PressureSolver::Dfsph ? FieldRole::State : FieldRole::Scratch);
  fields_.f = store_.add<Vec3>("f", 1, FieldRole::Scratch);
  // With two phases the one drift per particle takes the force's storage: the velocity update
  // reads a particle's force before it writes its drift, and no one reads the force after.
  fields_.drift = K == 2 ? fields_.f : store_.add<Vec3>("drift", K - 1, FieldRole::Scratch);
  fields_.alphaNext = store_.add<Real>("alphaNext", K, FieldRole::Scratch);
  if (params_.pressure == PressureSolver::Dfsph) addIncompressibleFields();
  if (K == 2 && !params_.transport.keepFluxes)
    fields_.fluxPoints =
        fields_.points.valid() ? fields_.points : store_.add<Real>("fluxPoints", kRecordReals, FieldRole::Scratch);

  const Index n = Index(fluid.x.size());
  initialCount_ = n;
  emittedVolume_.assign(K, 0.0);
  removedVolume_.assign(K, 0.0);
  store_.resize(n);
  auto x = store_.get(fields_.x);
  auto alpha = store_.get(fields_.alpha);
  auto uk = store_.get(fields_.uk);
  auto u = store_.get(fields_.u);
  auto id = store_.get(fields_.id);
  for (Index i = 0; i < n; ++i) {
    x.set(i, fluid.x[i]);
    u[i] = fluid.u.empty() ? Vec3{} : fluid.u[i];
    id[i] = i;
    for (Index k = 0; k < K; ++k) {
      alpha[std::size_t(i) * K + k] = fluid.alpha[std::size_t(i) * K + k];
      uk[std::size_t(i) * K + k] = u[i];
    }
  }
  // The initial state is in the store now; its copy goes before the lists are allocated.
  fluid = InitialFluid{};
  updateFromFractions();

  grid_ = makeGrid(params_, walls_->particlePositions());
  walls_->prepare(policy_, grid_, kernel_, Real(params_.spacing));
  // Frame 0 shows densities and pressures: evaluate them for the initial state.
  sortAndFindNeighbors();
  computeDensityAndPressure();
  checkHealth();
}

void MixtureSolver::step() {
  if (const std::optional<Vec3d> held = heldVelocity()) {
    stepHeld(*held);
    return;
  }
  heldLast_ = false;
  // The step of the scene in parts (one with WCSPH): before each, the rest of the step in as many
  // equal parts as the velocities allow (substepCount), so that the last one ends on the step.
  StageTimes sum;
  double done = 0;
  int substeps = 0;
  while (done < params_.timeStep * (1 - 1e-9)) {
    const double rest = params_.timeStep - done;
    const PartCount count = substepCount(rest);
    dt_ = rest / double(count.parts);
    if (params_.pressure == PressureSolver::Dfsph) ++pressureReport_.partsSetBy[std::size_t(count.bound)];
    subTime_ = done;
    sum += advance();
    done += dt_;
    ++substeps;
  }
  subTime_ = 0;
  ++steps_;
  times_ = sum;
  pressureReport_.substeps = substeps;
}

StageTimes MixtureSolver::advance() {
  controlMs_ = 0;
  Stopwatch total;
  StageTimes t;
  {
    ScopedTimer s(t.neighbors);
    if (!emitters_.empty()) emitFluid();  // 0. emitters insert fluid
    sortAndFindNeighbors();               // 1. sort into the grid (sinks remove fluid), neighbour lists
  }
  const bool incompressible = params_.pressure == PressureSolver::Dfsph;
  {
    ScopedTimer s(t.density);
    computeDensityAndPressure();  // 2-3. Eq. 11, 12 (DFSPH: Eq. 11, then its two solves)
    if (incompressible) {
      prepareSolves();
      const bool held = params_.incompressible.divergenceSolve && solveDivergence();
      computeViscousForces();
      solveDensity(held);
    }
  }
  {
    ScopedTimer s(t.momentum);
    if (!incompressible) computeForces(store_.get(fields_.f), true);  // 4. Eq. 13, 14
    updateVelocities();  // 5-6. Eq. 15, 16 (or the equilibrium drift)
    advect();            // 7.
  }
  {
    ScopedTimer s(t.transport);
    transportPhases();      // 8. Algorithm 2
    updateFromFractions();  // 9. normalised fractions -> rho_m, m
  }
  t.step = total.milliseconds();
  t.control = controlMs_;
  dtLast_ = dt_;
  checkHealth();
  return t;
}

void MixtureSolver::addControl(std::unique_ptr<PhaseControl> control) {
  if (steps_ > 0) throw std::logic_error("addControl: before the first step");
  if (control->phase() >= phases_.count()) throw std::invalid_argument("addControl: no such phase");
  if (control->prescribedVelocity(0) && phases_.count() != 2)
    throw std::invalid_argument("addControl: a prescribed velocity needs two phases");
  if (controls_.empty()) fields_.control = store_.add<Vec3>("control", phases_.count(), FieldRole::Scratch);
  controls_.push_back(std::move(control));
}

std::optional<Vec3d> MixtureSolver::heldVelocity() const {
  const double t = time();
  std::optional<Vec3d> held;
  for (const auto& c : controls_)
    if (const std::optional<Vec3d> u = c->prescribedVelocity(t)) {
      const double w = c->window().weight(t);
      const double sign = c->phase() == 0 ? 1.0 : -1.0;  // stated for phase 0 below
      if (c->window().start <= t && t < c->window().end) held = held.value_or(Vec3d{}) + *u * (w * sign);
    }
  return held;
}

void MixtureSolver::stepHeld(const Vec3d& velocity) {
  // Held in place (static geometry transport, SPEC section 5): the mixture velocity is 0 and
  // the phase velocities are prescribed, u_0 = (1 - (alpha_0 - alpha_1)) u = 2 alpha_1 u and
  // u_1 = -2 alpha_0 u, so that alpha_0 u_0 + alpha_1 u_1 = 0 exactly (the paper's
  // u_1 = -(1 - (alpha_0 - alpha_1)) u as printed would give a mixture velocity of
  // 2 alpha_1 (alpha_0 - alpha_1) u, against its own u_m = 0). The drift is then alpha_0 u_0.
  dt_ = params_.timeStep;  // a held step is never taken in parts
  pressureReport_.substeps = 1;
  Stopwatch total;
  StageTimes t;
  {
    ScopedTimer s(t.neighbors);
    // Nothing moves, so the lists of the last held step still hold (but for fluid poured in).
    if (!heldLast_ || !emitters_.empty() || walls_->moves()) {
      if (!emitters_.empty()) emitFluid();
      sortAndFindNeighbors(/*densityFollows=*/false);  // a held step keeps rho: it computes no density
    }
  }
  {
    ScopedTimer s(t.transport);
    const auto alpha = std::as_const(store_).get(fields_.alpha);
    const auto uk = store_.get(fields_.uk);
    const auto u = store_.get(fields_.u);
    const auto drift = store_.get(fields_.drift);
    const Vec3 v(velocity);
    forEachParticle(policy_, store_.size(), [&](Index i) {
      const Real a0 = alpha[2 * std::size_t(i)], a1 = alpha[2 * std::size_t(i) + 1];
      uk[2 * std::size_t(i)] = v * (2 * a1);
      uk[2 * std::size_t(i) + 1] = v * (-2 * a0);
      u[i] = Vec3{};
      drift[i] = uk[2 * std::size_t(i)] * a0;
    });
    transportPhases();
    updateFromFractions();
    forEachParticle(policy_, store_.size(), [&](Index i) { u[i] = Vec3{}; });
  }
  ++steps_;
  heldLast_ = true;
  t.step = total.milliseconds();
  times_ = t;
  checkHealth();
}

std::span<const Vec3> MixtureSolver::controlAccelerations() {
  const double t = time();
  bool active = false;
  for (const auto& c : controls_) active = active || c->window().weight(t) > 0;
  if (!active) return {};
  ScopedTimer timer(controlMs_);
  const FieldStore& s = store_;
  const auto accel = store_.get(fields_.control);
  forEachParticle(policy_, store_.size(), [&](Index i) {
    for (Index k = 0; k < phases_.count(); ++k) accel[std::size_t(i) * phases_.count() + k] = Vec3{};
  });
  ControlState state;
  state.time = t;
  state.dt = Real(dt_);
  state.phases = phases_.count();
  state.rhoK = phases_.restDensities();
  state.threshold = Real(params_.phaseThreshold);
  state.V0 = Real(params_.restVolume());
  state.grid = &grid_;
  state.kernel = &kernel_;
  state.x = s.get(fields_.x);
  state.cellStart = sort_.cellStart();
  state.alpha = s.get(fields_.alpha);
  state.rhoM = s.get(fields_.rhoM);
  state.rho = s.get(fields_.rho);
  state.uk = s.get(fields_.uk);
  state.f = s.get(fields_.f);
  state.gravity = Vec3(params_.gravity);
  for (const auto& c : controls_)
    if (const double w = c->window().weight(t); w > 0) c->addAcceleration(policy_, state, Real(w), accel);
  return accel;
}

void MixtureSolver::sortAndFindNeighbors(bool densityFollows) {
  // Fluid is removed a support radius beyond the domain: a particle pressed against a wall
  // that coincides with the domain's face may cross that face by a fraction of s.
  const double h = params_.supportRadius();
  const Box keep{params_.domain.lo - Vec3d(h, h, h), params_.domain.hi + Vec3d(h, h, h)};
  walls_->moveTo(policy_, grid_, time());  // moving walls at t^n
  // The cells' keys in alphaNext's storage: it holds the fractions before the last transport,
  // which nothing reads again. The order in rho's where the density computes rho again after the
  // neighbour search.
  sort_.sort(policy_, grid_, keep, std::as_const(store_).get(fields_.x), sinks_,
             store_.scratchAs<Index>(fields_.alphaNext),
             densityFollows ? store_.scratchAs<Index>(fields_.rho) : std::span<Index>{});
  if (sort_.removedCount() > 0) {
    // The removed particles' volumes, for the accounting (io/stats_writer.hpp), and who took them.
    const Index K = phases_.count();
    const auto x = std::as_const(store_).get(fields_.x);
    const auto alpha = std::as_const(store_).get(fields_.alpha);
    const double V0 = params_.restVolume();
    for (Index i : sort_.removed()) {
      for (Index k = 0; k < K; ++k) removedVolume_[k] += double(alpha[std::size_t(i) * K + k]) * V0;
      bool sunk = false;
      for (const Box& b : sinks_) sunk = sunk || b.contains(x[i]);
      ++(sunk ? sunk_ : removed_);
    }
  }
  store_.permute(policy_, sort_.order());
  const auto x = std::as_const(store_).get(fields_.x);
  neighbors_.buildSorted(policy_, grid_, kernel_.supportRadius(), x, sort_.cellStart(), x, sort_.cellStart(),
                         /*excludeSelf=*/true);
  walls_->findNeighbors(policy_, grid_, kernel_, x, sort_.cellStart());
}

void MixtureSolver::setSources(const FluidSources& sources) {
  if (steps_ > 0) throw std::logic_error("setSources: before the first step");
  emitters_.clear();
  for (const EmitterParams& e : sources.emitters) emitters_.emplace_back(e, params_.spacing);
  sinks_ = sources.sinks;
}

void MixtureSolver::emitFluid() {
  // The layers due, then only their points clear of the fluid: no fluid particle closer than
  // 0.9 s. The fluid was sorted into the grid at the last step and has moved less than h / 2
  // since, so the cells around a point's cell hold every particle within 0.9 s of it.
  const Real clear2 = Real(0.81 * params_.spacing * params_.spacing);
  const auto cellStart = sort_.cellStart();
  const Index K = phases_.count();
  for (Emitter& e : emitters_) {
    emitScratch_.clear();
    e.due(time(), emitScratch_);
    if (emitScratch_.empty()) continue;
    const auto x = std::as_const(store_).get(fields_.x);
    std::size_t kept = 0;
    for (const Vec3& p : emitScratch_) {
      bool free = true;
      grid_.forEachNeighborRow(p, [&](Index c0, Index c1) {
        for (Index j = cellStart[c0]; j < cellStart[c1 + 1] && free; ++j) free = squaredNorm(x[j] - p) >= clear2;
      });
      if (free) emitScratch_[kept++] = p;
    }
    if (kept == 0) continue;
    // The store's columns grow geometrically (std::vector), so emission reallocates O(log N)
    // times over a run, not at every layer.
    const Index n0 = store_.size(), n1 = n0 + Index(kept);
    store_.resize(n1);
    const auto xs = store_.get(fields_.x);
    const auto alpha = store_.get(fields_.alpha);
    const auto uk = store_.get(fields_.uk);
    const auto u = store_.get(fields_.u);
    const auto rhoM = store_.get(fields_.rhoM);
    const auto id = store_.get(fields_.id);
    const Vec3 velocity = Vec3(e.params().direction * e.params().speed);
    const Real* a = e.params().fractions.data();
    const double V0 = params_.restVolume();
    for (Index i = n0; i < n1; ++i) {
      xs.set(i, emitScratch_[i - n0]);
      u[i] = velocity;
      id[i] = initialCount_ + emitted_ + (i - n0);
      for (Index k = 0; k < K; ++k) {
        alpha[std::size_t(i) * K + k] = a[k];
        uk[std::size_t(i) * K + k] = velocity;
      }
      rhoM[i] = phases_.mixtureRestDensity(a);
    }
    emitted_ += Index(kept);
    for (Index k = 0; k < K; ++k) emittedVolume_[k] += double(kept) * double(a[k]) * V0;
  }
}

void MixtureSolver::computeDensityAndPressure() {
  const auto x = std::as_const(store_).get(fields_.x);
  const auto rho = store_.get(fields_.rho);
  const auto rhoM = std::as_const(store_).get(fields_.rhoM);
  const Real V0 = Real(params_.restVolume());
  // The positions as records in the solves' points or the transport's (scratch until then): the
  // density's pairs read them, and with the density their fourth values become V_i (below).
  const FieldId<Real> records = fields_.points.valid() ? fields_.points : fields_.fluxPoints;
  std::span<Real> r = store_.getIfAdded(records);
  if (!r.empty()) writeRecords(policy_, x, r, [](Index) { return Real(0); });
  computeDensityRatio(policy_, kernel_, V0, neighbors_, x, rho, r);
  walls_->addDensity(policy_, kernel_, x, rho);
  if (params_.pressure == PressureSolver::Dfsph)  // the solves find the pressure (solveDensity writes p)
    forEachParticle(policy_, store_.size(), [&](Index i) { rho[i] *= rhoM[i]; });
  else
    computePressure(policy_, Real(params_.resolvedStiffness()), rhoM, rho, store_.get(fields_.p));
  // x_i and V_i = V0 rho_m,i / rho_i for the pair loops until the transport, which writes its own
  // fourth values (prepareTransport): DFSPH's solves and viscous force, WCSPH's pair forces.
  if (!r.empty()) writeSolvePoints(policy_, V0, x, rho, rhoM, r);
}

void MixtureSolver::computeForces(std::span<Vec3> f, bool pressure, const Vec3& push) {
  const FieldStore& s = store_;
  const Real h = kernel_.supportRadius();
  const Real epsH2 = Real(params_.epsilon) * h * h;
  // Without pressure neither the pairs nor the walls read p (DFSPH keeps its pressure there as
  // the next solve's warm start).
  const std::span<const Real> p = pressure ? s.get(fields_.p) : std::span<const Real>{};
  PairForceParams c{Real(params_.viscosity), epsH2, Real(params_.restVolume())};
  // The records of the positions and volumes: the solves' points (DFSPH's viscous force) or,
  // with WCSPH, the transport's, which the density wrote (computeDensityAndPressure).
  const std::span<const Real> points = s.getIfAdded(pressure ? fields_.fluxPoints : fields_.points);
  computePairForces(policy_, kernel_, c, neighbors_, s.get(fields_.x), s.get(fields_.u), s.get(fields_.rho), p,
                    s.get(fields_.rhoM), f, points);
  BoundaryModel::ForceInputs in{s.get(fields_.x),
                                s.get(fields_.u),
                                s.get(fields_.rho),
                                p,
                                s.get(fields_.rhoM),
                                &neighbors_,
                                Real(params_.viscosity),
                                Real(params_.wallViscosity),
                                epsH2,
                                pressure ? Vec3(params_.gravity) : Vec3{},
                                pressure,
                                pressure};
  in.push = push;
  walls_->addForces(policy_, kernel_, in, f);
}

void MixtureSolver::updateVelocities() {
  const FieldStore& s = store_;
  PhaseVelocityInputs in;
  in.phases = phases_.count();
  in.rhoK = phases_.restDensities();
  in.dt = Real(dt_);
  in.gravity = Vec3(params_.gravity);
  in.kd = Real(params_.drag.coefficient);
  in.alpha = s.get(fields_.alpha);
  in.rhoM = s.get(fields_.rhoM);
  in.f = s.get(fields_.f);
  in.u = s.get(fields_.u);
  in.rho = s.get(fields_.rho);
  in.separation = Real(params_.separation);
  in.response = Real(params_.equilibriumResponse);
  in.threshold = Real(params_.phaseThreshold);
  in.control = controlAccelerations();
  // The forces have been gathered, so u can take u^{n+1} in place.
  const PhaseVelocityOutputs out{store_.get(fields_.uk), store_.get(fields_.u), store_.get(fields_.drift)};
  if (params_.model == MixtureModel::Dynamic)
    updatePhaseVelocities(policy_, params_.drag.integration, in, out);
  else
    updateEquilibriumVelocities(policy_, in, out);
}

void MixtureSolver::advect() {
  const auto x = store_.get(fields_.x);
  const auto u = std::as_const(store_).get(fields_.u);
  const Real dt = Real(dt_);
  forEachParticle(policy_, store_.size(), [&](Index i) {
    x.x[i] += u[i].x * dt;
    x.y[i] += u[i].y * dt;
    x.z[i] += u[i].z * dt;
  });
}

TransportInputs MixtureSolver::transportInputs() const {
  const FieldStore& s = store_;
  const Real h = kernel_.supportRadius();
  TransportInputs in;
  in.phases = phases_.count();
  in.dt = Real(dt_);
  in.V0 = Real(params_.restVolume());
  in.diffusion = Real(params_.diffusion);
  in.epsH2 = Real(params_.epsilon) * h * h;
  in.kernel = &kernel_;
  in.neighbors = &neighbors_;
  in.x = s.get(fields_.x);
  in.alpha = s.get(fields_.alpha);
  in.drift = s.get(fields_.drift);
  return in;
}

TransportInputs MixtureSolver::prepareTransport() {
  TransportInputs in = transportInputs();
  if (fields_.fluxPoints.valid()) {
    writeFluxPoints(policy_, in.x, in.alpha, store_.get(fields_.fluxPoints));
    in.points = std::as_const(store_).get(fields_.fluxPoints);
  }
  // DFSPH's predicted velocities: read only within a part's solves.
  if (fields_.v.valid()) in.spare = store_.scratchAs<Real>(fields_.v);
  return in;
}

void MixtureSolver::transportPhases() {
  const FieldStore& s = store_;
  const TransportInputs in = prepareTransport();
  transportReport_ = transport_.transport(policy_, in, store_.get(fields_.alphaNext));
  // drop_blocked_drift: before the carry, which then carries the velocities the phases kept.
  if (params_.transport.dropBlockedDrift)
    transport_.dropBlockedDrift(policy_, in, Real(params_.spacing), store_.get(fields_.uk), s.get(fields_.u));
  // carry_momentum: the volume that moved brings its phase velocity (the u_k . grad u_k term the
  // paper drops), from the same fluxes; it reads alpha^n, so before the swap.
  if (params_.transport.carryMomentum)
    transport_.carryMomentum(policy_, in, store_.get(fields_.uk), s.get(fields_.u), Real(params_.phaseThreshold));
  store_.swap(fields_.alpha, fields_.alphaNext);
}

void MixtureSolver::updateFromFractions() {
  const Index K = phases_.count();
  const auto alpha = std::as_const(store_).get(fields_.alpha);
  const auto uk = store_.get(fields_.uk);
  const auto u = store_.get(fields_.u);
  const auto rhoM = store_.get(fields_.rhoM);
  const Real threshold = Real(params_.phaseThreshold);
  forEachParticle(policy_, store_.size(), [&](Index i) {
    const Real* a = &alpha[std::size_t(i) * K];
    Vec3* v = &uk[std::size_t(i) * K];
    rhoM[i] = phases_.mixtureRestDensity(a);
    Vec3 um{};
    for (Index k = 0; k < K; ++k) um += v[k] * a[k];
    // A phase that has (almost) left the particle has no velocity of its own: it moves with
    // the mixture, so a phase entering an empty particle starts at the mixture velocity.
    for (Index k = 0; k < K; ++k)
      if (a[k] < threshold) v[k] = um;
    Vec3 uNew{};
    for (Index k = 0; k < K; ++k) uNew += v[k] * a[k];
    u[i] = uNew;
  });
}

void MixtureSolver::checkHealth() const {
  const Index K = phases_.count();
  const Index n = store_.size();
  const auto x = store_.get(fields_.x);
  const auto u = store_.get(fields_.u);
  const auto uk = store_.get(fields_.uk);
  const auto alpha = store_.get(fields_.alpha);
  // The first offending particle in index order, or n: the same for any thread count.
  const Real limit = Real(0.5) * kernel_.supportRadius() / Real(dt_);
  auto& first = healthScratch_;
  first.assign(blockCount(n), n);
  forEachBlock(policy_, n, [&](Index begin, Index end, Index b) {
    for (Index i = begin; i < end; ++i) {
      bool ok = isFinite(x[i]) && isFinite(u[i]) && squaredNorm(u[i]) <= limit * limit;
      for (Index k = 0; k < K; ++k)
        ok = ok && std::isfinite(alpha[std::size_t(i) * K + k]) && isFinite(uk[std::size_t(i) * K + k]);
      if (!ok) {
        first[b] = i;
        return;
      }
    }
  });
  if (first.empty()) return;  // no particles (an emitter's scene before it pours)
  const Index bad = *std::min_element(first.begin(), first.end());
  if (bad == n) return;
  std::ostringstream msg;
  msg << "the simulation blew up at step " << steps_ << " (t = " << time() << " s): particle "
      << store_.get(fields_.id)[bad] << " at (" << x[bad].x << ", " << x[bad].y << ", " << x[bad].z
      << ") has velocity (" << u[bad].x << ", " << u[bad].y << ", " << u[bad].z << ") m/s";
  // DFSPH takes its steps in parts (substepCount), and the limit is per part.
  const bool parts = params_.pressure == PressureSolver::Dfsph;
  if (isFinite(u[bad]) && isFinite(x[bad]))
    msg << ", faster than the CFL limit of " << limit << " m/s (half the support radius per "
        << (parts ? "part" : "step") << ")";
  else
    msg << " or a non-finite phase state";
  msg << (parts ? "; try shorter parts (model.incompressible.max_part, time.step or model.incompressible.cfl)"
                : "; try a smaller time step (time.step or time.cfl)");
  throw BlowUpError(msg.str());
}

void MixtureSolver::changeParams(const SolverParams& params) {
  if (params.spacing != params_.spacing || params.supportFactor != params_.supportFactor ||
      params.domain.lo != params_.domain.lo || params.domain.hi != params_.domain.hi)
    throw std::invalid_argument("changeParams: spacing, support and domain are fixed for a run");
  const double t = time();
  if (params.pressure != params_.pressure)
    throw std::invalid_argument("changeParams: the pressure solver is fixed for a run");
  params_ = params;
  dt_ = params_.timeStep;  // dtLast_ stays the step last taken, which the warm start scales from
  transport_ = PhaseTransport(params_.transport);
  // Keep the simulated time continuous across a change of time step.
  steps_ = std::uint64_t(std::llround(t / params_.timeStep));
}

void MixtureSolver::saveState(ByteWriter& out) const {
  out.put<std::uint64_t>(steps_);
  out.put<std::uint64_t>(phases_.count());
  for (Index c : {initialCount_, removed_, emitted_, sunk_}) out.put<std::uint64_t>(c);
  out.put<std::uint8_t>(heldLast_);
  out.put(dtLast_);  // DFSPH's warm start scales by the step
  out.putVector(emittedVolume_);
  out.putVector(removedVolume_);
  out.put<std::uint64_t>(emitters_.size());
  for (const Emitter& e : emitters_) out.put(e.nextDue());
  store_.save(out);
  out.putSpan(sort_.cellStart());
}

void MixtureSolver::loadState(ByteReader& in) {
  steps_ = in.get<std::uint64_t>();
  if (in.get<std::uint64_t>() != phases_.count()) throw StreamError("the phase count differs");
  Index* counts[] = {&initialCount_, &removed_, &emitted_, &sunk_};
  for (Index* c : counts) *c = Index(in.get<std::uint64_t>());
  heldLast_ = in.get<std::uint8_t>() != 0;
  dtLast_ = in.get<double>();
  in.getInto(std::span<double>(emittedVolume_), "emitted volumes");
  in.getInto(std::span<double>(removedVolume_), "removed volumes");
  if (in.get<std::uint64_t>() != emitters_.size()) throw StreamError("the emitters differ in number");
  for (Emitter& e : emitters_) e.resumeAt(in.get<double>());
  store_.load(in);
  std::vector<Index> cellStart = in.getVector<Index>();
  if (cellStart.size() != std::size_t(grid_.cellCount()) + 1 || cellStart.back() != store_.size())
    throw StreamError("the cells of the last sort do not fit the grid");
  sort_.restoreCellStart(std::move(cellStart));
  // A held step reuses the lists of the one before: build them as that step did (nothing has
  // moved since, so the lists come out the same).
  if (heldLast_) {
    const auto x = std::as_const(store_).get(fields_.x);
    neighbors_.buildSorted(policy_, grid_, kernel_.supportRadius(), x, sort_.cellStart(), x, sort_.cellStart(),
                           /*excludeSelf=*/true);
    walls_->findNeighbors(policy_, grid_, kernel_, x, sort_.cellStart());
  }
}

MixtureSolver::MemoryUse MixtureSolver::memoryUse() const {
  return {store_.allocatedBytes(), neighbors_.allocatedBytes(), walls_->allocatedBytes(), transport_.allocatedBytes(),
          sort_.allocatedBytes() + healthScratch_.capacity() * sizeof(Index)};
}

}  // namespace mixsph
