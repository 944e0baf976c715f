#pragma once
// Timing a scene's first steps, as the paper's Table 1 reports them: what `mixsph bench` prints
// and the `table1` experiment collects.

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

}  // namespace mixsph
