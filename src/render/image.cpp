#include "render/image.hpp"

#include <algorithm>
#include <cstring>

namespace mixsph {

Image sideBySide(const Image& left, const Image& right, const Vec3d& fill) {
  Image out(left.width() + right.width(), std::max(left.height(), right.height()));
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) out.set(x, y, fill);
  auto paste = [&](const Image& part, int x0) {
    const std::size_t rowBytes = std::size_t(part.width()) * 3;
    for (int y = 0; y < part.height(); ++y)
      std::memcpy(out.pixel(x0, y), part.bytes().data() + std::size_t(y) * rowBytes, rowBytes);
  };
  paste(left, 0);
  paste(right, left.width());
  return out;
}

}  // namespace mixsph
