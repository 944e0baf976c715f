#pragma once
// The output folder of a run: scene.json (the resolved scene), stats.csv, frames/ (one file
// per frame and format of output.formats: frame_NNNNN.ply, frame_NNNNN.vtu), frames.pvd (the
// ParaView time series of the .vtu frames, when written) and summary.json. Created only once
// the scene has been fully validated and sampled.

#include <memory>
#include <optional>
#include <string>

#include "io/pvd_writer.hpp"
#include "io/stats_writer.hpp"
#include "scene/scene.hpp"
#include "scene/schema.hpp"

namespace mixsph {

// frame_NNNNN.EXT, the name of frame `frame` in a run's frames/ folder.
std::string frameFileName(std::uint64_t frame, const std::string& extension);

class RunOutput {
 public:
  // Creates `dir` (and dir/frames), removing the outputs of an earlier run there, and
  // writes scene.json. Throws std::runtime_error naming the path it could not write.
  RunOutput(const std::string& dir, const Scene& scene);

  void writeFrame(const MixtureSolver& solver, const FrameRecord& record);
  void writeSummary(const schema::Json& summary);
  const std::string& dir() const { return dir_; }
  std::string framePath(std::uint64_t frame, const std::string& extension) const;

 private:
  std::string dir_;
  Scene scene_;
  std::unique_ptr<StatsWriter> stats_;
  std::optional<PvdWriter> pvd_;  // with the vtu format
};

}  // namespace mixsph
