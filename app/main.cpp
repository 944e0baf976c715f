// mixsph: the command line of the simulator.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "core/build_info.hpp"
#include "core/error.hpp"
#include "scene/scene_loader.hpp"
#include "scene/scene_schema.hpp"

int main(int argc, char** argv) {
  using namespace mixsph;
  CLI::App app{"mixsph: multiphase fluids with the dynamic non-equilibrium mixture model (Jiang & Lan 2021)"};
  app.set_version_flag("--version",
                       std::string(build::version()) + " (" + build::commit() + ", " + build::precision() + ")");
  app.require_subcommand(1);

  RunArgs run;
  auto* runCmd = app.add_subcommand("run", "Simulate a scene, writing frames and statistics into a folder");
  runCmd->add_option("scene", run.scene, "Scene file (JSON)")->required();
  runCmd->add_option("--out,-o", run.out, "Output folder")->required();
  runCmd->add_option("--end-time", run.endTime, "Simulated time to reach (s), overriding time.end");
  runCmd->add_option("--steps", run.steps, "Number of steps, overriding the end time");
  runCmd->add_option("--threads", run.threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  runCmd->add_option("--set", run.sets, "Override a scene value: path=value (repeatable)");
  runCmd->add_flag("--quiet,-q", run.quiet, "No progress output");

  BenchArgs bench;
  auto* benchCmd = app.add_subcommand("bench", "Time the first steps of scenes, as the paper's Table 1");
  benchCmd->add_option("scenes", bench.scenes, "Scene files")->required();
  benchCmd->add_option("--steps", bench.steps, "Timed steps")->check(CLI::PositiveNumber);
  benchCmd->add_option("--warmup", bench.warmup, "Untimed steps first")->check(CLI::NonNegativeNumber);
  benchCmd->add_option("--from", bench.from, "Simulate to this time (s) first, untimed (e.g. into a splash)")
      ->check(CLI::NonNegativeNumber);
  benchCmd->add_option("--threads", bench.threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  benchCmd->add_option("--set", bench.sets, "Override a scene value: path=value (repeatable)");
  benchCmd->add_flag("--json", bench.json, "Print JSON instead of a table row");

  std::string checkScene;
  std::vector<std::string> checkSets;
  auto* checkCmd = app.add_subcommand("check", "Validate a scene and print it resolved, defaults included");
  checkCmd->add_option("scene", checkScene, "Scene file")->required();
  checkCmd->add_option("--set", checkSets, "Override a scene value: path=value (repeatable)");

  app.add_subcommand("scene-reference", "Print the scene file reference (docs/scene-reference.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*runCmd) return runCommand(run);
    if (*benchCmd) return benchCommand(bench);
    if (*checkCmd) {
      std::cout << resolvedScene(loadScene(checkScene, checkSets)).dump(2) << "\n";
      return 0;
    }
    if (app.got_subcommand("scene-reference")) {
      std::cout << sceneReferenceMarkdown();
      return 0;
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "mixsph: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const BlowUpError& e) {
    std::fprintf(stderr, "mixsph: error: %s\n", e.what());
    return kExitBlowUp;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mixsph: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
