// The incompressible pressure of model.pressure = "dfsph": Bender & Koschier's divergence-free
// SPH on the mixture (mixture/pressure_solve.hpp has the notation). In a step:
//   1. after the neighbour search and the density ratio r_i: b_i, the walls' G_i and c_i, A_i;
//   2. the divergence-free solve: an impulse q (Pa s) that makes the velocities of the last step
//      divergence-free where the fluid is at its rest density, applied to every phase by its
//      own density (u_k += f(q) / rho_k, Eq. 15's pressure term as an impulse);
//   3. the viscous forces (Eq. 14 and the walls') at those velocities, with static walls the share
//      of the walls' pressure force that does not depend on the fluid's pressure (its push,
//      BoundaryModel::ForceInputs; 4 adds the rest), applied to every phase by its own density
//      (u_k += dt f_v / rho_k, Eq. 15's viscous term);
//   4. the constant-density solve: the pressure p (Pa) with which the velocity of the step,
//      v = u + dt (b f(p) + g), carries every particle to its rest density;
//   5. the phase velocities from f = f(p) (Eq. 15, 16) as with WCSPH, then advection.
// The equilibrium model's drift reads the mixture's whole acceleration: with it the impulse of 2
// and the viscous force of 3 are kept as one force f_v, which 4 and 5 add to f(p).
// Both solves are relaxed Jacobi that add pressure where the fluid would be compressed (Bender &
// Koschier's form), starting from a share (warm_start, 0.8) of the last step's solution, and take
// it away only where the fluid would be expanded by more than a band (release_expansion, 0.2 %);
// the density solve's updates from its third on are extrapolated (Chebyshev semi-iteration,
// relaxedJacobi below), which carries on the last changes, within the band too.
// Where a step leaves the fluid slightly expanded, its pressure then falls by a fifth per step
// instead of to zero at once: a Jacobi that lets the pressure drop to zero wherever the fluid is
// not compressed (a projected Jacobi) drops a column at rest into free fall whenever a step
// leaves it 0.1 % expanded, and the column then bounces on its incompressibility at 0.05 to
// 0.1 m/s (the tank of walls.cpp at dt = 1 ms: its mean pressure swinging between 0 and 5 times
// the hydrostatic one; with this form it keeps the hydrostatic profile at the floor and at
// mid-depth within 7 % and its mean vertical velocity below 1 mm/s). Beyond the band the
// pressure goes: without that, the pressure that stopped an impact pushed on for steps after it,
// five times the impulse the impact needed (tests/test_moving_walls.cpp, the paddle's stop).
// The drag of Eq. 16 and the controls' accelerations (section 5) are not in the prediction: the
// drag keeps the phases' momentum, and the divergence solve of the next step takes up what they
// change of u.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "mixture/mixture_solver.hpp"
#include "mixture/pressure_solve.hpp"

