#pragma once
// The dynamic non-equilibrium mixture model with WCSPH (Jiang & Lan 2021, Algorithm 1):
// one set of particles, each carrying the volume fraction and the velocity of every phase.
// step() is SPEC section 2, stage by stage.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "boundaries/boundary_model.hpp"
#include "core/byte_stream.hpp"
#include "core/parallel.hpp"
#include "kernels/cubic_spline.hpp"
#include "mixture/fluid_sources.hpp"
#include "mixture/phase_control.hpp"
#include "mixture/solver_params.hpp"
#include "neighbors/cell_sort.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/field_store.hpp"
#include "particles/phase_table.hpp"
#include "transport/phase_transport.hpp"

namespace mixsph {

// The fluid at t = 0: positions, mixture velocities (every phase starts with it) and K
// fractions per particle.
struct InitialFluid {
  std::vector<Vec3> x, u;
  std::vector<Real> alpha;
};

struct InverseDensity;  // mixture/pressure_solve.hpp

// The fluid particle fields. State fields travel with the particles through the sort.
struct FluidFields {
  Vec3FieldId x;        // position (m), stored as three columns
  FieldId<Real> alpha;  // alpha_k, K per particle, sum 1
  FieldId<Vec3> uk;     // u_k, phase velocities (m/s), K per particle
  FieldId<Vec3> u;      // mixture velocity u = sum_k alpha_k u_k (m/s)
  FieldId<Real> rhoM;   // rest density of the mixture, sum_k alpha_k rho_k
  FieldId<Index> id;    // stable particle id: 0..N0-1 at the start, then N0, N0+1, ... as emitted
  // Per step (scratch):
  FieldId<Real> rho;        // density estimate rho_i (Eq. 11); the sort's order until it is computed
  FieldId<Real> p;          // pressure (Eq. 12); with DFSPH a state field, the density solve's warm start
  FieldId<Vec3> f;          // (F^p + F^v) / V_i
  FieldId<Vec3> drift;      // alpha_k u_mk of phases 0..K-2 (the last is minus their sum); f's storage if K = 2
  FieldId<Real> alphaNext;  // alpha^{n+1}, K per particle
  FieldId<Vec3> control;    // a^ctrl_k, K per particle; only once a control is added
  // model.pressure = "dfsph" only (mixture/incompressible_step.cpp):
  FieldId<Real> qSolve;    // the divergence solve's pressure impulse (Pa s), its warm start for the next step
  FieldId<Vec3> fv;        // the viscous force per unit volume; the equilibrium model only
  FieldId<Real> v;         // the velocities the solves predict, as records (kVelocityRecordReals per particle)
  FieldId<Vec3> wallGrad;  // G_i = sum_b V_b grad W_ib
  FieldId<Real> wallFlux;  // c_i = sum_b V_b v_b . grad W_ib; only with moving walls
  FieldId<Real> points;    // x_i and V_i, kSolvePointReals per particle (mixture/pressure_solve.hpp)
  FieldId<Real> fluxPoints;  // the transport's x_i and alpha_0,i (two phases; in points' storage with DFSPH)
};

// What set the length of a part of a step (model.pressure = "dfsph", MixtureSolver::substepCount):
// the step itself, max_part, the mixture's velocity CFL, the phases' drift CFL, or the explicit
// viscosity's bound (the equilibrium model).
enum class PartBound : std::uint8_t { Step, MaxPart, Velocity, Drift, Viscosity };
// Their names, in that order (mixsph bench --whole's parts_set_by).
inline constexpr std::array<const char*, 5> kPartBoundNames{"step", "max_part", "velocity", "drift", "viscosity"};
inline constexpr std::size_t kPartBounds = kPartBoundNames.size();

// The parts of the steps and what the incompressible solves did (model.pressure = "dfsph").
struct PressureReport {
  int substeps = 1;  // parts the last step was taken in (1 with WCSPH)
  // Since the start: parts taken, the solves' evaluations, and the mean compression
  // max(0, rho / rho_m - 1) at the start of each part, summed over the parts.
  std::uint64_t parts = 0, divergenceIterationsTotal = 0, densityIterationsTotal = 0;
  double compressionSum = 0;
  // Since the start: the parts each bound set, the one that allowed the shortest part when the
  // rest of the step was divided (indexed by PartBound).
  std::array<std::uint64_t, kPartBounds> partsSetBy{};
};

// Wall-clock milliseconds of the stages of one step (the paper's Table 1 columns).
// `control` is the part of momentum spent in the controls of individual phases.
struct StageTimes {
  double neighbors = 0, density = 0, momentum = 0, transport = 0, step = 0, control = 0;
  StageTimes& operator+=(const StageTimes& o) {
    neighbors += o.neighbors;
    density += o.density;
    momentum += o.momentum;
    transport += o.transport;
    step += o.step;
    control += o.control;
    return *this;
  }
  StageTimes& operator*=(double f) {
    neighbors *= f;
    density *= f;
    momentum *= f;
    transport *= f;
    step *= f;
    control *= f;
    return *this;
  }
};

class MixtureSolver {
 public:
  MixtureSolver(const SolverParams& params, PhaseTable phases, InitialFluid fluid,
                std::unique_ptr<BoundaryModel> walls, ExecutionPolicy policy = {});

