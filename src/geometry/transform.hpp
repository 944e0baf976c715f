#pragma once
// Placing a shape in a scene: an affine map x -> A x + t built from a scale, a rotation and a
// translation, applied to points, directions and surface normals, with its inverse.

#include "core/vec3.hpp"
#include "geometry/mat3.hpp"

namespace mixsph {

class Transform {
 public:
  Transform() = default;  // the identity

  // Scale factors per axis (finite, non-zero; a negative one mirrors).
  static Transform scaling(const Vec3d& factors);
  static Transform scaling(double factor) { return scaling(Vec3d(factor, factor, factor)); }
  // A right-handed rotation by `degrees` about `axis` (any length but zero) through the origin.
  static Transform rotation(const Vec3d& axis, double degrees);
  static Transform translation(const Vec3d& offset);
  // Scale first, then rotate, then translate: the order in which a scene lists them, and the one
  // that keeps a per-axis scale along the shape's own axes.
  static Transform fromParts(const Vec3d& scale, const Vec3d& axis, double degrees, const Vec3d& offset);

  Vec3d applyToPoint(const Vec3d& p) const { return A_ * p + t_; }
  Vec3d applyToVector(const Vec3d& v) const { return A_ * v; }
  // Normals map with the inverse transpose (they stay normal to the mapped surface); unit length.
  Vec3d applyToNormal(const Vec3d& n) const;

  Transform inverse() const;
  // This transform followed by `next`.
  Transform then(const Transform& next) const;

  const Mat3d& linear() const { return A_; }
  const Vec3d& offset() const { return t_; }
  // |det A|: how volumes scale.
  double volumeScale() const;
  // Whether A is a rotation (or mirror) times one factor: then distances scale by that factor,
  // uniformScale(), and shapes keep their form.
  bool isSimilarity() const;
  double uniformScale() const;
  bool flipsOrientation() const { return A_.determinant() < 0; }

 private:
  Mat3d A_, inverseTransposeA_;
  Vec3d t_;
};

}  // namespace mixsph
