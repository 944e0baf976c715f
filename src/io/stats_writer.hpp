#pragma once
// stats.csv: one row per output frame. Columns:
//   frame,step,time,n_fluid,dt,max_speed,mean_density_error,max_density_error,
//   kinetic_energy,potential_energy,
//   then per phase k: volume_k,volume_rel_error_k,min_alpha_k,
//   then ms_neighbors,ms_density,ms_momentum,ms_transport,ms_step,
//   then corrected_particles,clamped_particles,emitted,removed,ms_control,parts
// density error: rho_i / rho_m,i - 1 over the fluid particles (mean and max);
// kinetic_energy = sum_i sum_k 1/2 m_k,i |u_k,i|^2 and potential_energy = sum_i sum_k m_k,i
// (-g . (x_i - x_ref)), in J, with the phase masses m_k,i = alpha_k,i rho_k V0 and phase
// velocities u_k,i; x_ref is the corner of the domain lowest along g (with g = (0, -9.81, 0) the
// domain's lower corner, so the potential energy is m |g| (y - domain.min.y)), which makes the
// potential energy >= 0 for fluid inside the domain; their sum is the mechanical energy, which in
// a closed scene only decreases (mixture/diagnostics.hpp; io/energy_watch.hpp warns otherwise);
// volume_k = sum_i alpha_k,i V0 and volume_rel_error_k = (volume_k + removed_k - emitted_k -
// volume_k at frame 0) / (volume_k at frame 0 + emitted_k), with the volumes of phase k
// emitters brought and sinks and the domain's faces took: the volume the numerics lost; min_alpha_k: the smallest alpha_k the transport predicted before
// clamping, over the frame's steps (at frame 0, the smallest initial fraction); ms_*: the
// mean wall-clock milliseconds per step of each stage over the frame's steps;
// corrected_particles: mean number per step of particles whose first transport prediction went
// negative (those the lambda correction acts on); clamped_particles: mean number per step of
// particles with a negative fraction left for the clamp; emitted, removed: particles emitted so
// far, and removed so far by sinks or for leaving the domain; ms_control: the part of
// ms_momentum spent in the phase controls (scene `controls`); parts: the mean number of parts a
// step was taken in over the frame's steps (1 with WCSPH; DFSPH splits time.step by its CFL, so
// its mean part is dt / parts).

#include <cstdint>
#include <string>
#include <vector>

#include "mixture/mixture_solver.hpp"

namespace mixsph {

struct FrameRecord {
  std::uint64_t frame = 0, step = 0;
  double time = 0, dt = 0;
  Index fluidCount = 0;
  double maxSpeed = 0, meanDensityError = 0, maxDensityError = 0;
  double kineticEnergy = 0, potentialEnergy = 0;  // J
  std::vector<double> volume, volumeRelError, minAlpha;
  StageTimes msPerStep;
  double correctedParticles = 0, clampedParticles = 0;
  Index emitted = 0, removed = 0;
  double parts = 1;  // per step, over the frame's steps
};

class StatsWriter {
 public:
  // Creates the file and writes the header; throws WriteError naming the file.
  StatsWriter(const std::string& path, Index phases);
  // Goes on with the file of an interrupted run: its first `keepBytes` bytes (the header and
  // the rows up to a checkpoint) are kept, what follows is cut off.
  static StatsWriter resume(const std::string& path, std::uint64_t keepBytes);
  StatsWriter(StatsWriter&& o) noexcept;
  StatsWriter& operator=(StatsWriter&&) = delete;
  ~StatsWriter();

  // One row, on disk when this returns; a row that cannot be written whole is cut off again and
  // WriteError thrown, so the file never ends in part of a row.
  void write(const FrameRecord& r);
  std::uint64_t bytes() const { return bytes_; }  // the file's length
  static std::string header(Index phases);
  static std::string row(const FrameRecord& r);

 private:
  StatsWriter(int fd, std::string path, std::uint64_t bytes) : fd_(fd), path_(std::move(path)), bytes_(bytes) {}
  void append(const std::string& text);
  int fd_ = -1;
  std::string path_;
  std::uint64_t bytes_ = 0;
};

}  // namespace mixsph
