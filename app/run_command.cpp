#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <unistd.h>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/run_lock.hpp"
#include "io/simulation.hpp"
#include "render/render_run.hpp"
#include "scene/scene_loader.hpp"

namespace fs = std::filesystem;

namespace mixsph {

namespace {

// SIGINT and SIGTERM: the first asks the run to end after its step (with a checkpoint and the
// summary); a second ends the process at once, leaving the frames written whole so far.
volatile std::sig_atomic_t g_signals = 0;

extern "C" void onSignal(int) {
  const int seen = g_signals;
  g_signals = seen + 1;
  if (seen >= 1) _exit(kExitInterrupted);
}

struct SignalGuard {
  struct sigaction old[2];
  SignalGuard() {
    g_signals = 0;
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old[0]);
    sigaction(SIGTERM, &sa, &old[1]);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old[0], nullptr);
    sigaction(SIGTERM, &old[1], nullptr);
  }
};

// The steps between checkpoints of `every` simulated seconds (at least one), 0 for none.
std::uint64_t checkpointSteps(double every, double timeStep) {
  if (every <= 0) return 0;
  return std::max<std::uint64_t>(1, std::uint64_t(std::llround(every / timeStep)));
}

// The payload of the newest checkpoint of `dir` that is whole and fits `scene`; the ones that
// do not are named on stderr, and if none is left, the reasons are the error.
std::vector<std::byte> newestValidCheckpoint(const std::string& dir, const Scene& scene, std::string& used) {
  const std::vector<std::string> files = checkpointFiles(dir);
  if (files.empty())
    throw InputError(dir, "holds no checkpoint to resume from (a run writes them with --checkpoint-every, or when "
                          "interrupted with Ctrl-C or SIGTERM)");
  CheckpointHeader expected;
  expected.phases = std::uint32_t(scene.phases.size());
  expected.sceneHash = sceneHash(scene);
  std::string reasons;
  for (const std::string& f : files) {
    try {
      CheckpointHeader found;
      std::vector<std::byte> payload = readCheckpoint(f, expected, found);
      used = f;
      return payload;
    } catch (const CheckpointError& e) {
      std::fprintf(stderr, "mixsph: warning: %s%s\n", e.what(),
                   &f == &files.back() ? "" : "; trying the older checkpoint");
      reasons += (reasons.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  throw InputError("--resume", "no valid checkpoint in " + dir + ": " + reasons);
}

void refuseWithResume(const RunArgs& args) {
  const char* what = !args.scene.empty()          ? "a scene file"
                     : !args.sets.empty()         ? "--set"
                     : !args.formats.empty()      ? "--format"
                     : args.endTime || args.steps ? "--end-time or --steps"
                     : !args.out.empty()          ? "--out"
                                                  : nullptr;
  if (what)
    throw InputError("--resume", std::string("goes on with the scene and end recorded in the run folder: ") + what +
                                     " cannot change them");
}

}  // namespace

int runCommand(const RunArgs& args) {
  // From the start: a signal while the scene is sampled ends the run after its first step.
  const SignalGuard signals;
  const bool resuming = !args.resume.empty();
  if (resuming) refuseWithResume(args);
  if (!resuming && (args.scene.empty() || args.out.empty()))
    throw InputError("mixsph run", "needs a scene file and --out (or --resume FOLDER)");
  const std::string outDir = resuming ? args.resume : args.out;
  if (args.endTime && *args.endTime <= 0) throw InputError("--end-time", "must be > 0");
  if (args.checkpointEvery && *args.checkpointEvery < 0) throw InputError("--checkpoint-every", "must be >= 0");

  // Everything that can be wrong with the input is found before the output folder is written.
  // --format is the last override, so it wins over the scene and --set and is checked with them.
  Scene scene;
  std::string source = args.scene;
  std::vector<std::byte> checkpoint;
  std::string checkpointFile;
  if (resuming) {
    source = (fs::path(outDir) / "scene.json").string();
    if (!fs::exists(source)) throw InputError(outDir, "holds no scene.json: not the folder of a run");
    scene = loadScene(source);
    checkpoint = newestValidCheckpoint(outDir, scene, checkpointFile);
  } else {
    std::vector<std::string> overrides = args.sets;
    if (!args.formats.empty()) overrides.push_back("output.formats=" + schema::Json(args.formats).dump());
    scene = loadScene(args.scene, overrides);
  }
  const ExecutionPolicy policy{args.threads};
  Simulation sim(std::move(scene), source, policy,
                 resuming ? Simulation::Start::ForRestore : Simulation::Start::Settled);
  const RunLimits limits{args.endTime, args.steps};
  const auto& formats = sim.scene().output.formats;
  if (args.render && std::find(formats.begin(), formats.end(), "ply") == formats.end())
    throw InputError("--render", "renders the ply frames, and this scene writes none (add \"ply\" to output.formats)");

  const RunLock lock(outDir, args.force);
  std::optional<RunOutput> output;
  if (resuming) {
    ByteReader in(checkpoint);
    try {
      sim.restore(in);
      output.emplace(RunOutput::resume(outDir, sim.scene(), in));
    } catch (const StreamError& e) {
      throw InputError(checkpointFile, std::string("does not fit the run's scene: ") + e.what());
    }
  } else {
    output.emplace(outDir, sim.scene());
  }
  if (!args.quiet) {
    if (resuming)
      std::fprintf(stderr, "mixsph: %s, resuming at step %llu (t = %.6g s) from %s\n", sim.scene().name.c_str(),
                   static_cast<unsigned long long>(sim.solver().stepCount()), sim.solver().time(),
                   checkpointFile.c_str());
    else
      std::fprintf(stderr, "mixsph: %s, %u fluid and %u wall particles, %llu steps of %.3g ms -> %s\n",
                   sim.scene().name.c_str(), sim.solver().particleCount(), sim.solver().walls().particleCount(),
                   static_cast<unsigned long long>(sim.totalSteps(limits)), sim.solver().params().timeStep * 1e3,
                   outDir.c_str());
  }
  const auto progress = makeProgress(args.quiet);
  // Each frame is rendered from its PLY file, just written.
  std::optional<RunRenderer> renderer;
  if (args.render) renderer.emplace(outDir, RenderSettings{.policy = policy});
  const auto renderFrameFile = [&](const FrameRecord& r) {
    if (renderer) renderer->renderToPng({r.frame, output->framePath(r.frame, "ply")});
  };
  RunControl control;
  control.checkpointSteps = checkpointSteps(args.checkpointEvery.value_or(sim.scene().output.checkpointEvery),
                                            sim.solver().params().timeStep);
  control.stop = [] { return g_signals > 0; };
  const RunResult result = sim.run(limits, &*output, progress.get(), renderFrameFile, control);
  if (result.interrupted) {
    std::fprintf(stderr,
                 "mixsph: interrupted at step %llu (t = %.6g s); %llu frames and a checkpoint in %s\n"
                 "mixsph: go on with: mixsph run --resume %s\n",
                 static_cast<unsigned long long>(result.steps), sim.solver().time(),
                 static_cast<unsigned long long>(result.frames), outDir.c_str(), outDir.c_str());
    return kExitInterrupted;
  }
  if (!result.completed) {
    std::fprintf(stderr, "mixsph: error: %s\nmixsph: the %llu frames written before stay in %s\n",
                 result.failure.c_str(), static_cast<unsigned long long>(result.frames), outDir.c_str());
    return kExitBlowUp;
  }
  if (!args.quiet)
    std::fprintf(stderr, "mixsph: done, %llu steps in %.1f s (%.2f ms/step), %llu frames\n",
                 static_cast<unsigned long long>(result.steps), result.wallSeconds, result.meanMs.step,
                 static_cast<unsigned long long>(result.frames));
  return 0;
}

}  // namespace mixsph

namespace mixsph {

Command addRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Simulate a scene, writing frames and statistics into a folder");
  cmd->add_option("scene", args->scene, "Scene file (JSON)");
  cmd->add_option("--out,-o", args->out, "Output folder");
  cmd->add_option("--end-time", args->endTime, "Simulated time to reach (s), overriding time.end");
  cmd->add_option("--steps", args->steps, "Number of steps, overriding the end time");
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->sets, "Override a scene value: path=value (repeatable)");
  cmd->add_option("--format", args->formats, "Frame formats, comma-separated (ply, vtu), replacing output.formats")
      ->delimiter(',');
  cmd->add_flag("--quiet,-q", args->quiet, "No progress output (warnings are still shown)");
  cmd->add_flag("--render", args->render, "Also render each frame to OUT/images/frame_NNNNN.png (as `mixsph render`)");
  cmd->add_option("--checkpoint-every", args->checkpointEvery,
                  "Simulated seconds between checkpoints in OUT/checkpoints (overrides output.checkpoint_every)");
  cmd->add_option("--resume", args->resume,
                  "Go on with the run in this folder from its newest valid checkpoint (its scene.json, its end)");
  cmd->add_flag("--force", args->force, "Write into a folder even while another run holds it");
  return {cmd, [args] { return runCommand(*args); }};
}

}  // namespace mixsph
