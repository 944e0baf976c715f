#pragma once
// The output folder of a run as the preview renderer reads it: scene.json (the resolved
// scene) and frames/frame_NNNNN.ply (src/io/ply_writer.hpp). The renderer sees only these
// snapshots, never the solver.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "boundaries/wall_motion.hpp"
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

// A tank (its fluid side) or solid box, drawn as its outline.
struct BoxWall {
  Box box;             // where the scene places it, before any motion
  RigidMotion motion;  // stands still unless the wall moves
};

// A shaped wall (sphere, cylinder, revolution, mesh), drawn as glass: its boundary particles
// of one layer, s/2 below the surface the fluid touches, as faint translucent splats.
struct ShapedWall {
  std::vector<Vec3T<float>> x;  // where the scene places them, before any motion
  RigidMotion motion;
};

// What the renderer needs of a scene.
struct RenderScene {
  double particleRadius = 0.005;   // m: half the particle spacing
  std::vector<std::string> phaseNames;
  std::vector<Vec3d> phaseColors;  // display colour of each phase, RGB in [0, 1]
  Box domain{{0, 0, 0}, {1, 1, 1}};
  std::vector<BoxWall> boxWalls;
  std::vector<ShapedWall> shapedWalls;
  std::vector<std::string> warnings;  // one line per wall left out: which and why
  double frameRate = 25;              // frames per simulated second

  // The simulated time of frame `number` (s): what poses the moving walls.
  double frameTime(std::uint64_t number) const { return double(number) / frameRate; }
};

// Samples the shaped walls (a moment for large scenes: once per render, not per frame). A
// wall whose geometry cannot be built (a mesh file that does not resolve from a run folder's
// copy of the scene) is left out with a line in `warnings` naming it after `where`.
RenderScene renderSceneOf(const Scene& scene, const std::string& where = "scene");

// Reads runDir/scene.json. Throws InputError naming the file when it is missing or invalid;
// prints the scene's warnings to stderr, one line each.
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
