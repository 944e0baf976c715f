#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "core/error.hpp"

namespace mixsph {

namespace {

double radians(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

Vec3d normalized(const Vec3d& v) {
  return v / norm(v);
}

}  // namespace

Camera defaultCamera(const Box& domain, double aspect) {
  // 35 degrees around from the front and 25 up: all three faces of a box read at once.
  const double azimuth = radians(35), elevation = radians(25);
  const Vec3d back{std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                   std::cos(azimuth) * std::cos(elevation)};
  Camera c;
  c.target = (domain.lo + domain.hi) * 0.5;
  c.up = {0, 1, 0};
  c.fovY = 35;
  const Vec3d forward = -back;
  const Vec3d right = normalized(cross(forward, c.up));
  const Vec3d up = cross(right, forward);
  // The corners fill at most 90% of the image in either direction.
  const double tanY = 0.9 * std::tan(radians(c.fovY) / 2), tanX = tanY * aspect;
  double distance = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d p{corner & 1 ? domain.hi.x : domain.lo.x, corner & 2 ? domain.hi.y : domain.lo.y,
                  corner & 4 ? domain.hi.z : domain.lo.z};
    const Vec3d d = p - c.target;
    // Depth of the corner from an eye at target + distance * back is distance + dot(d, forward).
    const double need = std::max(std::abs(dot(d, right)) / tanX, std::abs(dot(d, up)) / tanY) - dot(d, forward);
    distance = std::max(distance, need);
  }
  if (!(distance > 0)) distance = 1;  // a domain of zero size: any distance frames it
  c.eye = c.target + back * distance;
  return c;
}

void checkCamera(const Camera& camera, const std::string& where) {
  for (const Vec3d& v : {camera.eye, camera.target, camera.up})
    if (!isFinite(v)) throw InputError(where, "camera values must be finite numbers");
  if (!(camera.fovY > 0 && camera.fovY < 180))
    throw InputError(where, "the field of view must lie in (0, 180) degrees, got " + std::to_string(camera.fovY));
  const Vec3d view = camera.target - camera.eye;
  if (!(norm(view) > 0)) throw InputError(where, "the eye and the target must differ");
  if (!(norm(camera.up) > 0) || norm(cross(view, camera.up)) <= 1e-9 * norm(view) * norm(camera.up))
    throw InputError(where, "the up vector must not be zero or parallel to the line of sight");
}

Camera parseCamera(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    // Trailing text ("1.5m", "1,,2") is as wrong as no number at all.
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos)
      throw InputError(option, "'" + item + "' is not a number (expected ex,ey,ez,tx,ty,tz,ux,uy,uz,fov)");
    v.push_back(value);
  }
  if (v.size() != 10 || (!text.empty() && text.back() == ','))
    throw InputError(option, "expected 10 comma-separated numbers ex,ey,ez,tx,ty,tz,ux,uy,uz,fov, got '" + text + "'");
  Camera c{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, v[9]};
  checkCamera(c, option);
  return c;
}

CameraView::CameraView(const Camera& camera, int width, int height) : camera_(camera) {
  checkCamera(camera, "camera");
  forward_ = normalized(camera.target - camera.eye);
  right_ = normalized(cross(forward_, camera.up));
  up_ = cross(right_, forward_);
  focal_ = 0.5 * height / std::tan(radians(camera.fovY) / 2);
  cx_ = 0.5 * width;
  cy_ = 0.5 * height;
}

}  // namespace mixsph
