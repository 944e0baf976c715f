#pragma once
// A pinhole camera for the preview renderer, and the view it gives of an image.

#include <string>

#include "core/vec3.hpp"
#include "neighbors/cell_sort.hpp"

namespace mixsph {

// Where the camera stands and looks. y is up in every scene (gravity points along -y), so the
// default camera keeps up = +y.
struct Camera {
  Vec3d eye{0, 0, 1};     // position (m)
  Vec3d target{0, 0, 0};  // point at the image centre (m), not at the eye
  Vec3d up{0, 1, 0};      // up on the image; not parallel to target - eye
  double fovY = 35;       // vertical field of view (degrees), in (0, 180)
};

// A 3/4 view of `domain` from the front (+z), above (+y) and a little to the right (+x),
// looking at its centre, from just far enough that every corner lies inside the image of the
// given aspect ratio (width / height), with a small margin.
Camera defaultCamera(const Box& domain, double aspect);

// "ex,ey,ez,tx,ty,tz,ux,uy,uz,fov" (eye, target, up, vertical field of view in degrees).
// Throws InputError naming `option` when the text is malformed or the camera degenerate.
Camera parseCamera(const std::string& text, const std::string& option = "--camera");

// Throws InputError naming `where` when the camera cannot form an image (eye on the target,
// up along the line of sight, field of view outside (0, 180), non-finite values).
void checkCamera(const Camera& camera, const std::string& where);

// A camera fitted to an image of width x height pixels: camera-space coordinates (right, up,
// depth along the line of sight) and pixel coordinates (x right, y down, pixel centres at
// i + 0.5).
class CameraView {
 public:
  CameraView(const Camera& camera, int width, int height);

  // Camera-space coordinates of a world point: x right, y up, z depth in front of the eye.
  Vec3d toCamera(const Vec3d& p) const {
    const Vec3d d = p - camera_.eye;
    return {dot(d, right_), dot(d, up_), dot(d, forward_)};
  }
  // Pixel position of a camera-space point with z > 0.
  double pixelX(const Vec3d& c) const { return cx_ + focal_ * c.x / c.z; }
  double pixelY(const Vec3d& c) const { return cy_ - focal_ * c.y / c.z; }
  // Camera-space direction through the pixel position (px, py), with depth component 1.
  Vec3d rayThrough(double px, double py) const { return {(px - cx_) / focal_, (cy_ - py) / focal_, 1.0}; }
  // Pixels per unit of x / z (or y / z).
  double focal() const { return focal_; }
  const Camera& camera() const { return camera_; }

 private:
  Camera camera_;
  Vec3d right_, up_, forward_;
  double focal_, cx_, cy_;
};

}  // namespace mixsph
