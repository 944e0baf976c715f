#include "mixture/fluid_sources.hpp"

#include <cmath>
#include <numbers>

namespace mixsph {

Emitter::Emitter(const EmitterParams& params, double spacing) : p_(params) {
  // Two unit axes across the direction: `up` made perpendicular (or any perpendicular, if up is
  // along the direction), and their cross product.
  const Vec3d d = p_.direction;
  Vec3d e2 = p_.up - d * dot(p_.up, d);
  if (norm(e2) < 1e-9) e2 = std::abs(d.x) < 0.9 ? cross(d, Vec3d(1, 0, 0)) : cross(d, Vec3d(0, 1, 0));
  e2 = e2 / norm(e2);
  const Vec3d e1 = cross(e2, d);
  const double halfA = p_.disc ? p_.radius : 0.5 * p_.width, halfB = p_.disc ? p_.radius : 0.5 * p_.height;
  area_ = p_.disc ? std::numbers::pi * p_.radius * p_.radius : p_.width * p_.height;
  // The lattice of spacing s, centred on the opening (points at +-(i + 1/2) s or i s, whichever
  // fits the opening's extent), inside the disc or the rectangle.
  auto offsets = [&](double half) {
    std::vector<double> o;
    const int n = int(std::floor(2 * half / spacing + 1e-9));  // points that fit across
    for (int i = 0; i < n; ++i) o.push_back((i - 0.5 * (n - 1)) * spacing);
    return o;
  };
  for (double a : offsets(halfA))
    for (double b : offsets(halfB)) {
      if (p_.disc && a * a + b * b > p_.radius * p_.radius) continue;
      layer_.push_back(e1 * a + e2 * b);
    }
  const double layerVolume = double(layer_.size()) * spacing * spacing * spacing;
  interval_ = p_.speed > 0 && area_ > 0 ? layerVolume / (area_ * p_.speed) : 0;
  next_ = p_.start;
}

void Emitter::due(double t, std::vector<Vec3>& points) {
  if (layer_.empty() || interval_ <= 0) return;
  // A layer is due at next_ if that is before the end; t is the time the step starts at.
  while (next_ <= t + 1e-12 && next_ < p_.end) {
    const Vec3d ahead = p_.center + p_.direction * (p_.speed * (t - next_));
    for (const Vec3d& o : layer_) points.push_back(Vec3(ahead + o));
    next_ += interval_;
  }
}

}  // namespace mixsph
