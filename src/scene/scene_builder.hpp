#pragma once
// From a validated scene to a solver: fluid blocks sampled on the particle lattice, walls
// sampled with boundary particles, the boundary model created by name.

#include <memory>
#include <vector>

#include "boundaries/boundary_particles.hpp"
#include "boundaries/wall_motion.hpp"
#include "mixture/mixture_solver.hpp"
#include "scene/scene.hpp"

namespace mixsph {

struct SampledScene {
  InitialFluid fluid;
  WallSamples walls;
  std::vector<Index> wallOf;  // which walls[] entry each wall sample belongs to
};

// The motion a wall's `motion` describes.
RigidMotion wallMotion(const MotionSpec& spec);

// Samples fluid and walls; throws InputError if a fluid block holds no particle or fluid
// particles sit inside a wall (closer than s/2 to a boundary particle).
SampledScene sampleScene(const Scene& scene, const std::string& where);

std::unique_ptr<MixtureSolver> makeSolver(const Scene& scene, const std::string& where, ExecutionPolicy policy = {});

}  // namespace mixsph
