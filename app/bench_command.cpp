#include <memory>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/scene_bench.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

int benchCommand(const BenchArgs& args) {
  if (args.endTime && !args.whole) throw InputError("--end-time", "applies to whole runs only: add --whole");
  // Validate every scene before running any.
  std::vector<Scene> scenes;
  for (const std::string& file : args.scenes) scenes.push_back(loadScene(file, args.sets));

  schema::Json rows = schema::Json::array();
  if (args.whole) {
    if (!args.json)
      std::printf("%-22s %9s %8s %9s %9s %12s %10s %11s %12s %10s %11s %13s %12s %12s\n", "case", "N", "steps",
                  "sim_s", "wall_s", "neighbors_ms", "density_ms", "momentum_ms", "transport_ms", "control_ms",
                  "ms_per_step", "sec_per_frame", "wall_per_sim", "corrected");
    const WholeRunSettings settings{args.endTime, ExecutionPolicy{args.threads}};
    for (std::size_t s = 0; s < scenes.size(); ++s) {
      const schema::Json row = benchWholeRun(scenes[s], args.scenes[s], settings);
      if (args.json) {
        rows.push_back(row);
        continue;
      }
      std::printf("%-22s %9.0f %8.0f %9.3g %9.1f %12.2f %10.2f %11.2f %12.2f %10.2f %11.2f %13.2f %12.1f %12.0f\n",
                  row["case"].get<std::string>().c_str(), row["N"].get<double>(), row["steps"].get<double>(),
                  row["simulated_s"].get<double>(), row["wall_s"].get<double>(), row["neighbors_ms"].get<double>(),
                  row["density_ms"].get<double>(), row["momentum_ms"].get<double>(),
                  row["transport_ms"].get<double>(), row["control_ms"].get<double>(),
                  row["ms_per_step"].get<double>(), row["sec_per_frame"].get<double>(),
                  row["wall_s_per_simulated_s"].get<double>(), row["corrected_per_step"].get<double>());
      if (row["status"] != "completed") std::printf("  %s\n", row["status"].get<std::string>().c_str());
      std::fflush(stdout);
    }
    if (args.json) std::cout << (rows.size() == 1 ? rows[0] : rows).dump(2) << "\n";
    return 0;
  }
  if (!args.json)
    std::printf("%-22s %9s %8s %7s %12s %10s %11s %12s %10s %11s %13s %10s\n", "case", "N", "spacing", "dt_ms",
                "neighbors_ms", "density_ms", "momentum_ms", "transport_ms", "control_ms", "ms_per_step",
                "sec_per_frame", "bytes/ptcl");
  const BenchSettings settings{args.steps, args.warmup, args.from, ExecutionPolicy{args.threads}};
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const schema::Json row = benchScene(scenes[s], args.scenes[s], settings);
    if (args.json) {
      rows.push_back(row);
    } else {
      std::printf("%-22s %9.0f %8.4g %7.3g %12.2f %10.2f %11.2f %12.2f %10.2f %11.2f %13.2f %10.0f\n",
                  row["case"].get<std::string>().c_str(), row["N"].get<double>(), row["spacing"].get<double>(),
                  row["dt_ms"].get<double>(), row["neighbors_ms"].get<double>(), row["density_ms"].get<double>(),
                  row["momentum_ms"].get<double>(), row["transport_ms"].get<double>(), row["control_ms"].get<double>(),
                  row["ms_per_step"].get<double>(),
                  row["sec_per_frame"].get<double>(), row["peak_rss_bytes_per_particle"].get<double>());
      std::fflush(stdout);
    }
  }
  if (args.json) std::cout << (rows.size() == 1 ? rows[0] : rows).dump(2) << "\n";
  return 0;
}

}  // namespace mixsph

namespace mixsph {

Command addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Time the first steps of scenes, or whole runs, as the paper's Table 1");
  cmd->add_option("scenes", args->scenes, "Scene files")->required();
  cmd->add_option("--steps", args->steps, "Timed steps")->check(CLI::PositiveNumber);
  cmd->add_option("--warmup", args->warmup, "Untimed steps first")->check(CLI::NonNegativeNumber);
  cmd->add_option("--from", args->from, "Simulate to this time (s) first, untimed (e.g. into a splash)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->sets, "Override a scene value: path=value (repeatable)");
  cmd->add_flag("--json", args->json, "Print JSON instead of a table row");
  cmd->add_flag("--whole", args->whole,
                "Run each scene to its end and report means over all its steps (the paper's Table 1 averages "
                "whole runs); --steps, --warmup and --from do not apply");
  cmd->add_option("--end-time", args->endTime, "With --whole: end the runs here (s) instead of time.end")
      ->check(CLI::PositiveNumber);
  return {cmd, [args] { return benchCommand(*args); }};
}

}  // namespace mixsph
