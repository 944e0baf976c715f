#pragma once
// How a frame is rendered: image size, camera, colours, threads.

#include <optional>
#include <string>

#include "core/parallel.hpp"
#include "render/camera.hpp"

namespace mixsph {

inline constexpr int kMaxImageSide = 16384;

struct RenderSettings {
  int width = 960, height = 540;       // pixels, each in [1, kMaxImageSide]
  std::optional<Camera> camera;        // default: defaultCamera(scene domain, width / height)
  Vec3d background{0.93, 0.93, 0.91};  // light neutral grey
  Vec3d wallColor{0.22, 0.22, 0.25};   // outlines of box walls
  double wallLineWidth = 1.5;          // pixels, > 0
  Vec3d glassColor{0.6, 0.63, 0.66};   // shaped walls: light grey glass
  double glassOpacity = 0.12;          // of one layer of a shaped wall seen face on, in [0, 1)
  ExecutionPolicy policy;              // threads; the image does not depend on their number
};

// "WxH" (e.g. "1920x1080"). Throws InputError naming `option` when malformed or out of range.
void parseImageSize(const std::string& text, RenderSettings& settings, const std::string& option = "--size");

}  // namespace mixsph
