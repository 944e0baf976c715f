#pragma once
// The paper's control scenes (section 6.2: Fig. 6, 7, 12, 1) as numbers: what each control was
// meant to do, measured (scenes/bunny_transport, shape_control, pattern_control, filtration and
// their _small variants).

#include <string>
#include <vector>

#include "core/vec3.hpp"
#include "mixture/mixture_solver.hpp"
#include "render/image.hpp"
#include "scene/scene.hpp"

namespace mixsph {

// The share of phase k's volume within `reach` of a sphere (|x - c| <= r + reach).
double shareNearSphere(const MixtureSolver& solver, Index phase, const Vec3d& center, double radius, double reach);

// Phase k seen from above a pattern plane: the mean alpha_k of the particles whose projection
// falls into each cell of a grid over the image rectangle (`columns` across, square cells), against the pattern's
// darkness (1 - grey) over the same cells; the Pearson correlation over the cells holding fluid.
struct PatternMatch {
  int width = 0, height = 0;
  std::vector<double> alpha, darkness;  // per cell, rows top to bottom; alpha < 0: no fluid
  double correlation = 0;
};
// `control` is the index of the scene's pattern control (scene.controls).
PatternMatch matchPattern(const MixtureSolver& solver, const Scene& scene, std::size_t control, int columns);
// The pattern (left) and the phase (right) side by side, in the phases' colours.
Image patternImage(const PatternMatch& m, const Vec3d& phaseColor, const Vec3d& otherColor);

// Where a filter left the phases: the share of each phase's volume above the plane y = level, of
// all of it (the volume that left the scene included, as neither above nor below).
std::vector<double> shareAbove(const MixtureSolver& solver, double level);

struct ExperimentOptions;
// `mixsph experiment control`: the four scenes, report.md and pattern.png.
void controlExperiment(const ExperimentOptions& o);

}  // namespace mixsph
