#include "boundaries/wall_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mixsph {

Mat3d rotationFromVector(const Vec3d& rotation) {
  const double angle = norm(rotation);
  Mat3d R;
  if (angle == 0) return R;
  const Vec3d k = rotation / angle;
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  R.row[0] = {c + t * k.x * k.x, t * k.x * k.y - s * k.z, t * k.x * k.z + s * k.y};
  R.row[1] = {t * k.y * k.x + s * k.z, c + t * k.y * k.y, t * k.y * k.z - s * k.x};
  R.row[2] = {t * k.z * k.x - s * k.y, t * k.z * k.y + s * k.x, c + t * k.z * k.z};
  return R;
}

RigidMotion RigidMotion::keyframed(std::vector<MotionKeyframe> keys, bool smooth, const Vec3d& pivot) {
  RigidMotion m;
  m.kind_ = smooth ? Kind::Smooth : Kind::Linear;
  m.keys_ = std::move(keys);
  m.pivot_ = pivot;
  return m;
}

RigidMotion RigidMotion::periodic(const Vec3d& amplitude, double frequency, const Vec3d& axis, double angularSpeed,
                                  const Vec3d& pivot) {
  RigidMotion m;
  m.kind_ = Kind::Periodic;
  m.amplitude_ = amplitude;
  m.frequency_ = frequency;
  m.axis_ = axis;
  m.angularSpeed_ = angularSpeed;
  m.pivot_ = pivot;
  return m;
}

namespace {

// Catmull-Rom tangent of a keyframed quantity at key i (zero at the ends: the wall starts and
// stops at rest).
template <class Get>
Vec3d tangent(const std::vector<MotionKeyframe>& keys, std::size_t i, Get get) {
  if (i == 0 || i + 1 == keys.size()) return {};
  return (get(keys[i + 1]) - get(keys[i - 1])) / (keys[i + 1].time - keys[i - 1].time);
}

}  // namespace

void RigidMotion::pose(double t, Mat3d& R, Vec3d& c) const {
  switch (kind_) {
    case Kind::Still:
      R = Mat3d{};
      c = {};
      return;
    case Kind::Periodic:
      c = amplitude_ * std::sin(2 * std::numbers::pi * frequency_ * t);
      R = rotationFromVector(axis_ * (angularSpeed_ * t));
      return;
    case Kind::Linear:
    case Kind::Smooth:
      break;
  }
  const std::vector<MotionKeyframe>& k = keys_;
  Vec3d rot;
  if (t <= k.front().time || k.size() == 1) {
    c = k.front().translation;
    rot = k.front().rotation;
  } else if (t >= k.back().time) {
    c = k.back().translation;
    rot = k.back().rotation;
  } else {
    const auto next = std::upper_bound(k.begin(), k.end(), t, [](double v, const MotionKeyframe& f) { return v < f.time; });
    const std::size_t i = std::size_t(next - k.begin()) - 1;
    const double span = k[i + 1].time - k[i].time, u = (t - k[i].time) / span;
    auto blend = [&](auto get) {
      if (kind_ == Kind::Linear) return get(k[i]) * (1 - u) + get(k[i + 1]) * u;
      const double u2 = u * u, u3 = u2 * u;
      return get(k[i]) * (2 * u3 - 3 * u2 + 1) + tangent(k, i, get) * (span * (u3 - 2 * u2 + u)) +
             get(k[i + 1]) * (-2 * u3 + 3 * u2) + tangent(k, i + 1, get) * (span * (u3 - u2));
    };
    c = blend([](const MotionKeyframe& f) { return f.translation; });
    rot = blend([](const MotionKeyframe& f) { return f.rotation; });
  }
  R = rotationFromVector(rot);
}

RigidState RigidMotion::state(double t) const {
  RigidState s;
  s.pivot = pivot_;
  pose(t, s.R, s.c);
  if (kind_ == Kind::Still) {
    s.dR.row[0] = s.dR.row[1] = s.dR.row[2] = s.ddR.row[0] = s.ddR.row[1] = s.ddR.row[2] = Vec3d{};
    return s;
  }
  constexpr double d = 1e-6;
  Mat3d Rm, Rp;
  Vec3d cm, cp;
  pose(t - d, Rm, cm);
  pose(t + d, Rp, cp);
  s.dc = (cp - cm) / (2 * d);
  for (int r = 0; r < 3; ++r) s.dR.row[r] = (Rp.row[r] - Rm.row[r]) / (2 * d);
  if (kind_ == Kind::Linear) {
    for (Vec3d& r : s.ddR.row) r = {};
    return s;
  }
  // Second differences over a wider step, so that round-off (1e-16 / d^2) stays small.
  constexpr double D = 1e-4;
  pose(t - D, Rm, cm);
  pose(t + D, Rp, cp);
  s.ddc = (cp - s.c * 2.0 + cm) / (D * D);
  for (int r = 0; r < 3; ++r) s.ddR.row[r] = (Rp.row[r] - s.R.row[r] * 2.0 + Rm.row[r]) / (D * D);
  return s;
}

}  // namespace mixsph
