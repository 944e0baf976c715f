#pragma once
// The preview renderer: fluid particles as lit spheres of radius s/2, coloured by their
// phase fractions, with exact per-pixel sphere depth (intersecting spheres cut each other
// right); surfaces (a phase's level set, `mixsph surface`) as opaque smooth-shaded triangles
// depth-tested with the spheres; box walls as thin depth-tested outlines, shaped walls as
// glass (their boundary particles as faint translucent splats over the fluid behind them).
//
// Parallel without atomics or locks, and independent of the thread count: particles are
// projected per particle, binned to 32x32-pixel tiles by a counting sort whose order is
// fixed (block by block, particle by particle), and each tile then gathers its particles and
// writes only its own pixels.

#include <span>

#include "geometry/mesh_data.hpp"
#include "render/frame_reader.hpp"
#include "render/image.hpp"
#include "render/render_settings.hpp"

namespace mixsph {

// The camera a frame is rendered with: settings.camera, or the default view of the domain.
Camera cameraFor(const RenderScene& scene, const RenderSettings& settings);

// A surface drawn opaque in one colour, its normals at the vertices averaged over their
// triangles (weighted by area) and interpolated across each, lit on the side facing the eye.
struct SurfaceLayer {
  MeshData mesh;  // world space (m)
  Vec3d color;    // RGB in [0, 1]
};

// Renders one frame, its moving walls at their pose at `time` (s; RenderScene::frameTime),
// and the surfaces with it. frame.phases must equal scene.phaseColors.size()
// (std::invalid_argument otherwise); fractions are clamped to [0, 1] and normalised before
// blending the colours.
Image renderFrame(const FrameData& frame, const RenderScene& scene, const RenderSettings& settings, double time = 0,
                  std::span<const SurfaceLayer> surfaces = {});

}  // namespace mixsph
