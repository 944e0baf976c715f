#pragma once
// Timing a scene, as the paper's Table 1 reports it: its first steps (medians) or its whole run
// (means), what `mixsph bench` prints and the `table1` experiment collects.

#include <optional>
#include <string>

#include "core/parallel.hpp"
#include "scene/scene.hpp"
#include "scene/schema.hpp"

namespace mixsph {

struct BenchSettings {
  int steps = 50, warmup = 10;
  double from = 0;  // simulated time to reach, untimed, before the warm-up
  ExecutionPolicy policy;
};

// Samples the scene, steps it to `from`, takes `warmup` untimed steps, then times `steps`
// steps. Returns one Table 1 row: case, N, boundary_particles, spacing, dt_ms, the medians of
// neighbors_ms, density_ms, momentum_ms, transport_ms, control_ms (the controls' part of
// momentum_ms) and ms_per_step, sec_per_frame, the
// growth of the process's peak memory while the scene ran (peak_rss_bytes_per_particle; 0 if
// an earlier, larger scene of the same process set the peak), the solver's own allocation
// (solver_bytes_per_particle), threads, precision and native_tuning.
schema::Json benchScene(const Scene& scene, const std::string& source, const BenchSettings& settings);

struct WholeRunSettings {
  std::optional<double> endTime;  // instead of the scene's time.end
  ExecutionPolicy policy;
};

// Runs the scene to its end, writing nothing, and returns the means over all its steps, as the
// paper's Table 1 reports them: case, N (at the start and the end), steps, simulated_s,
// wall_s, the means of neighbors_ms, density_ms, momentum_ms, transport_ms, control_ms and
// ms_per_step, sec_per_frame (the wall time over the frames), wall_s_per_simulated_s, the
// transport's corrected_per_step and clamped_per_step (means), max_volume_rel_error (over the
// phases and frames), peak_solver_bytes_per_particle (the solver's own allocation per particle,
// the largest at a frame), status ("completed" or the blow-up), threads, precision, native_tuning.
schema::Json benchWholeRun(const Scene& scene, const std::string& source, const WholeRunSettings& settings);

}  // namespace mixsph
