#include "render/render_run.hpp"

#include "io/run_output.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "geometry/obj_file.hpp"

namespace fs = std::filesystem;

namespace mixsph {

namespace {

// A frame file of the run, checked against its scene: a frame of another scene would be
// coloured with the wrong phases.
FrameData readRunFrame(const std::string& path, const RenderScene& scene) {
  FrameData frame = readPlyFrame(path);
  if (frame.phases != scene.phaseColors.size())
    throw InputError(path, "has " + std::to_string(frame.phases) + " phases, the run's scene.json " +
                               std::to_string(scene.phaseColors.size()));
  return frame;
}

// The particles holding at least half of the phases not in `drawn`, with the fractions of those
// in `drawn` set to 0 (so that their colour blends the others).
FrameData particlesOfOtherPhases(const FrameData& frame, const std::vector<Index>& drawn) {
  const Index K = frame.phases;
  std::vector<bool> surfaced(K, false);
  for (Index k : drawn) surfaced[k] = true;
  FrameData kept;
  kept.phases = K;
  for (Index i = 0; i < frame.size(); ++i) {
    const float* a = frame.alpha.data() + std::size_t(i) * K;
    double rest = 0;
    for (Index k = 0; k < K; ++k)
      if (!surfaced[k]) rest += std::clamp(double(a[k]), 0.0, 1.0);
    if (rest < 0.5) continue;
    kept.x.push_back(frame.x[i]);
    for (Index k = 0; k < K; ++k) kept.alpha.push_back(surfaced[k] ? 0.0f : a[k]);
  }
  return kept;
}

}  // namespace

Image renderRunFrame(const std::string& runDir, std::uint64_t frame, const RenderSettings& settings) {
  const RenderScene scene = loadRenderScene(runDir);
  const std::vector<FrameFile> frames = listFrames(runDir);
  const auto found = std::find_if(frames.begin(), frames.end(), [&](const FrameFile& f) { return f.number == frame; });
  if (found == frames.end())
    throw InputError((fs::path(runDir) / "frames").string(),
                     "no frame " + std::to_string(frame) + " (the run has frames " +
                         std::to_string(frames.front().number) + " to " + std::to_string(frames.back().number) + ")");
  return renderFrame(readRunFrame(found->path, scene), scene, settings, scene.frameTime(frame));
}

RunRenderer::RunRenderer(const std::string& runDir, RenderSettings settings, const SurfaceChoice& surfaces,
                         const std::vector<FrameFile>& frames)
    : runDir_(runDir),
      imageDir_((fs::path(runDir) / "images").string()),
      scene_(loadRenderScene(runDir)),
      settings_(std::move(settings)) {
  if (surfaces.enabled) {
    const auto& names = scene_.phaseNames;
    for (const std::string& name : surfaces.phases) {
      const auto found = std::find(names.begin(), names.end(), name);
      if (found == names.end()) {
        std::string known;
        for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
        throw InputError("--surface", "no phase named '" + name + "' (the run's phases: " + known + ")");
      }
      surfaces_.push_back(Index(found - names.begin()));
    }
    if (surfaces.phases.empty())
      for (Index k = 0; k < Index(names.size()); ++k) surfaces_.push_back(k);
    for (const FrameFile& frame : frames)
      for (Index k : surfaces_)
        if (!fs::exists(surfacePath(frame.number, k)))
          throw InputError(surfacePath(frame.number, k), "no such surface; make the surfaces first: mixsph surface " +
                                                             runDir_ + " --phase " + names[k] + " --format obj");
  }
  std::error_code ec;
  fs::create_directories(imageDir_, ec);
  if (ec) throw std::runtime_error("cannot create " + imageDir_ + ": " + ec.message());
  // Images of an earlier render (more frames, another --every) would mix with this one's.
  for (const auto& entry : fs::directory_iterator(imageDir_))
    if (entry.path().filename().string().rfind("frame_", 0) == 0) fs::remove(entry.path(), ec);
}

std::string RunRenderer::surfacePath(std::uint64_t frame, Index phase) const {
  return (fs::path(runDir_) / "surfaces" / surfaceFileName(frame, scene_.phaseNames[phase], "obj")).string();
}

std::string RunRenderer::imagePath(std::uint64_t frame) const {
  return (fs::path(imageDir_) / frameFileName(frame, "png")).string();
}

std::string RunRenderer::renderToPng(const FrameFile& frame) const {
  const std::string path = imagePath(frame.number);
  FrameData particles = readRunFrame(frame.path, scene_);
  std::vector<SurfaceLayer> layers;
  if (!surfaces_.empty()) {
    for (Index k : surfaces_)
      layers.push_back({readObjFile(surfacePath(frame.number, k), EmptyMesh::Allow), scene_.phaseColors[k]});
    particles = particlesOfOtherPhases(particles, surfaces_);
  }
  writePng(renderFrame(particles, scene_, settings_, scene_.frameTime(frame.number), layers), path);
  return path;
}

}  // namespace mixsph
