#pragma once
// The output folder of a run: scene.json (the resolved scene), stats.csv, frames/ (one file
// per frame and format of output.formats: frame_NNNNN.ply, frame_NNNNN.vtu), frames.pvd (the
// ParaView time series of the .vtu frames, when written), checkpoints/ (io/checkpoint.hpp) and
// summary.json. Created only once the scene has been fully validated and sampled.

#include <memory>
#include <optional>
#include <string>

#include "core/byte_stream.hpp"
#include "io/checkpoint.hpp"
#include "io/pvd_writer.hpp"
#include "io/stats_writer.hpp"
#include "scene/scene.hpp"
#include "scene/schema.hpp"

namespace mixsph {

// frame_NNNNN.EXT, the name of frame `frame` in a run's frames/ folder.
std::string frameFileName(std::uint64_t frame, const std::string& extension);
// frame_NNNNN_PHASE.EXT, the surface of a phase in frame `frame` in a run's surfaces/ folder.
std::string surfaceFileName(std::uint64_t frame, const std::string& phase, const std::string& extension);

class RunOutput {
 public:
  // Creates `dir` (and dir/frames), removing the outputs of an earlier run there (frames,
  // checkpoints, statistics, files left half-written), and writes scene.json. Throws WriteError
  // naming the path it could not write.
  RunOutput(const std::string& dir, const Scene& scene);

  // Goes on with the folder of an interrupted run from a checkpoint's output state (what
  // saveState() wrote): stats.csv is cut back to the rows it had then, the frames written after
  // it are removed, frames.pvd lists the frames up to it again.
  static RunOutput resume(const std::string& dir, const Scene& scene, ByteReader& state);

  void writeFrame(const MixtureSolver& solver, const FrameRecord& record);
  void writeSummary(const schema::Json& summary);
  // The output's part of a checkpoint, and the checkpoint itself (io/checkpoint.hpp).
  void saveState(ByteWriter& out) const;
  std::string writeCheckpoint(const CheckpointHeader& header, const std::vector<std::byte>& payload) const;
  const std::string& dir() const { return dir_; }
  std::string framePath(std::uint64_t frame, const std::string& extension) const;

 private:
  RunOutput(std::string dir, const Scene& scene, StatsWriter stats);
  std::string dir_;
  Scene scene_;
  std::unique_ptr<StatsWriter> stats_;
  std::optional<PvdWriter> pvd_;  // with the vtu format
  std::uint64_t frames_ = 0;      // frames written
};

}  // namespace mixsph
