#pragma once
// From a scene's `controls` to the solver's phase controls (control/phase_controls.hpp): shapes
// built and sampled into control particles, images read.

#include <string>

#include "mixture/mixture_solver.hpp"
#include "scene/scene.hpp"

namespace mixsph {

// Adds the scene's controls to the solver; throws InputError naming the JSON path for a region
// or target with no volume, a shape that holds no control particle, or an image that cannot be
// read.
void addControls(MixtureSolver& solver, const Scene& scene, const std::string& where);

}  // namespace mixsph
