#pragma once
// The model against analytic results (SPEC section 6's "useful analytic facts"): the terminal
// drift of a mixture at rest, the drag relaxation of a slip, and the hydrostatic column.

#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "experiments/experiment_support.hpp"
#include "mixture/mixture_solver.hpp"

namespace mixsph {

// "explicit" or "implicit", as scene files name the drag integration.
const char* integrationName(DragIntegration integration);

// A tall, well-mixed column of three phases at rest in a closed box: after five drag
// relaxation times, the mean drift u_mk of each phase in the middle third of the column,
// averaged over a time window, against the terminal drift u_mk = g (rho_k - rho_m) / (k_d rho_m)
// (evaluated with each particle's rho_m and averaged the same way).
struct TerminalDrift {
  std::vector<double> density, expected, measured;  // per phase; vertical drift (m/s, up > 0)
  double time = 0, window = 0, relaxationTime = 0, kd = 0;
  Table history;  // time, then measured drift of each phase
};
// With model Equilibrium, the same column with the equilibrium model's drift at C_m = 1 / k_d,
// which SPEC section 6 links to the dynamic model's terminal drift (`integration` unused).
// `overrides` are scene settings applied last (e.g. the pressure solver).
TerminalDrift measureTerminalDrift(DragIntegration integration, bool quick, ExecutionPolicy policy = {},
                                   MixtureModel model = MixtureModel::Dynamic,
                                   const std::vector<std::string>& overrides = {});

// A free cube of uniform two-phase mixture, without gravity or walls, with an initial slip
// and no momentum: the slip decays as exp(-k_d rho_m (alpha_2/rho_1 + alpha_1/rho_2) t) (explicit drag: by the exact
// per-step factor 1 - k_d dt rho_m (...)) while sum_k alpha_k rho_k u_k stays constant.
struct DragRelaxation {
  double analyticRate = 0, fittedRate = 0;        // 1/s
  double stepFactor = 0, measuredStepFactor = 0;  // per step (explicit) or 1/(1 + ...) (implicit)
  // Change of sum_k alpha_k rho_k u_k, relative to sum_k |alpha_k rho_k u_k|: over the run,
  // and the largest in one step. Drag conserves it exactly; what remains is the round-off of
  // single-precision velocities (about 1e-8 per step, the same for every particle).
  double maxMomentumError = 0, maxStepMomentumError = 0;
  std::uint64_t steps = 0, parts = 0;  // steps taken, and the parts DFSPH took them in
  Table history;  // time, slip, analytic slip, momentum
};
DragRelaxation measureDragRelaxation(DragIntegration integration, bool quick, ExecutionPolicy policy = {},
                                     const std::vector<std::string>& overrides = {});

// A column at rest (one layer, or heavy under light): time-averaged pressure in height bins
// against rho g (H - y), below the surface layer; fractions must not change.
struct Hydrostatic {
  double maxRelativeError = 0;  // of pressure, over the bins deeper than two support radii
  double maxAlphaChange = 0, meanDensityError = 0, maxSpeed = 0;
  Table profile;  // y, measured p, expected p
};
Hydrostatic measureHydrostatic(bool twoLayers, bool quick, ExecutionPolicy policy = {},
                               const std::vector<std::string>& overrides = {});

// How far two phases (0 light, 1 heavy) have separated.
struct Separation {
  double lightAboveHeavy = 0;  // share of the light phase's volume above the heavy phase's centroid
  double centroidGap = 0;      // height of the light phase's centroid minus the heavy one's (m)
};
Separation measureSeparation(const MixtureSolver& solver);

// Mass of fluid (sum_k alpha_k rho_k V0 over the particles) above a height (along y), in kg.
double massAbove(const MixtureSolver& solver, double height);

// The first 0.4 s of an unmixing scene: the separation time (the first multiple of 20 steps at
// which 95 % of the light phase's volume lies above the heavy phase's centroid; infinity if
// not reached) and the spray, the mass above `sprayHeight` at 0.4 s (in unmixing_small, fluid
// thrown above a block that settles about 0.12 m high).
struct UnmixingStart {
  double separationTime = 0, sprayMass = 0;
};
UnmixingStart measureUnmixingStart(MixtureSolver& solver, double sprayHeight = 0.35);

}  // namespace mixsph
