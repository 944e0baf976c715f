#pragma once
// A scene as plain values: what a scene file says, after validation. The solver's own
// parameters (SolverParams) are filled from it; JSON never reaches the solver.

#include <optional>
#include <string>
#include <vector>

#include "mixture/solver_params.hpp"
#include "particles/phase_table.hpp"

namespace mixsph {

// c_CFL when a scene gives neither a step nor a factor: the paper's step (0.1 ms at h = 0.01 m,
// c_s = 88.5 m/s is 0.885). The explicit step's acoustic limit for h = 2 s lies just above: a
// tank at rest stays calm at 0.9, rings at 1.0 and blows up at 1.2 (docs/validation.md, walls).
inline constexpr double kDefaultCfl = 0.9;

struct TimeSpec {
  std::optional<double> step;  // dt (s); or
  std::optional<double> cfl;   // c_CFL with dt = c_CFL h / c_s (the paper: 0.5 to 2)
  double end = 1.0;            // simulated time (s)
  double frameRate = 25.0;     // frames per simulated second
};

// A region filled with fluid particles on a lattice of the particle spacing.
struct FluidBlockSpec {
  std::string type = "box";
  Vec3d min, max;                 // box corners (m)
  std::vector<double> fractions;  // alpha_k, one per phase, summing to 1
  Vec3d velocity;                 // initial velocity of every phase (m/s)
};

// A wall sampled with boundary particles.
struct WallSpec {
  std::string type = "tank";
  Vec3d min, max;                       // box corners (m): the fluid side of a container
  std::vector<std::string> open{"+y"};  // container faces left open (tank only)
  int layers = 2;                       // boundary particle layers (a second layer stops splashes)
};

// How the fluid starts (docs/scene-reference.md, `initial`).
struct InitialSpec {
  bool fitToWalls = true;   // lattice at the same distance from every wall a fluid box touches
  bool hydrostatic = true;  // layers compressed to the hydrostatic pressure of their depth
};

struct OutputSpec {
  std::vector<std::string> formats{"ply"};  // frame formats
};

struct Scene {
  std::string name;
  std::string description;
  std::vector<Phase> phases;
  SolverParams solver;  // particles, model and its sub-objects
  TimeSpec time;
  Box domain{{0, 0, 0}, {1, 1, 1}};
  std::vector<FluidBlockSpec> fluid;
  std::vector<WallSpec> walls;
  InitialSpec initial;
  OutputSpec output;
};

}  // namespace mixsph
