// mixsph experiment NAME --out DIR: the comparisons and analytic checks of docs/validation.md.

#include <cstdio>
#include <memory>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "experiments/experiment.hpp"

namespace mixsph {

namespace {

struct ExperimentArgs {
  std::string name, out, scenes = MIXSPH_SCENES_DIR;
  bool quick = false, quiet = false, full = false;
  std::optional<double> endTime;
  int threads = 0;
};

int experimentCommand(const ExperimentArgs& args) {
  for (const Experiment& e : experiments()) {
    if (e.name != args.name) continue;
    ExperimentOptions options{args.out,   args.scenes, args.quick, args.endTime, ExecutionPolicy{args.threads},
                              !args.quiet, args.full};
    e.run(options);
    if (!args.quiet)
      std::fprintf(stderr, "mixsph experiment: %s done, report in %s/report.md\n", e.name.c_str(), args.out.c_str());
    return 0;
  }
  std::string names;
  for (const Experiment& e : experiments()) names += (names.empty() ? "" : ", ") + e.name;
  throw InputError("experiment", "unknown experiment \"" + args.name + "\"; valid: " + names);
}

}  // namespace

Command addExperimentCommand(CLI::App& app) {
  auto args = std::make_shared<ExperimentArgs>();
  std::string help = "Rerun one of the paper's comparisons or an analytic check (docs/validation.md):";
  for (const Experiment& e : experiments()) help += "\n  " + e.name + ": " + e.summary;
  auto* cmd = app.add_subcommand("experiment", "Rerun a comparison of the paper or an analytic check");
  cmd->add_option("name", args->name, help)->required();
  cmd->add_option("--out,-o", args->out, "Output folder (CSV, PNG plots, report.md)")->required();
  cmd->add_flag("--quick", args->quick, "Reduced sizes (the tests' settings): minutes instead of tens of them");
  cmd->add_option("--end-time", args->endTime, "Simulated time of the paper scenes' runs (correction: its two-phase dam break; unmixing)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scenes", args->scenes, "Folder of the shipped scenes")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", args->quiet, "No progress lines");
  cmd->add_flag("--full", args->full,
                "table1: run every scene to its end (or --end-time) and report means over the whole runs");
  return {cmd, [args] { return experimentCommand(*args); }};
}

}  // namespace mixsph
