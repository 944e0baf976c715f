#include "render/png_writer.hpp"

#include <png.h>

#include <stdexcept>

#include "io/atomic_file.hpp"

namespace mixsph {

std::string encodePng(const Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = png_uint_32(image.width());
  png.height = png_uint_32(image.height());
  png.format = PNG_FORMAT_RGB;
  png.flags = PNG_IMAGE_FLAG_FAST;
  const png_int_32 stride = png_int_32(image.width()) * 3;
  // One pass into a buffer of the largest size the image can compress to.
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.bytes().data(), stride, nullptr))
    throw std::runtime_error(std::string("cannot encode PNG: ") + png.message);
  out.resize(size);
  png_image_free(&png);
  return out;
}

void writePng(const Image& image, const std::string& path) {
  writeFileAtomically(path, encodePng(image));
}

}  // namespace mixsph
