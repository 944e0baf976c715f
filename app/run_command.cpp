#include <algorithm>
#include <cstdio>
#include <memory>

#include "app/commands.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "io/simulation.hpp"
#include "render/render_run.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

int runCommand(const RunArgs& args) {
  // Everything that can be wrong with the input is found before the output folder exists.
  // --format is the last override, so it wins over the scene and --set and is checked with them.
  std::vector<std::string> overrides = args.sets;
  if (!args.formats.empty()) overrides.push_back("output.formats=" + schema::Json(args.formats).dump());
  Scene scene = loadScene(args.scene, overrides);
  if (args.endTime && *args.endTime <= 0) throw InputError("--end-time", "must be > 0");
  Simulation sim(std::move(scene), args.scene, ExecutionPolicy{args.threads});
  RunLimits limits{args.endTime, args.steps};
  const auto& formats = sim.scene().output.formats;
  if (args.render && std::find(formats.begin(), formats.end(), "ply") == formats.end())
    throw InputError("--render", "renders the ply frames, and this scene writes none (add \"ply\" to output.formats)");

  RunOutput output(args.out, sim.scene());
  if (!args.quiet)
    std::fprintf(stderr, "mixsph: %s, %u fluid and %u wall particles, %llu steps of %.3g ms -> %s\n",
                 sim.scene().name.c_str(), sim.solver().particleCount(), sim.solver().walls().particleCount(),
                 static_cast<unsigned long long>(sim.totalSteps(limits)), sim.solver().params().timeStep * 1e3,
                 args.out.c_str());
  const auto progress = makeProgress(args.quiet);
  // Each frame is rendered from its PLY file, just written.
  std::optional<RunRenderer> renderer;
  if (args.render) renderer.emplace(args.out, RenderSettings{.policy = ExecutionPolicy{args.threads}});
  const auto renderFrameFile = [&](const FrameRecord& r) {
    if (renderer) renderer->renderToPng({r.frame, output.framePath(r.frame, "ply")});
  };
  const RunResult result = sim.run(limits, &output, progress.get(), renderFrameFile);
  if (!result.completed) {
    std::fprintf(stderr, "mixsph: error: %s\nmixsph: the %llu frames written before stay in %s\n",
                 result.failure.c_str(), static_cast<unsigned long long>(result.frames), args.out.c_str());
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
  cmd->add_option("scene", args->scene, "Scene file (JSON)")->required();
  cmd->add_option("--out,-o", args->out, "Output folder")->required();
  cmd->add_option("--end-time", args->endTime, "Simulated time to reach (s), overriding time.end");
  cmd->add_option("--steps", args->steps, "Number of steps, overriding the end time");
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->sets, "Override a scene value: path=value (repeatable)");
  cmd->add_option("--format", args->formats, "Frame formats, comma-separated (ply, vtu), replacing output.formats")
      ->delimiter(',');
  cmd->add_flag("--quiet,-q", args->quiet, "No progress output (warnings are still shown)");
  cmd->add_flag("--render", args->render, "Also render each frame to OUT/images/frame_NNNNN.png (as `mixsph render`)");
  return {cmd, [args] { return runCommand(*args); }};
}

}  // namespace mixsph
