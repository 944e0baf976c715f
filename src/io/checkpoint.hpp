#pragma once
// Checkpoint files: the whole state of a run at one step, from which `mixsph run --resume`
// continues bit for bit (io/simulation.hpp writes and reads the payload).
//
// Layout (little-endian): the magic "MIXSPHCK", then the header (format version, bytes of a
// Real, phase count, the scene's hash, step, simulated time, payload length), the payload, and
// a CRC-32 of everything before it. A run's checkpoints are OUT/checkpoints/checkpoint_SSSSSSSSSSSS.mixck
// (SSSS: the step); each is written beside its name and renamed, synced to disk, and only the
// newest two are kept.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace mixsph {

// 2: the solver's state holds the last time step taken (DFSPH's parts). 3: the run's loop holds
// the parts of the frame's steps (stats.csv's `parts`). 4: DFSPH's fields (its pressure is the
// state field p; no b_i, A_i or, with the dynamic model, viscous force of their own). 5: DFSPH's
// Chebyshev iterate (pBefore). 6: DFSPH's predicted velocities as records of four Reals, the
// fourth the Chebyshev iterate (no pBefore).
inline constexpr std::uint32_t kCheckpointVersion = 6;

struct CheckpointHeader {
  std::uint32_t version = kCheckpointVersion;
  std::uint32_t realBytes = sizeof(Real);  // 4: float build, 8: double
  std::uint32_t phases = 0;
  std::uint32_t sceneHash = 0;  // sceneHash() of the run's resolved scene
  std::uint64_t step = 0;
  double time = 0;
};

// A checkpoint that cannot be resumed from, and why (the message names the file).
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// CRC-32 of the resolved scene's text: what a checkpoint belongs to.
std::uint32_t sceneHash(const Scene& scene);

// The file's bytes.
std::vector<std::byte> encodeCheckpoint(const CheckpointHeader& header, const std::vector<std::byte>& payload);

// The payload of checkpoint `path`, after checking it whole: a file that is not a checkpoint,
// truncated or with a wrong checksum, of another format version, precision, phase count or
// scene than `expected` throws CheckpointError saying which. `header` receives what it read.
std::vector<std::byte> readCheckpoint(const std::string& path, const CheckpointHeader& expected,
                                      CheckpointHeader& header);

// The checkpoints of a run folder, newest (highest step) first.
std::vector<std::string> checkpointFiles(const std::string& runDir);

// Writes a checkpoint of `step` into runDir/checkpoints and removes all but the newest `keep`.
// Returns its path; throws WriteError.
std::string writeCheckpoint(const std::string& runDir, const CheckpointHeader& header,
                            const std::vector<std::byte>& payload, std::size_t keep = 2);

}  // namespace mixsph
