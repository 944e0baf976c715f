#pragma once
// Rendering the frames of a run folder: what `mixsph render` and `mixsph run --render` do,
// and what other code (an experiment comparing runs) calls. For example, the final frames of
// two runs side by side:
//
//   const RenderSettings settings;  // 960x540, default camera
//   const Image a = renderRunFrame(dirA, listFrames(dirA).back().number, settings);
//   const Image b = renderRunFrame(dirB, listFrames(dirB).back().number, settings);
//   writePng(sideBySide(a, b), "compare.png");

#include <cstdint>
#include <string>

#include "render/frame_reader.hpp"
#include "render/image.hpp"
#include "render/png_writer.hpp"
#include "render/rasterizer.hpp"
#include "render/render_settings.hpp"

namespace mixsph {

// Renders frame `frame` of the run in `runDir`. Throws InputError naming the file or folder
// that is missing or invalid.
Image renderRunFrame(const std::string& runDir, std::uint64_t frame, const RenderSettings& settings);

// Phases drawn as their surfaces, runDir/surfaces/frame_NNNNN_PHASE.obj (`mixsph surface`), in
// their colours; the particles are then drawn as the other phases: those holding at least half
// of them, coloured by their blend.
struct SurfaceChoice {
  bool enabled = false;
  std::vector<std::string> phases;  // by name; empty: every phase
};

// Renders frames of one run folder to runDir/images/frame_NNNNN.png, reading the scene once.
class RunRenderer {
 public:
  // Reads runDir/scene.json (InputError naming it when missing or invalid), checks the
  // surfaces' phases (InputError naming --surface) and that each of `frames` has its surface
  // files (InputError naming the first missing), then creates runDir/images and removes the
  // frame images of an earlier render there.
  RunRenderer(const std::string& runDir, RenderSettings settings, const SurfaceChoice& surfaces = {},
              const std::vector<FrameFile>& frames = {});

  // Reads, renders and writes one frame; returns the image's path.
  std::string renderToPng(const FrameFile& frame) const;
  // runDir/images/frame_NNNNN.png, named like the frame files.
  std::string imagePath(std::uint64_t frame) const;
  const RenderScene& scene() const { return scene_; }

 private:
  std::string runDir_, imageDir_;
  RenderScene scene_;
  RenderSettings settings_;
  std::vector<Index> surfaces_;  // the phases drawn as surfaces

  std::string surfacePath(std::uint64_t frame, Index phase) const;
};

}  // namespace mixsph
