#pragma once
// PNG files of rendered images, through libpng.

#include <string>

#include "render/image.hpp"

namespace mixsph {

// The bytes of an 8-bit RGB PNG of `image`. Compression favours speed: previews are written
// once per frame and read rarely.
std::string encodePng(const Image& image);

// Writes `image` to `path` atomically (a viewer never sees half a file); throws
// std::runtime_error naming the path on failure.
void writePng(const Image& image, const std::string& path);

}  // namespace mixsph
