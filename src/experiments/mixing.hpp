#pragma once
// The paper's rapid-mixing comparison (Fig. 8) as numbers: two blocks of 800 and 1000 kg/m^3
// released side by side, once left alone and once stirred by a moving glass plate
// (scenes/fast_mixing*.json); how far each has mixed over time.

#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "mixture/mixture_solver.hpp"

namespace mixsph {

// The variance of phase 0's fraction over the fluid particles (all of volume V0): 1/4 for two
// unmixed halves, 0 for a uniform mixture; over its value at the start, the unmixed share.
double fractionVariance(const MixtureSolver& solver);

struct MixingHistory {
  std::vector<double> time, variance;  // per frame
  double msPerStep = 0;                // whole-run mean
};

// Runs `sceneFile` (fast_mixing or fast_mixing_stirred, or their _small variants) to `end` s,
// the variance at every frame.
MixingHistory measureMixing(const std::string& sceneFile, double end, const ExecutionPolicy& policy = {});

struct ExperimentOptions;
// `mixsph experiment mixing`: both runs, mixing.csv, mixing.png and report.md.
void mixingExperiment(const ExperimentOptions& o);

}  // namespace mixsph
