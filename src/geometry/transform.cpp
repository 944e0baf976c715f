#include "geometry/transform.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace mixsph {

Transform Transform::scaling(const Vec3d& factors) {
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(factors[d]) || factors[d] == 0)
      throw InputError("", "scale factors must be finite and non-zero");
  Transform t;
  t.A_ = Mat3d::diagonal(factors);
  t.inverseTransposeA_ = Mat3d::diagonal({1 / factors.x, 1 / factors.y, 1 / factors.z});
  return t;
}

Transform Transform::rotation(const Vec3d& axis, double degrees) {
  const double length = norm(axis);
  if (!(length > 0) || !std::isfinite(length) || !std::isfinite(degrees))
    throw InputError("", "a rotation needs a finite, non-zero axis and a finite angle");
  const Vec3d k = axis / length;
  const double angle = degrees * std::numbers::pi / 180, c = std::cos(angle), s = std::sin(angle);
  // Rodrigues: R = c I + s [k]x + (1 - c) k k^T.
  Transform t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double r = (i == j ? c : 0) + (1 - c) * k[i] * k[j];
      const int e = (3 + j - i) % 3;  // [k]x has +k_m at (i, i+1) and -k_m at (i+1, i), m the third index
      if (e == 1) r -= s * k[3 - i - j];
      if (e == 2) r += s * k[3 - i - j];
      t.A_.row[i][j] = r;
    }
  t.inverseTransposeA_ = t.A_;  // orthogonal
  return t;
}

Transform Transform::translation(const Vec3d& offset) {
  if (!isFinite(offset)) throw InputError("", "a translation must be finite");
  Transform t;
  t.t_ = offset;
  return t;
}

Transform Transform::fromParts(const Vec3d& scale, const Vec3d& axis, double degrees, const Vec3d& offset) {
  return scaling(scale).then(rotation(axis, degrees)).then(translation(offset));
}

Vec3d Transform::applyToNormal(const Vec3d& n) const {
  const Vec3d m = inverseTransposeA_ * n;
  return m / norm(m);
}

Transform Transform::inverse() const {
  Transform inv;
  inv.A_ = A_.inverse();
  inv.inverseTransposeA_ = A_.transposed();
  inv.t_ = -(inv.A_ * t_);
  return inv;
}

Transform Transform::then(const Transform& next) const {
  Transform c;
  c.A_ = next.A_ * A_;
  c.inverseTransposeA_ = next.inverseTransposeA_ * inverseTransposeA_;
  c.t_ = next.A_ * t_ + next.t_;
  return c;
}

double Transform::volumeScale() const {
  return std::abs(A_.determinant());
}

double Transform::uniformScale() const {
  return std::cbrt(volumeScale());
}

bool Transform::isSimilarity() const {
  // A^T A = c^2 I for a rotation or mirror times c.
  const double c2 = uniformScale() * uniformScale();
  const Mat3d AtA = A_.transposed() * A_;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::abs(AtA.row[i][j] - (i == j ? c2 : 0)) > 1e-12 * c2) return false;
  return true;
}

}  // namespace mixsph
