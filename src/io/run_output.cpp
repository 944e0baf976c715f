#include "io/run_output.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/ply_writer.hpp"
#include "io/vtu_writer.hpp"
#include "scene/scene_loader.hpp"

namespace fs = std::filesystem;

namespace mixsph {

namespace {

bool writesVtu(const Scene& scene) {
  const auto& f = scene.output.formats;
  return std::find(f.begin(), f.end(), "vtu") != f.end();
}

// The frame number of frames/frame_NNNNN.EXT (or .EXT.part), or nothing for another file.
std::optional<std::uint64_t> frameNumber(const std::string& name) {
  unsigned long long n = 0;
  int used = 0;
  if (std::sscanf(name.c_str(), "frame_%llu%n", &n, &used) != 1 || used < 11) return std::nullopt;
  return n;
}

// Removes the frames numbered above `last` (all of them without `last`) and every file left
// half-written (*.part) by a run that was stopped.
void removeFramesAfter(const fs::path& frames, std::optional<std::uint64_t> last) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(frames, ec)) {
    const std::string name = entry.path().filename().string();
    const std::optional<std::uint64_t> n = frameNumber(name);
    if (!n) continue;
    if (!last || *n > *last || entry.path().extension() == ".part") fs::remove(entry.path(), ec);
  }
}

}  // namespace

RunOutput::RunOutput(const std::string& dir, const Scene& scene) : dir_(dir), scene_(scene) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "frames", ec);
  if (ec) throw WriteError((fs::path(dir) / "frames").string(), ec.message());
  // Frames and checkpoints of an earlier run in the same folder would mix with this one's.
  removeFramesAfter(fs::path(dir) / "frames", std::nullopt);
  fs::remove_all(fs::path(dir) / "checkpoints", ec);
  for (const char* name : {"summary.json", "stats.csv", "frames.pvd", "scene.json.part", "summary.json.part",
                           "frames.pvd.part"})
    fs::remove(fs::path(dir) / name, ec);
  writeFileAtomically((fs::path(dir) / "scene.json").string(), resolvedScene(scene).dump(2) + "\n");
  stats_ = std::make_unique<StatsWriter>((fs::path(dir) / "stats.csv").string(), Index(scene.phases.size()));
  if (writesVtu(scene)) pvd_.emplace((fs::path(dir) / "frames.pvd").string());
}

RunOutput::RunOutput(std::string dir, const Scene& scene, StatsWriter stats)
    : dir_(std::move(dir)), scene_(scene), stats_(std::make_unique<StatsWriter>(std::move(stats))) {}

RunOutput RunOutput::resume(const std::string& dir, const Scene& scene, ByteReader& state) {
  const auto statsBytes = state.get<std::uint64_t>();
  const auto frames = state.get<std::uint64_t>();
  std::vector<PvdWriter::Entry> entries(state.getLength(sizeof(double) + 8));
  for (PvdWriter::Entry& e : entries) {
    e.time = state.get<double>();
    e.file = state.getString();
  }
  RunOutput out(dir, scene, StatsWriter::resume((fs::path(dir) / "stats.csv").string(), statsBytes));
  out.frames_ = frames;
  if (frames > 0) removeFramesAfter(fs::path(dir) / "frames", frames - 1);
  if (writesVtu(scene)) out.pvd_.emplace((fs::path(dir) / "frames.pvd").string(), std::move(entries));
  return out;
}

std::string frameFileName(std::uint64_t frame, const std::string& extension) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%05llu.%s", static_cast<unsigned long long>(frame), extension.c_str());
  return name;
}

std::string surfaceFileName(std::uint64_t frame, const std::string& phase, const std::string& extension) {
  const std::string name = frameFileName(frame, extension);
  return name.substr(0, name.size() - extension.size() - 1) + "_" + phase + "." + extension;
}

std::string RunOutput::framePath(std::uint64_t frame, const std::string& extension) const {
  return (fs::path(dir_) / "frames" / frameFileName(frame, extension)).string();
}

void RunOutput::writeFrame(const MixtureSolver& solver, const FrameRecord& record) {
  for (const std::string& format : scene_.output.formats) {
    if (format == "ply") writePly(solver, framePath(record.frame, "ply"));
    if (format == "vtu") {
      const std::string path = framePath(record.frame, "vtu");
      writeVtu(solver, path);
      pvd_->add(solver.time(), "frames/" + fs::path(path).filename().string());
    }
  }
  stats_->write(record);
  frames_ = std::max(frames_, record.frame + 1);
}

void RunOutput::writeSummary(const schema::Json& summary) {
  writeFileAtomically((fs::path(dir_) / "summary.json").string(), summary.dump(2) + "\n");
}

void RunOutput::saveState(ByteWriter& out) const {
  out.put<std::uint64_t>(stats_->bytes());
  out.put<std::uint64_t>(frames_);
  const std::vector<PvdWriter::Entry> none;
  const std::vector<PvdWriter::Entry>& entries = pvd_ ? pvd_->entries() : none;
  out.put<std::uint64_t>(entries.size());
  for (const PvdWriter::Entry& e : entries) {
    out.put(e.time);
    out.putString(e.file);
  }
}

std::string RunOutput::writeCheckpoint(const CheckpointHeader& header, const std::vector<std::byte>& payload) const {
  return mixsph::writeCheckpoint(dir_, header, payload);
}

}  // namespace mixsph
