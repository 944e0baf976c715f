#pragma once
// The colour field c(x) of pattern control (SPEC section 5, the paper's Fig. 12): a greyscale
// image on a rectangle of a plane, c the grey level in [0, 1] (black 0) at x's projection onto
// the plane, bilinear between pixel centres and constant beyond the image's edges. The image
// may be blurred first (a Gaussian of a given radius in metres: a smooth potential reaches
// farther than the strokes). The gradient is taken by central differences of the pixels and
// interpolated the same way, so grad c is continuous inside the rectangle and zero outside it.

#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

struct PatternPlane {
  Vec3d origin;         // the image's lower left corner (m)
  Vec3d uAxis{1, 0, 0};  // along the image's width, to the right (unit)
  Vec3d vAxis{0, 0, -1};  // along its height, upwards in the image (unit, perpendicular to uAxis)
  double width = 1, height = 1;  // m
};

// A greyscale image: width x height values in [0, 1], rows top to bottom.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<float> value;
  float at(int x, int y) const { return value[std::size_t(y) * width + x]; }
};

// Reads a PNG (any colour type: converted to grey by libpng). Throws InputError naming the file
// if it cannot be opened or is not a PNG.
GreyImage readGreyPng(const std::string& path);

// A Gaussian blur of standard deviation (sigmaX, sigmaY) pixels, edges clamped.
GreyImage blurred(const GreyImage& image, double sigmaX, double sigmaY);

class PatternField {
 public:
  PatternField(GreyImage image, const PatternPlane& plane, double blurRadius);

  // c(x) and grad c(x) (1/m, in the plane).
  double value(const Vec3d& x) const;
  Vec3d gradient(const Vec3d& x) const;
  const GreyImage& image() const { return image_; }
  const PatternPlane& plane() const { return plane_; }

 private:
  // Bilinear sample of a pixel grid at x's projection; false outside the rectangle.
  bool coordinates(const Vec3d& x, double& px, double& py) const;
  static double bilinear(const std::vector<float>& v, int w, int h, double px, double py);

  GreyImage image_;
  PatternPlane plane_;
  std::vector<float> du_, dv_;  // dc/du, dc/dv per pixel (1/m)
};

}  // namespace mixsph
