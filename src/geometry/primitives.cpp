#include "geometry/primitives.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace mixsph {

namespace {

// A unit vector normal to the unit vector a.
Vec3d anyNormalTo(const Vec3d& a) {
  const Vec3d helper = std::abs(a.x) < 0.9 ? Vec3d(1, 0, 0) : Vec3d(0, 1, 0);
  const Vec3d n = cross(a, helper);
  return n / norm(n);
}

double sign(double x) {
  return x < 0 ? -1 : 1;
}

void requirePositive(double value, const char* what) {
  if (!(value > 0) || !std::isfinite(value)) throw InputError("", std::string(what) + " must be positive and finite");
}

}  // namespace

BoxShape::BoxShape(const Vec3d& lo, const Vec3d& hi)
    : lo_(lo), hi_(hi), center_((lo + hi) * 0.5), half_((hi - lo) * 0.5) {
  for (int d = 0; d < 3; ++d)
    if (!(lo[d] < hi[d]) || !std::isfinite(lo[d]) || !std::isfinite(hi[d]))
      throw InputError("", "box: min must be below max on every axis, and both finite");
}

bool BoxShape::contains(const Vec3d& p) const {
  return Aabb{lo_, hi_}.contains(p);
}

double BoxShape::signedDistance(const Vec3d& p) const {
  return distanceAndGradient(p).distance;
}

DistanceAndGradient BoxShape::distanceAndGradient(const Vec3d& p) const {
  // q: how far p lies beyond each pair of faces.
  const Vec3d rel = p - center_;
  Vec3d q, outside;
  for (int d = 0; d < 3; ++d) {
    q[d] = std::abs(rel[d]) - half_[d];
    outside[d] = std::max(q[d], 0.0) * sign(rel[d]);
  }
  const double out = norm(outside);
  if (out > 0) return {out, outside / out};
  int nearest = 0;  // inside: the face nearest to p
  for (int d = 1; d < 3; ++d)
    if (q[d] > q[nearest]) nearest = d;
  Vec3d g;
  g[nearest] = sign(rel[nearest]);
  return {q[nearest], g};
}

double BoxShape::volume() const {
  const Vec3d e = hi_ - lo_;
  return e.x * e.y * e.z;
}

SphereShape::SphereShape(const Vec3d& center, double radius) : center_(center), radius_(radius) {
  requirePositive(radius, "sphere: the radius");
  if (!isFinite(center)) throw InputError("", "sphere: the centre must be finite");
}

bool SphereShape::contains(const Vec3d& p) const {
  return squaredNorm(p - center_) <= radius_ * radius_;
}

double SphereShape::signedDistance(const Vec3d& p) const {
  return norm(p - center_) - radius_;
}

DistanceAndGradient SphereShape::distanceAndGradient(const Vec3d& p) const {
  const Vec3d rel = p - center_;
  const double r = norm(rel);
  return {r - radius_, r > 0 ? rel / r : Vec3d(0, 0, 1)};
}

Aabb SphereShape::bounds() const {
  return Aabb{center_, center_}.expanded(radius_);
}

double SphereShape::volume() const {
  return 4.0 / 3.0 * std::numbers::pi * radius_ * radius_ * radius_;
}

CylinderShape::CylinderShape(const Vec3d& base, const Vec3d& axis, double radius, double height)
    : base_(base), axis_(axis / norm(axis)), radius_(radius), height_(height) {
  requirePositive(radius, "cylinder: the radius");
  requirePositive(height, "cylinder: the height");
  if (!(norm(axis) > 0) || !isFinite(axis_) || !isFinite(base))
    throw InputError("", "cylinder: the base must be finite and the axis finite and non-zero");
}

CylinderShape::Local CylinderShape::local(const Vec3d& p) const {
  const Vec3d rel = p - base_;
  const double along = dot(rel, axis_);
  const Vec3d radial = rel - axis_ * along;
  const double r = norm(radial);
  return {r, along - 0.5 * height_, r > 0 ? radial / r : anyNormalTo(axis_)};
}

bool CylinderShape::contains(const Vec3d& p) const {
  const Local l = local(p);
  return l.r <= radius_ && std::abs(l.z) <= 0.5 * height_;
}

double CylinderShape::signedDistance(const Vec3d& p) const {
  return distanceAndGradient(p).distance;
}

DistanceAndGradient CylinderShape::distanceAndGradient(const Vec3d& p) const {
  const Local l = local(p);
  // The 2-D distance in the (r, z) half-plane to the rectangle [0, R] x [-H/2, H/2].
  const double dr = l.r - radius_, dz = std::abs(l.z) - 0.5 * height_;
  const Vec3d along = axis_ * sign(l.z);
  if (dr > 0 || dz > 0) {
    const double a = std::max(dr, 0.0), b = std::max(dz, 0.0), out = std::hypot(a, b);
    return {out, (l.radial * a + along * b) / out};
  }
  return dr > dz ? DistanceAndGradient{dr, l.radial} : DistanceAndGradient{dz, along};
}

Aabb CylinderShape::bounds() const {
  // Each end is a disc: its extent along axis d is R sqrt(1 - a_d^2).
  Aabb b;
  const Vec3d top = base_ + axis_ * height_;
  Vec3d reach;
  for (int d = 0; d < 3; ++d) reach[d] = radius_ * std::sqrt(std::max(0.0, 1 - axis_[d] * axis_[d]));
  for (const Vec3d& c : {base_, top}) {
    b.grow(c - reach);
    b.grow(c + reach);
  }
  return b;
}

double CylinderShape::volume() const {
  return std::numbers::pi * radius_ * radius_ * height_;
}

}  // namespace mixsph