namespace mixsph {

namespace {

// The divergence solve acts where the fluid is at least this close to its rest density: spray
// closes in until the density solve takes over.
constexpr Real kDivergenceDensity = Real(0.95);
inline bool divergenceActs(Real rho, Real rhoM) {
  return rho >= kDivergenceDensity * rhoM;
}

// The mean of value(i) >= 0 over the n particles, summed in blocks (the same for any thread count).
template <class Value>
double meanOver(const ExecutionPolicy& policy, BlockReduction<double>& sum, Index n, Value&& value) {
  return sum.reduce(
             policy, n, 0.0,
             [&](Index begin, Index end) {
               double s = 0;
               for (Index i = begin; i < end; ++i) s += value(i);
               return s;
             },
             [](double a, double b) { return a + b; }) /
         double(std::max<Index>(n, 1));
}

// The relaxed Jacobi of both solves. evaluate(true) applies the current pressures (forces, predicted
// velocities, their divergence), evaluate(false) only their forces; error(i) is then particle i's compression still to
// remove where positive, its expansion where negative. update(i, r) is particle i's pressure x[i] changed by the share
// omega of what removes r: the whole compression, and of an expansion what exceeds the release band, so that an
// impact's pressure goes once the impact has been stopped, while a fluid at rest keeps the warm start's (release()
// below). The loop stops after an evaluation whose mean compression is within the tolerance, so that the pressures and
// the forces they give are those of that evaluation, but not before one update: the tolerance is on the mean, and a
// warm-started pressure left alone where a few particles are compressed decays by warm_start every step
// (transport_small.json blew up at 0.48 s when the first evaluation could end the solve).
// Where the first evaluation is within the tolerance already, that one update is taken and the
// solve ends with its forces, without evaluating the divergence again, which only confirmed it
// (the warm-started divergence solve is within its tolerance at its first evaluation in every
// part of transport_small.json's whole run; its parts and evaluations were the same either way).
// Returns the evaluations of the forces.
//
// With `chebyshev` (rho > 0, and `before` the storage for the iterate before the last: the fourth values of the
// velocity records, which the evaluations leave), the updates from the
// kChebyshevFrom-th on are extrapolated from that iterate (Golub & Varga's Chebyshev semi-iteration, as Wang 2015
// accelerates the Jacobi of projective and position-based dynamics): x <- max(0, before + w_k (J(x) - before)), w_k = 4
// / (4 - rho^2 w_k-1), the first 2 / (2 - rho^2). Jacobi damps a pressure missing over a whole region (an impact, a
// deep column) by about 1 % an evaluation, the extrapolation by several times that; a solve that ends within
// kChebyshevFrom evaluations, the usual case, is plain relaxed Jacobi. rho = 0.99 stopped at the mean compression with
// the pressure of the hydrostatic check 30 and 44 % off (0.9: within 2.4 %, as Jacobi), and the tank at rest gained
// energy (0.95: 1.8e-5 of it, bound 1e-5).
struct Chebyshev {
  double rho = 0;
  std::span<Real> records;  // velocity records (kVelocityRecordReals per particle)
  Real& before(Index i) const { return records[std::size_t(i) * kVelocityRecordReals + 3]; }
};
constexpr int kChebyshevFrom = 3;

template <class Evaluate, class Error, class Update>
int relaxedJacobi(const ExecutionPolicy& policy, BlockReduction<double>& sum, Index n, int maxIterations,
                  double tolerance, std::span<Real> x, Evaluate&& evaluate, Error&& error, Update&& update,
                  const Chebyshev& chebyshev = {}) {
  const bool extrapolate = chebyshev.rho > 0;
  if (extrapolate && (chebyshev.rho >= 1 || chebyshev.records.size() < std::size_t(n) * kVelocityRecordReals))
    throw std::logic_error("relaxedJacobi: the Chebyshev semi-iteration needs rho < 1 and the iterate before");
  const double rho2 = chebyshev.rho * chebyshev.rho;
  double w = 1;
  for (int it = 1;; ++it) {
    evaluate(true);
    const bool within = meanOver(policy, sum, n, [&](Index i) { return std::max(Real(0), error(i)); }) <= tolerance;
    if ((it >= 2 && within) || it >= maxIterations) return it;
    if (!extrapolate || it < kChebyshevFrom) {
      const bool keep = extrapolate && it == kChebyshevFrom - 1 && it + 1 < maxIterations;
      forEachParticle(policy, n, [&](Index i) {
        if (keep) chebyshev.before(i) = x[i];
        x[i] = update(i, error(i));
      });
    } else {
      w = it == kChebyshevFrom ? 2 / (2 - rho2) : 4 / (4 - rho2 * w);
      const Real wk = Real(w);
      forEachParticle(policy, n, [&](Index i) {
        const Real current = x[i], before = chebyshev.before(i);
        x[i] = std::max(Real(0), before + wk * (update(i, error(i)) - before));
        chebyshev.before(i) = current;
      });
    }
    // The first evaluation, within the tolerance (above): its update's forces end the solve.
    if (within) {
      evaluate(false);
      return it + 1;
    }
  }
}

// What of error e an update removes: a compression whole, an expansion beyond the band only.
// Without the band (a projected Jacobi) a column at rest that a step leaves 0.1 % expanded drops
// into free fall (above); without any release the pressure that stopped an impact pushes on,
// decaying by warm_start per step, five times the impulse the impact needed: a paddle stopped
// from 0.1 m/s in a step threw a sheet up its back face at 0.77 m/s (docs/validation.md).
inline Real release(Real e, Real band) {
  return e > 0 ? e : std::min(Real(0), e + band);
}

}  // namespace

// The solves' scratch, in alphaNext's storage (K >= 2 values per particle, free from the
// density ratio until the transport): the first n values hold b_i while the diagonal is summed
// (prepareSolves) and then div_i, the next n the diagonal A_i.
struct SolveScratch {
  std::span<Real> first, diagonal;
  SolveScratch(std::span<Real> alphaNext, Index n)
      : first(alphaNext.first(std::size_t(n))), diagonal(alphaNext.subspan(std::size_t(n), std::size_t(n))) {}
};

// What both solves read and write: the spans, and f(pressure) of the fluid and the walls into f.
struct MixtureSolver::SolveContext {
  const MixtureSolver& solver;
  ConstVec3ArrayView x;
  std::span<const Real> rho, rhoM, wallFlux, points;
  InverseDensity b;
  std::span<const Vec3> wallGrad;
  std::span<Vec3> f;
  std::span<Real> v;  // velocity records (mixture/pressure_solve.hpp)
  SolveScratch scratch;
  std::span<Real> div;
  Index n;
  BoundaryModel::ForceInputs walls;

