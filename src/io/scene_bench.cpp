#include "io/scene_bench.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <vector>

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

schema::Json benchScene(const Scene& scene, const std::string& source, const BenchSettings& settings) {
  const double rssBefore = peakRssBytes();
  Simulation sim(scene, source, settings.policy);
  MixtureSolver& solver = sim.solver();
  while (solver.time() + 0.5 * solver.params().timeStep < settings.from) solver.step();
  for (int i = 0; i < settings.warmup; ++i) solver.step();
  std::vector<double> nb, de, mo, tr, st, co;
  for (int i = 0; i < settings.steps; ++i) {
    solver.step();
    const StageTimes& t = solver.lastStepTimes();
    nb.push_back(t.neighbors);
    de.push_back(t.density);
    mo.push_back(t.momentum);
    tr.push_back(t.transport);
    st.push_back(t.step);
    co.push_back(t.control);
  }
  const double n = solver.particleCount();
  const double msStep = median(st);
  const MixtureSolver::MemoryUse mem = solver.memoryUse();
  return {{"case", sim.scene().name},
          {"N", solver.particleCount()},
          {"boundary_particles", solver.walls().particleCount()},
          {"spacing", solver.params().spacing},
          {"dt_ms", solver.params().timeStep * 1e3},
          {"neighbors_ms", median(nb)},
          {"density_ms", median(de)},
          {"momentum_ms", median(mo)},
          {"transport_ms", median(tr)},
          {"control_ms", median(co)},
          {"ms_per_step", msStep},
          {"sec_per_frame", msStep * double(stepsPerFrame(sim.scene())) / 1e3},
          {"steps_per_frame", stepsPerFrame(sim.scene())},
          {"peak_rss_bytes_per_particle", (peakRssBytes() - rssBefore) / n},
          {"solver_bytes_per_particle", double(mem.total()) / n},
          {"solver_bytes_per_particle_by_part",
           {{"fields", double(mem.fields) / n},
            {"fluid_neighbors", double(mem.neighbors) / n},
            {"walls", double(mem.walls) / n},
            {"transport", double(mem.transport) / n},
            {"sort", double(mem.sort) / n}}},
          {"threads", resolvedThreadCount(solver.policy())},
          {"steps", settings.steps},
          {"from_time", settings.from},
          {"warmup", settings.warmup},
          {"precision", build::precision()},
          {"native_tuning", build::nativeTuning()}};
}

schema::Json benchWholeRun(const Scene& scene, const std::string& source, const WholeRunSettings& settings) {
  Simulation sim(scene, source, settings.policy);
  const MixtureSolver& solver = sim.solver();
  const double n0 = solver.particleCount();
  // The transport's counts are per-step means over each frame: weighted by the frame's steps.
  double corrected = 0, clamped = 0;
  // The solver's own allocation grows with the lists of a splash: its largest per particle at a frame.
  double peakBytes = 0;
  std::uint64_t lastStep = 0;
  const RunResult r = sim.run({.endTime = settings.endTime}, nullptr, nullptr, [&](const FrameRecord& f) {
    const double steps = double(f.step - lastStep);
    corrected += f.correctedParticles * steps;
    clamped += f.clampedParticles * steps;
    lastStep = f.step;
    peakBytes = std::max(peakBytes, double(solver.memoryUse().total()) / std::max(1.0, double(solver.particleCount())));
  });
  const double steps = double(std::max<std::uint64_t>(r.steps, 1));
  const double simulated = solver.time();
  double volumeError = 0;
  for (double e : r.maxVolumeError) volumeError = std::max(volumeError, e);
  schema::Json out = {{"case", sim.scene().name},
                      {"N", n0},
                      {"N_end", solver.particleCount()},
                      {"steps", r.steps},
                      {"simulated_s", simulated},
                      {"wall_s", r.wallSeconds},
                      {"neighbors_ms", r.meanMs.neighbors},
                      {"density_ms", r.meanMs.density},
                      {"momentum_ms", r.meanMs.momentum},
                      {"transport_ms", r.meanMs.transport},
                      {"control_ms", r.meanMs.control},
                      {"ms_per_step", r.meanMs.step},
                      {"sec_per_frame", r.frames > 1 ? r.wallSeconds / double(r.frames - 1) : r.wallSeconds},
                      {"wall_s_per_simulated_s", simulated > 0 ? r.wallSeconds / simulated : 0.0},
                      {"corrected_per_step", corrected / steps},
                      {"clamped_per_step", clamped / steps},
                      {"max_volume_rel_error", volumeError},
                      {"peak_solver_bytes_per_particle", peakBytes},
                      {"status", r.completed ? std::string("completed") : r.failure},
                      {"threads", resolvedThreadCount(solver.policy())},
                      {"precision", build::precision()},
                      {"native_tuning", build::nativeTuning()}};
  if (solver.params().pressure == PressureSolver::Dfsph) {
    // The steps' parts and the solves' work (mixture/incompressible_step.cpp).
    const PressureReport& p = solver.lastPressure();
    const double parts = double(std::max<std::uint64_t>(p.parts, 1));
    out["pressure"] = "dfsph";
    out["parts"] = p.parts;
    out["ms_per_part"] = r.wallSeconds * 1e3 / parts;
    out["density_iterations_per_part"] = double(p.densityIterationsTotal) / parts;
    out["divergence_iterations_per_part"] = double(p.divergenceIterationsTotal) / parts;
    out["mean_compression"] = p.compressionSum / parts;
    // Which bound set each part's length (mixture/incompressible_step.cpp, substepCount).
    schema::Json setBy = schema::Json::object();
    for (std::size_t b = 0; b < kPartBounds; ++b) setBy[kPartBoundNames[b]] = p.partsSetBy[b];
    out["parts_set_by"] = setBy;
  } else {
    out["pressure"] = "wcsph";
  }
  return out;
}

}  // namespace mixsph
