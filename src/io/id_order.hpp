#pragma once
// The order frames are written in: by particle id, so that a particle keeps its place from
// frame to frame although the solver reorders the particles along its curve every step.

#include <vector>

#include "mixture/mixture_solver.hpp"

namespace mixsph {

// The fluid particles' indices by increasing id: order[r] is the particle written r-th.
std::vector<Index> particlesInIdOrder(const MixtureSolver& solver);

}  // namespace mixsph