  // gravity: what the walls' pressure carries from the fluid to the samples (the density solve's
  // g; none for the divergence solve's impulse, which carries no moving wall's acceleration either).
  SolveContext(MixtureSolver& s, std::span<const Real> pressure, const Vec3& gravity, bool impulse)
      : solver(s),
        x(std::as_const(s.store_).get(s.fields_.x)),
        rho(std::as_const(s.store_).get(s.fields_.rho)),
        rhoM(std::as_const(s.store_).get(s.fields_.rhoM)),
        wallFlux(std::as_const(s.store_).getIfAdded(s.fields_.wallFlux)),
        points(std::as_const(s.store_).get(s.fields_.points)),
        b(s.inverseDensity()),
        wallGrad(std::as_const(s.store_).get(s.fields_.wallGrad)),
        f(s.store_.get(s.fields_.f)),
        v(s.store_.get(s.fields_.v)),
        scratch(s.store_.get(s.fields_.alphaNext), s.store_.size()),
        div(scratch.first),
        n(s.store_.size()),
        walls{x,
              std::as_const(s.store_).get(s.fields_.u),
              rho,
              pressure,
              rhoM,
              &s.neighbors_,
              0,
              0,
              Real(s.params_.epsilon) * s.kernel_.supportRadius() * s.kernel_.supportRadius(),
              gravity,
              /*wallAcceleration=*/!impulse,
              /*pressure=*/true,
              /*fluidPoints=*/points} {
    if (s.wallsInTwoShares()) walls.wallGrad = wallGrad;  // the push is in the velocities (computeViscousForces)
  }

