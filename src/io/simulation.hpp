#pragma once
// A simulation: a scene, its solver and the loop that advances it frame by frame, writing
// what RunOutput keeps and telling a progress display how far it is.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/parallel.hpp"
#include "core/byte_stream.hpp"
#include "io/checkpoint.hpp"
#include "io/energy_watch.hpp"
#include "io/run_output.hpp"
#include "mixture/mixture_solver.hpp"
#include "scene/scene.hpp"

namespace mixsph {

struct RunLimits {
  std::optional<double> endTime;       // overrides time.end
  std::optional<std::uint64_t> steps;  // overrides both
};

// Shown while running; implementations decide how (terminal line, plain lines, nothing).
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  virtual void update(double simTime, double endTime, std::uint64_t step, std::uint64_t totalSteps,
                      double wallSeconds) = 0;
  virtual void finish() = 0;
  // A line the user must see whether progress is shown or not (a warning, without a prefix).
  virtual void warn(const std::string& message) = 0;
};

// What a run does besides stepping: checkpoints, and an end on request (a signal).
struct RunControl {
  std::uint64_t checkpointSteps = 0;  // a checkpoint every so many steps (0: none); needs an output
  std::function<bool()> stop;         // asked after every step; true: checkpoint and end ("interrupted")
};

struct RunResult {
  bool completed = false;
  bool interrupted = false;  // ended by RunControl::stop, its state in a checkpoint
  std::string failure;  // the blow-up message, if any
  std::uint64_t steps = 0, frames = 0;
  double wallSeconds = 0;
  StageTimes meanMs;                   // per step, over the run
  std::vector<double> maxVolumeError;  // per phase, max over frames of |volume_rel_error|
  EnergyReport energy;                 // kinetic + potential over the frames (io/energy_watch.hpp)
  std::vector<std::string> warnings;   // each also told to the progress sink as it happens
};

// What the loop of Simulation::run() carries from step to step, besides the solver (and a
// checkpoint with it).
struct RunLoop {
  std::uint64_t total = 0, done = 0;  // steps of the run, and done so far
  std::uint64_t frames = 0;           // frames emitted (the last is frames - 1)
  std::uint64_t frameSteps = 0;       // steps since the last frame
  StageTimes frameSum, runSum;
  std::vector<double> minAlpha;   // per phase, over the frame's steps
  double corrected = 0, clamped = 0, parts = 0;  // sums over the frame's steps
  std::vector<double> maxVolumeError;
  std::vector<std::string> warnings;
  std::optional<EnergyWatch> energy;
  double wallBefore = 0;  // wall seconds of the run before it was resumed
};

class Simulation {
 public:
  // Samples the scene and builds the solver; throws InputError for a scene that cannot be
  // simulated. `source` names the scene in messages. ForRestore: no settling (initial.settle),
  // since restore() replaces the state.
  enum class Start { Settled, ForRestore };
  Simulation(Scene scene, std::string source, ExecutionPolicy policy = {}, Start start = Start::Settled);

  const Scene& scene() const { return scene_; }
  MixtureSolver& solver() { return *solver_; }
  const MixtureSolver& solver() const { return *solver_; }
  std::uint64_t totalSteps(const RunLimits& limits) const;

  // Runs to the end. Writes frames and statistics to `output` if given and calls `onFrame`
  // with each frame's record. A blow-up ends the run early (result.completed = false); the
  // frames written before it stay as they are.
  // A run restored from a checkpoint goes on where it was, to the end the first one had.
  RunResult run(const RunLimits& limits, RunOutput* output = nullptr, ProgressSink* progress = nullptr,
                const std::function<void(const FrameRecord&)>& onFrame = {}, const RunControl& control = {});

  // The run's state now (between steps of run(), or before it), as a checkpoint's payload less
  // the output's part: the loop's counters and sums, the energy watch, the solver. `wallSeconds`:
  // the wall time of this run() so far, added to that of the runs it resumed.
  void saveState(ByteWriter& out, double wallSeconds = 0) const;
  // Takes a checkpoint's payload (up to the output's part, which RunOutput::resume reads next);
  // throws StreamError where it does not fit this scene's solver.
  void restore(ByteReader& in);
  // The header of a checkpoint of the state now.
  CheckpointHeader checkpointHeader() const;

  // summary.json for a finished (or failed) run.
  schema::Json summary(const RunResult& result) const;

  // Whether something puts energy into the fluid (inflow, moving walls, controls), so that its total energy
  // may rightly grow and run() does not warn when it does: set for scenes with moving walls or
  // emitters or controls.
  bool energyInput() const { return energyInput_; }
  void setEnergyInput(bool on) { energyInput_ = on; }

 private:
  FrameRecord record(std::uint64_t frame, const StageTimes& msPerStep, const std::vector<double>& minAlpha,
                     double corrected, double clamped, double parts);

  void writeCheckpoint(RunOutput& output, double wallSeconds);

  Scene scene_;
  std::string source_;
  std::unique_ptr<MixtureSolver> solver_;
  std::vector<double> volume0_;
  bool energyInput_ = false;
  std::optional<RunLoop> loop_;  // once run() has started, or restore() has set it
};

}  // namespace mixsph
