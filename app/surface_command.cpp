// `surface`: the surfaces of the phases of a run's frames, as OBJ meshes and OpenVDB level sets
// (src/surface/phase_surface.hpp), in RUN/surfaces/frame_NNNNN_PHASE.{obj,vdb}.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "io/atomic_file.hpp"
#include "io/run_output.hpp"
#include "render/frame_reader.hpp"
#include "scene/scene_loader.hpp"
#include "surface/phase_surface.hpp"

namespace fs = std::filesystem;

namespace mixsph {

namespace {

struct SurfaceArgs {
  std::string dir;
  std::vector<std::string> phases;  // names; empty: every phase
  std::vector<std::string> formats{"obj", "vdb"};
  double voxel = 0;  // m; 0: s/2
  std::uint64_t every = 1;
  int threads = 0;
};

int surfaceCommand(const SurfaceArgs& args) {
  // Everything is checked before anything is written.
  const std::string sceneFile = (fs::path(args.dir) / "scene.json").string();
  if (!fs::exists(sceneFile)) throw InputError(args.dir, "holds no scene.json: not the folder of a run");
  const Scene scene = loadScene(sceneFile);
  std::vector<Index> chosen;
  for (const std::string& name : args.phases) {
    Index k = 0;
    while (k < scene.phases.size() && scene.phases[k].name != name) ++k;
    if (k == scene.phases.size()) {
      std::string known;
      for (const Phase& p : scene.phases) known += (known.empty() ? "" : ", ") + p.name;
      throw InputError("--phase", "no phase named '" + name + "' (the run's phases: " + known + ")");
    }
    chosen.push_back(k);
  }
  if (chosen.empty())
    for (Index k = 0; k < scene.phases.size(); ++k) chosen.push_back(k);
  bool obj = false, vdb = false;
  for (const std::string& f : args.formats) {
    if (f == "obj")
      obj = true;
    else if (f == "vdb")
      vdb = true;
    else
      throw InputError("--format", "unknown format '" + f + "' (obj, vdb)");
  }
  if (args.voxel < 0) throw InputError("--voxel", "must be >= 0");
  const std::vector<FrameFile> frames = listFrames(args.dir);

  SurfaceSettings settings;
  settings.spacing = scene.solver.spacing;
  settings.supportFactor = scene.solver.supportFactor;
  settings.voxel = args.voxel;
  const ExecutionPolicy policy{args.threads};
  const fs::path out = fs::path(args.dir) / "surfaces";
  fs::create_directories(out);

  const Stopwatch watch;
  std::size_t written = 0;
  for (std::size_t f = 0; f < frames.size(); f += args.every) {
    const FrameData frame = readPlyFrame(frames[f].path);
    for (Index k : chosen) {
      const std::string name = scene.phases[k].name;
      const PhaseSurface surface(frame, k, settings, policy);
      const auto file = [&](const char* extension) { return (out / surfaceFileName(frames[f].number, name, extension)).string(); };
      if (obj) {
        const SurfaceMesh mesh = surface.mesh();
        char comment[160];
        std::snprintf(comment, sizeof comment, "mixsph surface of phase %s (alpha = 1/2), frame %llu, volume %.6g m^3",
                      name.c_str(), (unsigned long long)frames[f].number, mesh.enclosedVolume());
        writeFileAtomically(file("obj"), encodeObj(mesh, comment));
      }
      if (vdb) surface.writeVdb(file("vdb"), "surface_" + name);
      ++written;
    }
  }
  std::fprintf(stderr, "mixsph: %zu surfaces of %zu frames written to %s in %.2f s\n", written,
               (frames.size() + args.every - 1) / args.every, out.c_str(), watch.seconds());
  return 0;
}

}  // namespace

Command addSurfaceCommand(CLI::App& app) {
  auto args = std::make_shared<SurfaceArgs>();
  auto* cmd = app.add_subcommand("surface", "Surfaces of the phases of a run's frames: RUN/surfaces/*.obj, *.vdb");
  cmd->add_option("dir", args->dir, "Output folder of `mixsph run` (scene.json, frames/ with PLY frames)")->required();
  cmd->add_option("--phase", args->phases, "Phases to mesh, by name (default: every phase)")->delimiter(',');
  cmd->add_option("--format", args->formats, "obj, vdb or both (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--voxel", args->voxel, "Voxel size in m (default: half the particle spacing)");
  cmd->add_option("--every", args->every, "Every N-th frame")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--threads", args->threads, "Threads (default: all cores)")->check(CLI::NonNegativeNumber);
  return {cmd, [args] { return surfaceCommand(*args); }};
}

}  // namespace mixsph
