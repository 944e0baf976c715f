#include "io/stats_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"

namespace mixsph {

std::string StatsWriter::header(Index phases) {
  std::string h =
      "frame,step,time,n_fluid,dt,max_speed,mean_density_error,max_density_error,kinetic_energy,potential_energy";
  for (Index k = 0; k < phases; ++k) {
    const std::string s = std::to_string(k);
    h += ",volume_" + s + ",volume_rel_error_" + s + ",min_alpha_" + s;
  }
  h += ",ms_neighbors,ms_density,ms_momentum,ms_transport,ms_step,corrected_particles,clamped_particles,emitted,removed,ms_control,parts";
  return h;
}

StatsWriter::StatsWriter(const std::string& path, Index phases)
    : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)), path_(path) {
  if (fd_ < 0) throw WriteError(path, std::strerror(errno));
  append(header(phases) + "\n");
}

StatsWriter StatsWriter::resume(const std::string& path, std::uint64_t keepBytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw WriteError(path, std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || std::uint64_t(st.st_size) < keepBytes) {
    ::close(fd);
    throw InputError(path, "is shorter than at the checkpoint (" + std::to_string(keepBytes) +
                               " bytes): it was changed since");
  }
  if (::ftruncate(fd, off_t(keepBytes)) != 0 || ::lseek(fd, 0, SEEK_END) < 0) {
    const int e = errno;
    ::close(fd);
    throw WriteError(path, std::strerror(e));
  }
  return StatsWriter(fd, path, keepBytes);
}

StatsWriter::StatsWriter(StatsWriter&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)), bytes_(o.bytes_) {
  o.fd_ = -1;
}

StatsWriter::~StatsWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void StatsWriter::append(const std::string& text) {
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : ENOSPC;
      // Cut the part of the row that did reach the file.
      if (::ftruncate(fd_, off_t(bytes_)) == 0) ::lseek(fd_, 0, SEEK_END);
      throw WriteError(path_, std::strerror(e));
    }
    done += std::size_t(n);
  }
  bytes_ += text.size();
}

std::string StatsWriter::row(const FrameRecord& r) {
  std::ostringstream out;
  out << r.frame << ',' << r.step << ',' << std::setprecision(9) << r.time << ',' << r.fluidCount << ','
      << std::setprecision(6) << r.dt << ',' << r.maxSpeed << ',' << std::setprecision(6) << r.meanDensityError << ','
      << r.maxDensityError << ',' << std::setprecision(10) << r.kineticEnergy << ',' << r.potentialEnergy;
  for (std::size_t k = 0; k < r.volume.size(); ++k)
    out << ',' << std::setprecision(10) << r.volume[k] << ',' << std::setprecision(6) << r.volumeRelError[k] << ','
        << r.minAlpha[k];
  out << std::setprecision(5) << ',' << r.msPerStep.neighbors << ',' << r.msPerStep.density << ','
      << r.msPerStep.momentum << ',' << r.msPerStep.transport << ',' << r.msPerStep.step << ',' << std::setprecision(6)
      << r.correctedParticles << ',' << r.clampedParticles << ',' << r.emitted << ',' << r.removed << ','
      << std::setprecision(5) << r.msPerStep.control << ',' << std::setprecision(6) << r.parts << '\n';
  return out.str();
}

void StatsWriter::write(const FrameRecord& r) { append(row(r)); }

}  // namespace mixsph
