#include <memory>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <vector>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/scene_bench.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

namespace {

// A column of the table `mixsph bench` prints: the row's key, its header, and its printf
// conversion ('f' or 'g') with that precision.
struct Column {
  const char* key;
  const char* header;
  int precision;
  char conversion = 'f';
};

// The step's stages and what they add up to, in both tables.
const std::vector<Column> kStages{{"neighbors_ms", "neighbors_ms", 2}, {"density_ms", "density_ms", 2},
                                  {"momentum_ms", "momentum_ms", 2},   {"transport_ms", "transport_ms", 2},
                                  {"control_ms", "control_ms", 2},     {"ms_per_step", "ms_per_step", 2},
                                  {"sec_per_frame", "sec_per_frame", 2}};

std::vector<Column> withStages(std::vector<Column> before, const std::vector<Column>& after) {
  before.insert(before.end(), kStages.begin(), kStages.end());
  before.insert(before.end(), after.begin(), after.end());
  return before;
}

const std::vector<Column> kFirstSteps =
    withStages({{"N", "N", 0}, {"spacing", "spacing", 4, 'g'}, {"dt_ms", "dt_ms", 3, 'g'}},
               {{"peak_rss_bytes_per_particle", "bytes/ptcl", 0}});
const std::vector<Column> kWholeRuns = withStages(
    {{"N", "N", 0}, {"steps", "steps", 0}, {"simulated_s", "sim_s", 3, 'g'}, {"wall_s", "wall_s", 1}},
    {{"wall_s_per_simulated_s", "wall_per_sim", 1}, {"corrected_per_step", "corrected", 0}});

}  // namespace

int benchCommand(const BenchArgs& args) {
  if (args.endTime && !args.whole) throw InputError("--end-time", "applies to whole runs only: add --whole");
  // Validate every scene before running any.
  std::vector<Scene> scenes;
  for (const std::string& file : args.scenes) scenes.push_back(loadScene(file, args.sets));

  const BenchSettings firstSteps{args.steps, args.warmup, args.from, ExecutionPolicy{args.threads}};
  const WholeRunSettings whole{args.endTime, ExecutionPolicy{args.threads}};
  const std::vector<Column>& columns = args.whole ? kWholeRuns : kFirstSteps;
  if (!args.json) {
    std::printf("%-22s", "case");
    for (const Column& c : columns) std::printf(" %13s", c.header);
    std::printf("\n");
  }
  schema::Json rows = schema::Json::array();
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const schema::Json row = args.whole ? benchWholeRun(scenes[s], args.scenes[s], whole)
                                        : benchScene(scenes[s], args.scenes[s], firstSteps);
    if (args.json) {
      rows.push_back(row);
      continue;
    }
    std::printf("%-22s", row["case"].get<std::string>().c_str());
    for (const Column& c : columns)
      std::printf(c.conversion == 'g' ? " %13.*g" : " %13.*f", c.precision, row[c.key].get<double>());
    std::printf("\n");
    if (row.contains("status") && row["status"] != "completed")
      std::printf("  %s\n", row["status"].get<std::string>().c_str());
    std::fflush(stdout);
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
