#include <memory>
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "core/build_info.hpp"
#include "io/simulation.hpp"
#include "scene/scene_loader.hpp"

namespace mixsph {

namespace {

double peakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) * 1024.0;  // Linux reports kilobytes
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace

int benchCommand(const BenchArgs& args) {
  // Validate every scene before running any.
  std::vector<Scene> scenes;
  for (const std::string& file : args.scenes) scenes.push_back(loadScene(file, args.sets));

  schema::Json rows = schema::Json::array();
  if (!args.json)
    std::printf("%-22s %9s %8s %7s %12s %10s %11s %12s %11s %13s %10s\n", "case", "N", "spacing", "dt_ms",
                "neighbors_ms", "density_ms", "momentum_ms", "transport_ms", "ms_per_step", "sec_per_frame",
                "bytes/ptcl");
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const double rssBefore = peakRssBytes();
    Simulation sim(scenes[s], args.scenes[s], ExecutionPolicy{args.threads});
    MixtureSolver& solver = sim.solver();
    while (solver.time() + 0.5 * solver.params().timeStep < args.from) solver.step();
    for (int i = 0; i < args.warmup; ++i) solver.step();
    std::vector<double> nb, de, mo, tr, st;
    for (int i = 0; i < args.steps; ++i) {
      solver.step();
      const StageTimes& t = solver.lastStepTimes();
      nb.push_back(t.neighbors);
      de.push_back(t.density);
      mo.push_back(t.momentum);
      tr.push_back(t.transport);
      st.push_back(t.step);
    }
    const double n = solver.particleCount();
    const double msStep = median(st);
    const double secPerFrame = msStep * double(stepsPerFrame(sim.scene())) / 1e3;
    const double peak = peakRssBytes();
    const double bytesPerParticle = (peak - rssBefore) / n;
    schema::Json row = {{"case", sim.scene().name},
                        {"N", solver.particleCount()},
                        {"boundary_particles", solver.walls().particleCount()},
                        {"spacing", solver.params().spacing},
                        {"dt_ms", solver.params().timeStep * 1e3},
                        {"neighbors_ms", median(nb)},
                        {"density_ms", median(de)},
                        {"momentum_ms", median(mo)},
                        {"transport_ms", median(tr)},
                        {"ms_per_step", msStep},
                        {"sec_per_frame", secPerFrame},
                        {"steps_per_frame", stepsPerFrame(sim.scene())},
                        {"peak_rss_bytes_per_particle", bytesPerParticle},
                        {"solver_bytes_per_particle", double(solver.allocatedBytes()) / n},
                        {"threads", resolvedThreadCount(solver.policy())},
                        {"steps", args.steps},
                        {"from_time", args.from},
                        {"warmup", args.warmup},
                        {"precision", build::precision()},
                        {"native_tuning", build::nativeTuning()}};
    if (args.json) {
      rows.push_back(row);
    } else {
      std::printf("%-22s %9.0f %8.4g %7.3g %12.2f %10.2f %11.2f %12.2f %11.2f %13.2f %10.0f\n",
                  sim.scene().name.c_str(), n, solver.params().spacing, solver.params().timeStep * 1e3, median(nb),
                  median(de), median(mo), median(tr), msStep, secPerFrame, bytesPerParticle);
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
  auto* cmd = app.add_subcommand("bench", "Time the first steps of scenes, as the paper's Table 1");
  cmd->add_option("scenes", args->scenes, "Scene files")->required();
  cmd->add_option("--steps", args->steps, "Timed steps")->check(CLI::PositiveNumber);
  cmd->add_option("--warmup", args->warmup, "Untimed steps first")->check(CLI::NonNegativeNumber);
  cmd->add_option("--from", args->from, "Simulate to this time (s) first, untimed (e.g. into a splash)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->sets, "Override a scene value: path=value (repeatable)");
  cmd->add_flag("--json", args->json, "Print JSON instead of a table row");
  return {cmd, [args] { return benchCommand(*args); }};
}

}  // namespace mixsph
