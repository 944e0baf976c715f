#pragma once
// stats.csv: one row per output frame. Columns:
//   frame,step,time,n_fluid,dt,max_speed,mean_density_error,max_density_error,
//   then per phase k: volume_k,volume_rel_error_k,min_alpha_k,
//   then ms_neighbors,ms_density,ms_momentum,ms_transport,ms_step,
//   then corrected_particles,clamped_particles
// density error: rho_i / rho_m,i - 1 over the fluid particles (mean and max);
// volume_k = sum_i alpha_k,i V0 and volume_rel_error_k = (volume_k - volume_k at frame 0) /
// volume_k at frame 0; min_alpha_k: the smallest alpha_k the transport predicted before
// clamping, over the frame's steps (at frame 0, the smallest initial fraction); ms_*: the
// mean wall-clock milliseconds per step of each stage over the frame's steps;
// corrected_particles: mean number per step of particles whose first transport prediction went
// negative (those the lambda correction acts on); clamped_particles: mean number per step of
// particles with a negative fraction left for the clamp.

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "mixture/mixture_solver.hpp"

namespace mixsph {

struct FrameRecord {
  std::uint64_t frame = 0, step = 0;
  double time = 0, dt = 0;
  Index fluidCount = 0;
  double maxSpeed = 0, meanDensityError = 0, maxDensityError = 0;
  std::vector<double> volume, volumeRelError, minAlpha;
  StageTimes msPerStep;
  double correctedParticles = 0, clampedParticles = 0;
};

class StatsWriter {
 public:
  // Creates the file and writes the header; throws std::runtime_error naming the file.
  StatsWriter(const std::string& path, Index phases);
  void write(const FrameRecord& r);  // one row, flushed

  static std::string header(Index phases);

 private:
  std::ofstream out_;
  std::string path_;
};

}  // namespace mixsph