  // Advances by one time step; throws BlowUpError if the state stops being finite or a
  // particle moves more than half a support radius in a step.
  void step();

  double time() const { return double(steps_) * params_.timeStep + subTime_; }
  std::uint64_t stepCount() const { return steps_; }
  const SolverParams& params() const { return params_; }
  const PhaseTable& phases() const { return phases_; }
  const FieldStore& store() const { return store_; }
  const FluidFields& fields() const { return fields_; }
  const BoundaryModel& walls() const { return *walls_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const ExecutionPolicy& policy() const { return policy_; }
  const CubicSplineKernel& kernel() const { return kernel_; }

  Index particleCount() const { return store_.size(); }
  Index initialParticleCount() const { return initialCount_; }
  // Particles removed so far because they left the domain.
  Index removedParticles() const { return removed_; }
  // Emitters and sinks (fluid_sources.hpp), before the first step.
  void setSources(const FluidSources& sources);
  const std::vector<Emitter>& emitters() const { return emitters_; }
  // Particles emitted and taken by sinks so far, and per phase the volumes (sum alpha_k V0,
  // in m^3) they brought and took, with what left the domain.
  Index emittedParticles() const { return emitted_; }
  Index sunkParticles() const { return sunk_; }
  const std::vector<double>& emittedVolume() const { return emittedVolume_; }
  const std::vector<double>& removedVolume() const { return removedVolume_; }
  // Controls of individual phases (SPEC section 5, mixture/phase_control.hpp), before the
  // first step. While a prescribed-velocity control is active the particles are held in place:
  // no pressure, viscosity or advection, the transport alone runs with the prescribed phase
  // velocities (two phases).
  void addControl(std::unique_ptr<PhaseControl> control);
  const std::vector<std::unique_ptr<PhaseControl>>& controls() const { return controls_; }
  // Whether the last step held the particles (a prescribed velocity was active).
  bool heldLastStep() const { return heldLast_; }
  const StageTimes& lastStepTimes() const { return times_; }
  const TransportReport& lastTransport() const { return transportReport_; }
  const PressureReport& lastPressure() const { return pressureReport_; }
  // What the phase transport reads, from the current state (step 8; also for the benchmarks and
  // the transport's tests), the records of TransportInputs::points written first (two phases).
  TransportInputs prepareTransport();
  // The same without the records (points empty): the pair loops then read x and alpha one by one.
  TransportInputs transportInputs() const;
  // Bytes the solver holds between steps, by part.
  struct MemoryUse {
    std::size_t fields, neighbors, walls, transport, sort;
    std::size_t total() const { return fields + neighbors + walls + transport + sort; }
  };
  MemoryUse memoryUse() const;

  // The state a step reads from the steps before it, for checkpoints: every particle field in
  // its current order, the step count, the counts and volumes of fluid emitted and removed,
  // each emitter's next layer and the cells of the last sort. loadState() takes it into a solver
  // built from the same scene (throwing StreamError where it does not fit); the steps after it
  // are then bit for bit those of the solver that saved it.
  void saveState(ByteWriter& out) const;
  void loadState(ByteReader& in);

  // Mutable access for scene set-up and tests (e.g. imposing a velocity).
  FieldStore& mutableStore() { return store_; }
  // Changes the parameters that may change during a run (drag, viscosities, diffusion,
  // transport, model, gravity, time step; not the spacing, kernel or domain), e.g. to let a
  // scene settle before an experiment starts. Throws std::invalid_argument otherwise.
  void changeParams(const SolverParams& params);
  // After the fractions were changed from outside (scene set-up): the mixture's rest density
  // and velocity from them.
  void refreshFromFractions() { updateFromFractions(); }
  // Sets the clock back to t = 0 (after a settling phase), keeping the state.
  void restartClock() { steps_ = 0; }

 private:
  StageTimes advance();              // steps 0-9 by dt_
  // The parts of `rest` the velocities allow (1 with WCSPH), and what bounds them.
  struct PartCount {
    int parts = 1;
    PartBound bound = PartBound::Step;
  };
  PartCount substepCount(double rest) const;
  void emitFluid();                  // step 0 (sources)
  // Step 1. With densityFollows, the sort's order goes into rho's storage, which the density
  // then writes again; a held step, which keeps its densities, lets the sort use its own.
  void sortAndFindNeighbors(bool densityFollows = true);
  void computeDensityAndPressure();  // steps 2-3
  // Step 4 into f; without pressure (p not read): the viscous force alone, the walls'
  // pressure carrying neither gravity nor a moving wall's acceleration, but for the share of it
  // without the fluid's pressure times `push` (BoundaryModel::ForceInputs::push).
  void computeForces(std::span<Vec3> f, bool pressure, const Vec3& push = {});
  // Whether DFSPH takes the walls' pressure force in two shares (BoundaryModel::ForceInputs):
  // static walls only.
  bool wallsInTwoShares() const { return params_.pressure == PressureSolver::Dfsph && !walls_->moves(); }
  // model.pressure = "dfsph" in place of steps 3-4 (mixture/incompressible_step.cpp):
  void addIncompressibleFields();
  void prepareSolves();         // b_i, G_i, c_i, A_i at the new positions, q's and p's warm starts
  void warmStartDivergence();   // q from the part before, where the divergence solve acts
  // The velocities divergence-free; returns whether v holds the fluid's share of the density
  // solve's first force (its last pass, of the forces alone, summed it too).
  bool solveDivergence();
  double viscousStepBound() const;  // the explicit viscosity's largest stable step (s)
  void computeViscousForces();  // Eq. 14 and the walls' friction (dynamic: into u_k; equilibrium: fv)
  // The pressure that keeps the density at the rest density; held: as solveDivergence returned.
  void solveDensity(bool held);
  struct SolveContext;
  InverseDensity inverseDensity() const;  // b_i of the solves
  double jacobiFloor_ = 0;  // A_i's floor per unit b_i: half of a full neighbourhood's
  std::span<const Vec3> controlAccelerations();  // a^ctrl for step 5, or empty
  std::optional<Vec3d> heldVelocity() const;     // the active prescribed velocity, weighted
  void stepHeld(const Vec3d& velocity);
  void updateVelocities();           // steps 5-6
  void advect();                     // step 7
  void transportPhases();            // step 8
  void updateFromFractions();        // step 9
  void checkHealth() const;

  SolverParams params_;
  PhaseTable phases_;
  ExecutionPolicy policy_;
  CubicSplineKernel kernel_;
  UniformGrid grid_;
  FieldStore store_;
  FluidFields fields_;
  std::unique_ptr<BoundaryModel> walls_;
  CellSort sort_;
  NeighborList neighbors_;
  PhaseTransport transport_;
  TransportReport transportReport_{};
  PressureReport pressureReport_{};
  mutable BlockReduction<double> errorSum_;  // the solves' errors
  // The largest rates 1 / dt of the mixture's and the drifts' CFL (substepCount).
  mutable BlockReduction<std::array<double, 2>> rateMax_;
  StageTimes times_;
  std::uint64_t steps_ = 0;
  double dt_ = 0, dtLast_ = 0;  // the time step being taken (a part of the scene's with DFSPH), the last one
  double subTime_ = 0;          // time since the start of the scene's step (DFSPH's parts)
  Index initialCount_ = 0, removed_ = 0, emitted_ = 0, sunk_ = 0;
  std::vector<std::unique_ptr<PhaseControl>> controls_;
  bool heldLast_ = false;
  double controlMs_ = 0;  // of the current step
  std::vector<Emitter> emitters_;
  std::vector<Box> sinks_;
  std::vector<Vec3> emitScratch_;
  std::vector<double> emittedVolume_, removedVolume_;
  mutable std::vector<Index> healthScratch_;
};

}  // namespace mixsph
