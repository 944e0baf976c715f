#pragma once
// Point-triangle queries the mesh's inside test and distance are made of.

#include <cmath>

#include "core/vec3.hpp"

namespace mixsph {

// Which part of a triangle a nearest point lies on: a corner, an edge (from corner k to k + 1),
// or the face between.
enum class TriangleFeature { CornerA, CornerB, CornerC, EdgeAB, EdgeBC, EdgeCA, Face };

struct TrianglePoint {
  Vec3d point;
  TriangleFeature feature;
};

// The point of triangle (a, b, c) nearest to p (Ericson, Real-Time Collision Detection, 5.1.5):
// by the Voronoi region of the triangle's corners, edges and face that p lies in.
inline TrianglePoint nearestOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  using F = TriangleFeature;
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, F::CornerA};
  const Vec3d bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, F::CornerB};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + ab * (d1 / (d1 - d3)), F::EdgeAB};
  const Vec3d cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, F::CornerC};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + ac * (d2 / (d2 - d6)), F::EdgeCA};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), F::EdgeBC};
  const double denom = 1 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), F::Face};
}

inline Vec3d closestPointOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  return nearestOnTriangle(p, a, b, c).point;
}

// The signed solid angle triangle (a, b, c) subtends at p, positive where p lies behind it (on
// the side its right-handed normal points away from), in [-2 pi, 2 pi] (Van Oosterom and
// Strackee 1983). Over a closed, outward-oriented mesh the angles sum to 4 pi inside and 0
// outside.
inline double solidAngle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d A = a - p, B = b - p, C = c - p;
  const double la = norm(A), lb = norm(B), lc = norm(C);
  const double det = dot(A, cross(B, C));
  const double div = la * lb * lc + dot(A, B) * lc + dot(B, C) * la + dot(C, A) * lb;
  return 2 * std::atan2(det, div);
}

}  // namespace mixsph
