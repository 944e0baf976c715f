#include "control/pattern_field.hpp"

#include <algorithm>
#include <cmath>

#include <png.h>

#include "core/error.hpp"

namespace mixsph {

GreyImage readGreyPng(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw InputError(path, std::string("cannot read the image: ") + png.message);
  png.format = PNG_FORMAT_GRAY;
  std::vector<png_byte> bytes(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw InputError(path, "cannot decode the image: " + why);
  }
  GreyImage image;
  image.width = int(png.width);
  image.height = int(png.height);
  image.value.resize(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) image.value[i] = float(bytes[i]) / 255.0f;
  return image;
}

namespace {

// One pass of a normalised Gaussian along x (stride 1) or y (stride width).
std::vector<float> blurAxis(const GreyImage& in, double sigma, bool alongX) {
  if (sigma <= 0) return in.value;
  const int r = int(std::ceil(3 * sigma));
  std::vector<double> w(2 * r + 1);
  double sum = 0;
  for (int d = -r; d <= r; ++d) sum += w[d + r] = std::exp(-0.5 * d * d / (sigma * sigma));
  for (double& v : w) v /= sum;
  std::vector<float> out(in.value.size());
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      double acc = 0;
      for (int d = -r; d <= r; ++d) {
        const int xx = alongX ? std::clamp(x + d, 0, in.width - 1) : x;
        const int yy = alongX ? y : std::clamp(y + d, 0, in.height - 1);
        acc += w[d + r] * in.at(xx, yy);
      }
      out[std::size_t(y) * in.width + x] = float(acc);
    }
  return out;
}

}  // namespace

GreyImage blurred(const GreyImage& image, double sigmaX, double sigmaY) {
  GreyImage a = image;
  a.value = blurAxis(image, sigmaX, true);
  GreyImage b = a;
  b.value = blurAxis(a, sigmaY, false);
  return b;
}

PatternField::PatternField(GreyImage image, const PatternPlane& plane, double blurRadius) : plane_(plane) {
  const double pu = plane.width / image.width, pv = plane.height / image.height;  // pixel size (m)
  image_ = blurRadius > 0 ? blurred(image, blurRadius / pu, blurRadius / pv) : std::move(image);
  const int w = image_.width, h = image_.height;
  du_.resize(image_.value.size());
  dv_.resize(image_.value.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, w - 1);
      const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, h - 1);
      const std::size_t i = std::size_t(y) * w + x;
      du_[i] = x1 > x0 ? float((image_.at(x1, y) - image_.at(x0, y)) / ((x1 - x0) * pu)) : 0.0f;
      // Rows run down the image, v up it.
      dv_[i] = y1 > y0 ? float(-(image_.at(x, y1) - image_.at(x, y0)) / ((y1 - y0) * pv)) : 0.0f;
    }
}

bool PatternField::coordinates(const Vec3d& x, double& px, double& py) const {
  const Vec3d d = x - plane_.origin;
  const double u = dot(d, plane_.uAxis) / plane_.width, v = dot(d, plane_.vAxis) / plane_.height;
  if (!(u >= 0 && u <= 1 && v >= 0 && v <= 1)) return false;
  px = u * image_.width - 0.5;
  py = (1 - v) * image_.height - 0.5;
  return true;
}

double PatternField::bilinear(const std::vector<float>& v, int w, int h, double px, double py) {
  px = std::clamp(px, 0.0, double(w - 1));
  py = std::clamp(py, 0.0, double(h - 1));
  const int x0 = std::min(int(px), w - 1), y0 = std::min(int(py), h - 1);
  const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
  const double fx = px - x0, fy = py - y0;
  auto at = [&](int x, int y) { return double(v[std::size_t(y) * w + x]); };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
}

double PatternField::value(const Vec3d& x) const {
  double px, py;
  if (!coordinates(x, px, py)) {
    // Beyond the rectangle: the nearest edge's value.
    const Vec3d d = x - plane_.origin;
    const double u = std::clamp(dot(d, plane_.uAxis) / plane_.width, 0.0, 1.0);
    const double v = std::clamp(dot(d, plane_.vAxis) / plane_.height, 0.0, 1.0);
    px = u * image_.width - 0.5;
    py = (1 - v) * image_.height - 0.5;
  }
  return bilinear(image_.value, image_.width, image_.height, px, py);
}

Vec3d PatternField::gradient(const Vec3d& x) const {
  double px, py;
  if (!coordinates(x, px, py)) return {};
  const int w = image_.width, h = image_.height;
  return plane_.uAxis * bilinear(du_, w, h, px, py) + plane_.vAxis * bilinear(dv_, w, h, px, py);
}

}  // namespace mixsph