  // f(pressure); with fluid = false the fluid's share is in f already (the divergence solve's
  // first, from computeSolveDiagonal). With p2, the fluid's share of f(p2) into f2 from the same pairs.
  void force(bool fluid = true, std::span<const Real> p2 = {}, std::span<Real> f2 = {}) const {
    if (fluid) computePressureForce(solver.policy_, solver.kernel_, solver.neighbors_, points, walls.p, f, p2, f2);
    solver.walls_->addForces(solver.policy_, solver.kernel_, walls, f);
  }
  void divergence() const {
    computeVelocityDivergence(solver.policy_, solver.kernel_, Real(solver.params_.restVolume()), solver.neighbors_,
                              points, v, wallGrad, wallFlux, div);
  }
};

InverseDensity MixtureSolver::inverseDensity() const {
  const FieldStore& s = store_;
  return {s.get(fields_.alpha), phases_.restDensities(), s.get(fields_.rho), phases_.count(),
          params_.model == MixtureModel::Dynamic};
}

void MixtureSolver::addIncompressibleFields() {
  // The pressure p is the density solve's (a state field: its warm start); b_i, A_i and div_i
  // live in alphaNext's storage (SolveScratch).
  fields_.qSolve = store_.add<Real>("qSolve");
  // The dynamic model applies the viscous force to the phases before the density solve; the
  // equilibrium model's drift reads the whole acceleration, so it keeps the viscous force and the
  // divergence solve's impulse as one force to add to f.
  if (params_.model != MixtureModel::Dynamic) fields_.fv = store_.add<Vec3>("fv", 1, FieldRole::Scratch);
  fields_.v = store_.add<Real>("v", kVelocityRecordReals, FieldRole::Scratch);
  fields_.wallGrad = store_.add<Vec3>("wallGrad", 1, FieldRole::Scratch);
  if (walls_->moves()) fields_.wallFlux = store_.add<Real>("wallFlux", 1, FieldRole::Scratch);
  fields_.points = store_.add<Real>("points", kSolvePointReals, FieldRole::Scratch);
  // The floor of A_i: half of b_i V0^2 sum_j |grad W_ij|^2 over a full cubic lattice of the
  // spacing. A droplet that barely touches the fluid has A_i -> 0, and its exact diagonal would give
  // it a pressure of order 1 / A_i that kicks it off. (transport_small.json as the tank settles: a
  // floor of a tenth left 5 and 7 particles faster than 1.5 m/s at 2.32 and 2.48 s, a half 3 and 1.)
  const double s = params_.spacing, h = params_.supportRadius(), V0 = params_.restVolume();
  const int n = int(std::ceil(h / s));
  double sum = 0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -n; c <= n; ++c) {
        const Vec3 x_ij(Real(a * s), Real(b * s), Real(c * s));
        const double g = kernel_.gradFactor(norm(x_ij));
        sum += g * g * double(squaredNorm(x_ij));
      }
  jacobiFloor_ = 0.5 * V0 * V0 * sum;
}

MixtureSolver::PartCount MixtureSolver::substepCount(double rest) const {
  if (params_.pressure != PressureSolver::Dfsph) return {};  // WCSPH's step is the acoustic one
  const IncompressibleParams& ip = params_.incompressible;
  const Index K = phases_.count(), n = store_.size();
  const auto u = store_.get(fields_.u);
  const auto uk = store_.get(fields_.uk);
  const auto alpha = store_.get(fields_.alpha);
  const Real threshold = Real(params_.phaseThreshold);
  // The largest 1 / dt each particle allows: its speed over cfl s, its phases' drift over drift_cfl s.
  const double s = params_.spacing;
  const double mix = 1 / (ip.cfl * s), drift = 1 / (ip.driftCfl * s);
  const std::array<double, 2> rates = rateMax_.reduce(
      policy_, n, std::array<double, 2>{},
      [&](Index begin, Index end) {
        std::array<double, 2> r{};
        for (Index i = begin; i < end; ++i) {
          r[0] = std::max(r[0], double(norm(u[i])) * mix);
          for (Index k = 0; k < K; ++k)
            if (alpha[std::size_t(i) * K + k] >= threshold)
              r[1] = std::max(r[1], double(norm(uk[std::size_t(i) * K + k] - u[i])) * drift);
        }
        return r;
      },
      [](const std::array<double, 2>& a, const std::array<double, 2>& b) {
        return std::array<double, 2>{std::max(a[0], b[0]), std::max(a[1], b[1])};
      });
  // Explicit viscosity: the dynamic model takes it in sub-steps of its own (computeViscousForces);
  // the equilibrium model's parts keep within its bound.
  const double viscous = params_.model == MixtureModel::Dynamic ? 0 : 1 / viscousStepBound();
  // The longest part: the step itself, or max_part within a longer step. Parts end on the step, so
  // a step of 2 ms in parts the velocities allow of 0.95 ms takes three of 0.67: over
  // transport.json's whole run the parts were 0.81 of what the velocities allowed; within a step
  // of a frame they are nearly as long (docs/performance.md).
  const double longest = ip.maxPart > 0 ? 1 / ip.maxPart : 0;
  // The bound with the largest rate sets the part; ties go to the first of these.
  const std::array<std::pair<double, PartBound>, 4> bounds{{{longest, PartBound::MaxPart},
                                                            {rates[0], PartBound::Velocity},
                                                            {rates[1], PartBound::Drift},
                                                            {viscous, PartBound::Viscosity}}};
  std::pair<double, PartBound> top{0, PartBound::Step};
  for (const auto& b : bounds)
    if (b.first > top.first) top = b;
  const double parts = std::ceil(rest * top.first * (1 - 1e-12));
  // One part for the whole step: the step set it. The last part of a divided step is set by the
  // bound that divided it.
  const bool whole = rest >= params_.timeStep * (1 - 1e-9);
  if (parts <= 1 && (whole || top.first == 0)) return {1, PartBound::Step};
  return {int(std::clamp(parts, 1.0, double(ip.maxSubsteps))), top.second};
}

