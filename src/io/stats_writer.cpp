#include "io/stats_writer.hpp"

#include <iomanip>
#include <stdexcept>

namespace mixsph {

std::string StatsWriter::header(Index phases) {
  std::string h =
      "frame,step,time,n_fluid,dt,max_speed,mean_density_error,max_density_error,kinetic_energy,potential_energy";
  for (Index k = 0; k < phases; ++k) {
    const std::string s = std::to_string(k);
    h += ",volume_" + s + ",volume_rel_error_" + s + ",min_alpha_" + s;
  }
  h += ",ms_neighbors,ms_density,ms_momentum,ms_transport,ms_step,corrected_particles,clamped_particles,emitted,removed,ms_control";
  return h;
}

StatsWriter::StatsWriter(const std::string& path, Index phases) : out_(path), path_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  out_ << header(phases) << "\n";
  out_.flush();
}

void StatsWriter::write(const FrameRecord& r) {
  out_ << r.frame << ',' << r.step << ',' << std::setprecision(9) << r.time << ',' << r.fluidCount << ','
       << std::setprecision(6) << r.dt << ',' << r.maxSpeed << ',' << std::setprecision(6) << r.meanDensityError << ','
       << r.maxDensityError << ',' << std::setprecision(10) << r.kineticEnergy << ',' << r.potentialEnergy;
  for (std::size_t k = 0; k < r.volume.size(); ++k)
    out_ << ',' << std::setprecision(10) << r.volume[k] << ',' << std::setprecision(6) << r.volumeRelError[k] << ','
         << r.minAlpha[k];
  out_ << std::setprecision(5) << ',' << r.msPerStep.neighbors << ',' << r.msPerStep.density << ','
       << r.msPerStep.momentum << ',' << r.msPerStep.transport << ',' << r.msPerStep.step << ',' << std::setprecision(6)
       << r.correctedParticles << ',' << r.clampedParticles << ',' << r.emitted << ',' << r.removed << ','
       << std::setprecision(5) << r.msPerStep.control << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_ + " (disk full?)");
}

}  // namespace mixsph
