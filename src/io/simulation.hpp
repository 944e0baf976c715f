#pragma once
// A simulation: a scene, its solver and the loop that advances it frame by frame, writing
// what RunOutput keeps and telling a progress display how far it is.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/parallel.hpp"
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

struct RunResult {
  bool completed = false;
  std::string failure;  // the blow-up message, if any
  std::uint64_t steps = 0, frames = 0;
  double wallSeconds = 0;
  StageTimes meanMs;                   // per step, over the run
  std::vector<double> maxVolumeError;  // per phase, max over frames of |volume_rel_error|
  EnergyReport energy;                 // kinetic + potential over the frames (io/energy_watch.hpp)
  std::vector<std::string> warnings;   // each also told to the progress sink as it happens
};

class Simulation {
 public:
  // Samples the scene and builds the solver; throws InputError for a scene that cannot be
  // simulated. `source` names the scene in messages.
  Simulation(Scene scene, std::string source, ExecutionPolicy policy = {});

  const Scene& scene() const { return scene_; }
  MixtureSolver& solver() { return *solver_; }
  const MixtureSolver& solver() const { return *solver_; }
  std::uint64_t totalSteps(const RunLimits& limits) const;

  // Runs to the end. Writes frames and statistics to `output` if given and calls `onFrame`
  // with each frame's record. A blow-up ends the run early (result.completed = false); the
  // frames written before it stay as they are.
  RunResult run(const RunLimits& limits, RunOutput* output = nullptr, ProgressSink* progress = nullptr,
                const std::function<void(const FrameRecord&)>& onFrame = {});

  // summary.json for a finished (or failed) run.
  schema::Json summary(const RunResult& result) const;

  // Whether something puts energy into the fluid (inflow, moving walls, controls), so that its total energy
  // may rightly grow and run() does not warn when it does: set for scenes with moving walls or
  // emitters or controls.
  bool energyInput() const { return energyInput_; }
  void setEnergyInput(bool on) { energyInput_ = on; }

 private:
  FrameRecord record(std::uint64_t frame, const StageTimes& msPerStep, const std::vector<double>& minAlpha,
                     double corrected, double clamped);

  Scene scene_;
  std::string source_;
  std::unique_ptr<MixtureSolver> solver_;
  std::vector<double> volume0_;
  bool energyInput_ = false;
};

}  // namespace mixsph
