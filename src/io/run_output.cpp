#include "io/run_output.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "io/atomic_file.hpp"
#include "io/ply_writer.hpp"
#include "io/vtu_writer.hpp"
#include "scene/scene_loader.hpp"

namespace fs = std::filesystem;

namespace mixsph {

RunOutput::RunOutput(const std::string& dir, const Scene& scene) : dir_(dir), scene_(scene) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "frames", ec);
  if (ec) throw std::runtime_error("cannot create " + (fs::path(dir) / "frames").string() + ": " + ec.message());
  // Frames of an earlier run in the same folder would mix with this one's.
  for (const auto& entry : fs::directory_iterator(fs::path(dir) / "frames"))
    if (entry.path().filename().string().rfind("frame_", 0) == 0) fs::remove(entry.path(), ec);
  for (const char* name : {"summary.json", "stats.csv", "frames.pvd"}) fs::remove(fs::path(dir) / name, ec);
  writeFileAtomically((fs::path(dir) / "scene.json").string(), resolvedScene(scene).dump(2) + "\n");
  stats_ = std::make_unique<StatsWriter>((fs::path(dir) / "stats.csv").string(), Index(scene.phases.size()));
  const auto& formats = scene.output.formats;
  if (std::find(formats.begin(), formats.end(), "vtu") != formats.end())
    pvd_.emplace((fs::path(dir) / "frames.pvd").string());
}

std::string frameFileName(std::uint64_t frame, const std::string& extension) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%05llu.%s", static_cast<unsigned long long>(frame), extension.c_str());
  return name;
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
}

void RunOutput::writeSummary(const schema::Json& summary) {
  writeFileAtomically((fs::path(dir_) / "summary.json").string(), summary.dump(2) + "\n");
}

}  // namespace mixsph
