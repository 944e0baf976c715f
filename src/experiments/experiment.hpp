#pragma once
// The validation experiments (docs/validation.md): each reruns one of the paper's comparisons
// or checks the model against an analytic result, and leaves CSV data, a markdown report and
// plots in its output folder. The measuring functions are separate from the writing, so that
// the tests assert the same numbers at reduced sizes.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/parallel.hpp"

namespace mixsph {

struct ExperimentOptions {
  std::string out;                // output folder
  std::string scenes;             // folder of the shipped scenes (scenes/ of the source tree)
  bool quick = false;             // reduced sizes (the tests' settings), minutes instead of tens of them
  std::optional<double> endTime;  // simulated time of the scene runs (correction, unmixing), if not the default
  ExecutionPolicy policy;         // threads
  bool verbose = true;            // progress lines on stderr
  bool full = false;              // table1: whole runs (hours) instead of the first steps' medians
};

struct Experiment {
  std::string name, summary;
  std::function<void(const ExperimentOptions&)> run;
};

// All experiments, by name.
const std::vector<Experiment>& experiments();

}  // namespace mixsph
