#include "render/render_run.hpp"

#include "io/run_output.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"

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

RunRenderer::RunRenderer(const std::string& runDir, RenderSettings settings)
    : imageDir_((fs::path(runDir) / "images").string()),
      scene_(loadRenderScene(runDir)),
      settings_(std::move(settings)) {
  std::error_code ec;
  fs::create_directories(imageDir_, ec);
  if (ec) throw std::runtime_error("cannot create " + imageDir_ + ": " + ec.message());
  // Images of an earlier render (more frames, another --every) would mix with this one's.
  for (const auto& entry : fs::directory_iterator(imageDir_))
    if (entry.path().filename().string().rfind("frame_", 0) == 0) fs::remove(entry.path(), ec);
}

std::string RunRenderer::imagePath(std::uint64_t frame) const {
  return (fs::path(imageDir_) / frameFileName(frame, "png")).string();
}

std::string RunRenderer::renderToPng(const FrameFile& frame) const {
  const std::string path = imagePath(frame.number);
  writePng(renderFrame(readRunFrame(frame.path, scene_), scene_, settings_, scene_.frameTime(frame.number)), path);
  return path;
}

}  // namespace mixsph
