#pragma once
// The output folder of a run as the preview renderer reads it: scene.json (the resolved
// scene) and frames/frame_NNNNN.ply (src/io/ply_writer.hpp). The renderer sees only these
// snapshots, never the solver.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec3.hpp"
#include "neighbors/cell_sort.hpp"
#include "scene/scene.hpp"

namespace mixsph {

// One frame's fluid particles: positions and phase fractions.
struct FrameData {
  Index phases = 0;             // K
  std::vector<Vec3T<float>> x;  // positions (m)
  std::vector<float> alpha;     // alpha[i * K + k]
  Index size() const { return Index(x.size()); }
};

// What the renderer needs of a scene.
struct RenderScene {
  double particleRadius = 0.005;   // m: half the particle spacing
  std::vector<Vec3d> phaseColors;  // display colour of each phase, RGB in [0, 1]
  Box domain{{0, 0, 0}, {1, 1, 1}};
  std::vector<Box> walls;  // tanks (their fluid side) and solid boxes, drawn as outlines
  double frameRate = 25;   // frames per simulated second
};

RenderScene renderSceneOf(const Scene& scene);

// Reads runDir/scene.json. Throws InputError naming the file when it is missing or invalid.
RenderScene loadRenderScene(const std::string& runDir);

// A frame file of a run and its number (frame_00042.ply is 42).
struct FrameFile {
  std::uint64_t number = 0;
  std::string path;
};

// The frames of runDir/frames in increasing number. Throws InputError naming the folder when
// there is none.
std::vector<FrameFile> listFrames(const std::string& runDir);

// Parses a binary little-endian PLY with float or double x, y, z and alpha_0 ... alpha_{K-1}
// vertex properties (other properties are skipped). Throws InputError naming `where` when
// the bytes are not such a file.
FrameData decodePlyFrame(std::string_view bytes, const std::string& where);

// decodePlyFrame of the file at `path`.
FrameData readPlyFrame(const std::string& path);

}  // namespace mixsph