void MixtureSolver::prepareSolves() {
  const auto rho = std::as_const(store_).get(fields_.rho);
  const SolveScratch scratch(store_.get(fields_.alphaNext), store_.size());
  const auto b = scratch.first;
  const InverseDensity invRho = inverseDensity();
  forEachParticle(policy_, store_.size(), [&](Index i) { b[i] = invRho(i); });
  const FieldStore& s = store_;
  walls_->velocityGradients(policy_, kernel_, s.get(fields_.x), store_.get(fields_.wallGrad),
                            store_.getIfAdded(fields_.wallFlux));
  const Real V0 = Real(params_.restVolume());
  // The divergence solve's warm start, whose force the diagonal's pass sums too.
  const bool divergence = params_.incompressible.divergenceSolve;
  if (divergence) warmStartDivergence();
  // The density solve's warm start: neither the divergence solve nor the viscous forces read p.
  const Real gamma = Real(params_.incompressible.warmStart);
  const auto p = store_.get(fields_.p);
  forEachParticle(policy_, store_.size(), [&](Index i) { p[i] *= gamma; });
  const auto A = scratch.diagonal;
  computeSolveDiagonal(policy_, kernel_, V0, neighbors_, s.get(fields_.points), b, s.get(fields_.wallGrad), A,
                       divergence ? s.get(fields_.qSolve) : std::span<const Real>{},
                       divergence ? store_.get(fields_.f) : std::span<Vec3>{});
  const Real floor = Real(jacobiFloor_);
  forEachParticle(policy_, store_.size(), [&](Index i) { A[i] = std::max(A[i], floor * b[i]); });
  const auto rhoM = s.get(fields_.rhoM);
  pressureReport_.compressionSum += meanOver(policy_, errorSum_, store_.size(),
                                             [&](Index i) { return std::max(Real(0), rho[i] / rhoM[i] - Real(1)); });
  ++pressureReport_.parts;
}

