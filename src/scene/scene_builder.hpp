#pragma once
// From a validated scene to a solver: fluid blocks sampled on the particle lattice, walls
// sampled with boundary particles, the boundary model created by name.

#include <memory>
#include <vector>

#include "boundaries/boundary_particles.hpp"
#include "boundaries/wall_motion.hpp"
#include "geometry/shape.hpp"
#include "mixture/mixture_solver.hpp"
#include "scene/scene.hpp"

namespace mixsph {

struct SampledScene {
  InitialFluid fluid;
  WallSamples walls;
  std::vector<Index> wallOf;  // which walls[] entry each wall sample belongs to
  std::vector<Index> blockOf;  // which fluid[] entry each fluid particle belongs to
};

// A shape of the scene, placed by its scale, rotation and translation. Throws InputError naming
// `path` for what the shape's own checks refuse (a bad profile, an open mesh, a zero axis).
std::unique_ptr<Shape> makeShape(const ShapeSpec& spec, const std::string& type, const std::string& path);

// The motion a wall's `motion` describes.
RigidMotion wallMotion(const MotionSpec& spec);

// Samples fluid and walls; throws InputError if a fluid block holds no particle or fluid
// particles sit inside a wall (closer than s/2 to a boundary particle).
SampledScene sampleScene(const Scene& scene, const std::string& where);

// Lets the fluid settle before t = 0 (initial.settle), the phases held in place: 300 steps of a
// tenth of the time step, velocities damped by 10 % a step, then `duration` simulated seconds at
// the time step, velocities damped by e every 30 ms; then sets it to rest and the clock to 0.
void settle(MixtureSolver& solver, double duration);

// The solver of a scene, settled (initial.settle) unless `settle` is false (a solver whose state
// a checkpoint replaces).
std::unique_ptr<MixtureSolver> makeSolver(const Scene& scene, const std::string& where, ExecutionPolicy policy = {},
                                          bool settle = true);

}  // namespace mixsph
