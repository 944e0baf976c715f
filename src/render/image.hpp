#pragma once
// An 8-bit RGB image, rows top to bottom, the form the PNG writer takes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

class Image {
 public:
  Image() = default;
  Image(int width, int height) : width_(width), height_(height), rgb_(std::size_t(width) * height * 3, 0) {}

  int width() const { return width_; }
  int height() const { return height_; }
  // The three bytes of pixel (x, y), x to the right, y down.
  std::uint8_t* pixel(int x, int y) { return rgb_.data() + (std::size_t(y) * width_ + x) * 3; }
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::uint8_t* p = rgb_.data() + (std::size_t(y) * width_ + x) * 3;
    return {p[0], p[1], p[2]};
  }
  // Stores a colour with channels in [0, 1] (clamped), rounded to the nearest byte.
  void set(int x, int y, const Vec3d& color) {
    std::uint8_t* p = pixel(x, y);
    for (int c = 0; c < 3; ++c) {
      const double v = color[c] < 0 ? 0 : (color[c] > 1 ? 1 : color[c]);
      p[c] = std::uint8_t(v * 255.0 + 0.5);
    }
  }
  const std::vector<std::uint8_t>& bytes() const { return rgb_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rgb_;
};

// `left` and `right` next to each other, top-aligned, on `fill` where one is shorter (e.g. two
// runs' final frames compared).
Image sideBySide(const Image& left, const Image& right, const Vec3d& fill = {1, 1, 1});

}  // namespace mixsph