bool MixtureSolver::solveDivergence() {
  const IncompressibleParams& ip = params_.incompressible;
  const Real dt = Real(dt_), omega = Real(ip.relaxation), band = Real(ip.releaseExpansion);
  const auto u = store_.get(fields_.u);
  const auto q = store_.get(fields_.qSolve);
  const SolveContext c(*this, q, Vec3{}, /*impulse=*/true);
  const auto rho = c.rho, rhoM = c.rhoM;
  const std::span<const Real> A = c.scratch.diagonal;
  const InverseDensity b = c.b;
  const auto f = c.f;
  const auto v = c.v;
  const auto div = c.div;
  const Index n = c.n;
  const auto active = [&](Index i) { return divergenceActs(rho[i], rhoM[i]); };
  // q holds its warm start, and f the fluid's share of its force (prepareSolves). Where the
  // solve ends with an evaluation of the forces alone, v is free until the density solve, and
  // that pass sums the fluid's share of the density solve's first force (its warm start p,
  // prepareSolves) into it too.
  bool first = true, held = false;
  const auto p = std::as_const(store_).get(fields_.p);
  // div_i dt, the compression the velocities would bring in a step, where the solve acts.
  const int it = relaxedJacobi(
      policy_, errorSum_, n, ip.maxIterations, ip.divergenceTolerance, q,
      [&](bool measure) {
        if (!measure) {  // the last evaluation, of the forces alone
          c.force(true, p, v);
          held = true;
          return;
        }
        c.force(!std::exchange(first, false));
        forEachParticle(policy_, n, [&](Index i) { setVelocityRecord(v, i, u[i] + f[i] * b(i)); });
        c.divergence();
      },
      [&](Index i) { return active(i) ? div[i] * dt : Real(0); },
      [&](Index i, Real e) { return std::max(Real(0), q[i] + omega * release(e, band) / (dt * A[i])); });
  pressureReport_.divergenceIterationsTotal += std::uint64_t(it);
  if (fields_.fv.valid()) {
    // The equilibrium model's drift reads the whole acceleration of the mixture: the impulse
    // joins the part's force, as f(q) / dt, and the viscous force is added to it. (Applied to
    // the velocities here, it was missing from that acceleration, and a column at rest drifted
    // 11.5 % faster than its terminal drift.)
    const auto fv = store_.get(fields_.fv);
    const Real invDt = Real(1) / dt;
    forEachParticle(policy_, n, [&](Index i) { fv[i] = f[i] * invDt; });
    return held;
  }
  const Index K = phases_.count();
  const std::span<const Real> rhoK = phases_.restDensities();
  const auto uk = store_.get(fields_.uk);
  forEachParticle(policy_, n, [&](Index i) {
    Vec3* w = &uk[std::size_t(i) * K];
    for (Index k = 0; k < K; ++k) w[k] += f[i] / rhoK[k];
    u[i] += f[i] * b(i);
  });
  return held;
}

void MixtureSolver::warmStartDivergence() {
  // q is an impulse, p dt: it scales with the step. Only where the divergence solve acts.
  const auto rho = std::as_const(store_).get(fields_.rho), rhoM = std::as_const(store_).get(fields_.rhoM);
  const auto q = store_.get(fields_.qSolve);
  const Real gamma = Real(params_.incompressible.warmStart * dt_ / dtLast_);
  forEachParticle(policy_, store_.size(),
                  [&](Index i) { q[i] = divergenceActs(rho[i], rhoM[i]) ? gamma * q[i] : Real(0); });
}

double MixtureSolver::viscousStepBound() const {
  // A column at rest blew up at 0.5 h^2 / eta and stayed at 0.25 (docs/performance.md, the
  // attempts before), kept at the latter. eta: the larger of the fluid's and the walls' friction.
  const double h = params_.supportRadius(), eta = std::max(params_.viscosity, params_.wallViscosity);
  return eta > 0 ? 0.25 * h * h / eta : std::numeric_limits<double>::infinity();
}

