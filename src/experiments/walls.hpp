#pragma once
// The walls' experiments (docs/validation.md, walls; SPEC section 4's contract): a tank filled
// at rest stays at rest, impacts at edges and corners push no harder than at a flat wall, walls
// do not brake a dam break unless friction is asked for. The measuring functions are shared
// by `mixsph experiment walls` and the tests (tests/test_walls.cpp).

#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "experiments/experiment.hpp"

namespace mixsph {

// `mixsph experiment walls`: the three below for the default walls and the first round's.
void wallsExperiment(const ExperimentOptions& o);

// A 0.2 x 0.15 x 0.2 m tank filled from wall to wall with a 1:1 mixture of equal densities
// at s = 0.01 m, run to `end` seconds; maxima over its second half.
struct RestTank {
  double maxSpeed = 0;          // fastest particle (m/s)
  double maxPressure = 0;       // highest pressure, in units of rho g H
  double maxEdgePressure = 0;   // highest pressure of particles by two or three walls, in rho g H
  double energyGrowth = 0;      // largest rise of kinetic + potential energy over its start (J/kg)
};
RestTank measureRestTank(const std::vector<std::string>& overrides, double end, const ExecutionPolicy& policy = {});

// A block of water at 1 m/s hitting the wall x = 0 of a closed 0.4 m box without gravity:
// in the middle of the wall, by one side wall (an edge) or by two (a corner), or in the middle
// as the mirror image of the edge or the corner case (twice or four times as large), which a
// frictionless side wall makes it equal to.
enum class ImpactCase { Flat, EdgeMirror, Edge, CornerMirror, Corner };
struct Impact {
  double pressure = 0;  // max over time of the 99th percentile of the particles' pressures (Pa)
  double outside = 0;   // how far the farthest particle got beyond a wall face (m)
  bool lostParticles = false;
};
Impact measureImpact(ImpactCase c, const std::vector<std::string>& overrides, const ExecutionPolicy& policy = {});

// A block 0.2 x 0.04 x 0.1 m sliding at 1 m/s along the floor of a long, low tank, pressed
// down by gravity with nothing ahead of it: its momentum along the floor after 0.3 s over the
// start's (1 for frictionless walls, where only the fluid's own viscosity acts inside it).
double measureSlide(const std::vector<std::string>& overrides, const ExecutionPolicy& policy = {});

// The dam break of scenes/transport_small.json: the surge front (the 99.5th percentile of x)
// at time t; `scenes` is the folder of the shipped scenes.
double measureDamBreakFront(const std::string& scenes, double t, const std::vector<std::string>& overrides,
                            const ExecutionPolicy& policy = {});

}  // namespace mixsph
