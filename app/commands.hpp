#pragma once
// The subcommands of the mixsph program. Each add...Command() defines its options on the
// application and returns what runs it once parsed; the run returns the exit status:
// 0 success, 2 bad input (nothing written), 3 the simulation blew up, 4 an output could not be
// written (the path and the reason said), 130 interrupted (SIGINT or SIGTERM; resumable).

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mixsph {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitBlowUp = 3;
inline constexpr int kExitWriteFailure = 4;
inline constexpr int kExitInterrupted = 130;

struct Command {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};

struct RunArgs {
  std::string scene, out;
  std::optional<double> endTime;
  std::optional<std::uint64_t> steps;
  int threads = 0;
  std::vector<std::string> sets;
  std::vector<std::string> formats;  // --format: replaces the scene's output.formats when given
  bool quiet = false;
  bool render = false;  // also render each frame to out/images, as `mixsph render` does
  std::optional<double> checkpointEvery;  // simulated s; overrides output.checkpoint_every
  std::string resume;                     // a run folder to go on with
  bool force = false;                     // write into a folder another run holds
};
int runCommand(const RunArgs& args);
Command addRunCommand(CLI::App& app);

struct BenchArgs {
  std::vector<std::string> scenes;
  int steps = 50, warmup = 10, threads = 0;
  double from = 0;  // simulated time to reach, untimed, before the warm-up
  std::vector<std::string> sets;
  bool json = false;
  bool whole = false;             // whole runs: means over every step to the end
  std::optional<double> endTime;  // whole runs: end here instead of time.end
};
int benchCommand(const BenchArgs& args);
Command addBenchCommand(CLI::App& app);

Command addCheckCommand(CLI::App& app);
Command addSceneReferenceCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addPlotCommand(CLI::App& app);
Command addExperimentCommand(CLI::App& app);
Command addSurfaceCommand(CLI::App& app);

}  // namespace mixsph