void MixtureSolver::computeViscousForces() {
  // Eq. 13 and 14 at zero pressure, and no pressure at the walls either, but for the share of
  // the walls' pressure force that does not depend on the fluid's (the density solve adds the
  // rest: BoundaryModel::ForceInputs), once over the part's sub-steps.
  const auto f = store_.get(fields_.f);
  const int substeps = params_.model == MixtureModel::Dynamic
                           ? int(std::max(1.0, std::ceil(dt_ / viscousStepBound() * (1 - 1e-12))))
                           : 1;
  const Vec3 g(params_.gravity);
  computeForces(f, false, wallsInTwoShares() ? g * Real(substeps) : Vec3{});
  if (fields_.fv.valid()) {
    // The equilibrium model: added to the divergence solve's impulse in fv (at the velocities
    // before that impulse).
    const auto fv = store_.get(fields_.fv);
    const bool impulse = params_.incompressible.divergenceSolve;
    forEachParticle(policy_, store_.size(), [&](Index i) { fv[i] = impulse ? fv[i] + f[i] : f[i]; });
    return;
  }
  // The dynamic model: Eq. 15's viscous term at once, each phase by its own density (the mixture
  // by b_i); the density solve then predicts from these velocities, and f holds its pressure's
  // force alone for the velocity update. A part longer than the explicit viscosity's bound takes
  // it in equal sub-steps within the bound, each from the velocities the one before left (the
  // positions stay: it only smooths the velocities), so that viscous fluid (unmixing.json's glass
  // walls, wall_viscosity 0.4: 62.5 us) does not set the part.
  const Index K = phases_.count();
  const std::span<const Real> rhoK = phases_.restDensities();
  const auto uk = store_.get(fields_.uk);
  const auto u = store_.get(fields_.u);
  const InverseDensity b = inverseDensity();
  const Real dt = Real(dt_ / substeps);
  for (int step = 0; step < substeps; ++step) {
    if (step > 0) computeForces(f, false);
    forEachParticle(policy_, store_.size(), [&](Index i) {
      Vec3* w = &uk[std::size_t(i) * K];
      for (Index k = 0; k < K; ++k) w[k] += f[i] / rhoK[k] * dt;
      u[i] += f[i] * b(i) * dt;
    });
  }
}

void MixtureSolver::solveDensity(bool held) {
  const IncompressibleParams& ip = params_.incompressible;
  const Real dt = Real(dt_), omega = Real(ip.relaxation), band = Real(ip.releaseExpansion);
  const Vec3 g(params_.gravity);
  const auto u = std::as_const(store_).get(fields_.u);
  const auto fv = std::as_const(store_).getIfAdded(fields_.fv);
  const auto p = store_.get(fields_.p);
  const SolveContext c(*this, p, g, /*impulse=*/false);
  const auto rho = c.rho, rhoM = c.rhoM;
  const std::span<const Real> A = c.scratch.diagonal;
  const InverseDensity b = c.b;
  const auto f = c.f;
  const auto v = c.v;
  const auto div = c.div;
  const Index n = c.n;
  const Real invDt2 = Real(1) / (dt * dt);
  // p holds its warm start (prepareSolves); with `held`, v the fluid's share of its force, which
  // the divergence solve's last pass summed.
  // rho / rho_m after the step, as far as it exceeds 1.
  const int it = relaxedJacobi(
      policy_, errorSum_, n, ip.maxIterations, ip.densityTolerance, p,
      [&](bool measure) {
        if (std::exchange(held, false)) {
          forEachParticle(policy_, n, [&](Index i) { f[i] = velocityRecord(v, i); });
          c.force(false);
        } else {
          c.force();
        }
        if (!measure) return;
        forEachParticle(policy_, n, [&](Index i) {
          const Vec3 fi = fv.empty() ? f[i] : fv[i] + f[i];
          setVelocityRecord(v, i, u[i] + (fi * b(i) + g) * dt);
        });
        c.divergence();
      },
      [&](Index i) { return rho[i] / rhoM[i] + dt * div[i] - Real(1); },
      [&](Index i, Real e) { return std::max(Real(0), p[i] + omega * release(e, band) * invDt2 / A[i]); },
      Chebyshev{ip.chebyshev, v});
  if (!fv.empty()) forEachParticle(policy_, n, [&](Index i) { f[i] += fv[i]; });
  pressureReport_.densityIterationsTotal += std::uint64_t(it);
}

}  // namespace mixsph
