#pragma once
// A unit vector in 4 bytes instead of 12: the octahedral mapping (Meyer et al. 2010; Cigolle et
// al. 2014, "A survey of efficient representations for independent unit vectors"), two signed
// 16-bit coordinates. The vector is projected onto the octahedron |x| + |y| + |z| = 1, whose
// lower half is folded over the upper one; decoding unfolds and normalises again. The axes (a
// tank's face normals) come back exactly, any other direction within 1e-4 rad (6.4e-5 at worst
// over a million random ones; tests/test_geometry.cpp). The walls keep their samples' normals
// so: 8 bytes less per sample, and transport.json has 1.9 samples per fluid particle.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/vec3.hpp"

namespace mixsph {

// The two coordinates u (the low 16 bits) and v, as one 32-bit word: the force loop reads it
// with one load per lane and splits it with shifts, which vectorise (read as two 16-bit values
// their loads and conversions left that loop scalar: WCSPH's forces took 5.2 to 5.3 ms a step in
// transport.json's splash against 4.4 with 12-byte normals; now 4.47 to 4.48).
struct PackedNormal {
  std::uint32_t bits = 0;
};

inline PackedNormal packNormal(const Vec3& n) {
  constexpr double kScale = 32767;
  const double l1 = std::abs(double(n.x)) + std::abs(double(n.y)) + std::abs(double(n.z));
  if (!(l1 > 0)) return {};  // no direction: decodes to +z, a wall sample's normal is never zero
  double x = n.x / l1, y = n.y / l1;
  if (n.z < 0) {
    const double fx = (1 - std::abs(y)) * (x >= 0 ? 1 : -1), fy = (1 - std::abs(x)) * (y >= 0 ? 1 : -1);
    x = fx;
    y = fy;
  }
  const auto u = std::uint16_t(std::int16_t(std::lround(x * kScale)));
  const auto v = std::uint16_t(std::int16_t(std::lround(y * kScale)));
  return {std::uint32_t(u) | std::uint32_t(v) << 16};
}

// The direction on the octahedron, |m| n with |m| between 1 / sqrt(3) and 1, without a branch:
// for a loop that divides by |m|^2 where it divides anyway (the walls' free-slip force, which
// is quadratic in the normal).
inline Vec3 unpackDirection(PackedNormal p) {
  constexpr Real kInv = Real(1) / Real(32767);
  const std::int32_t u = std::int32_t(p.bits << 16) >> 16, v = std::int32_t(p.bits) >> 16;
  Real x = Real(u) * kInv, y = Real(v) * kInv;
  const Real z = Real(1) - std::abs(x) - std::abs(y);
  const Real fold = std::max(-z, Real(0));
  x -= std::copysign(fold, x);
  y -= std::copysign(fold, y);
  return {x, y, z};
}

inline Vec3 unpackNormal(PackedNormal p) {
  const Vec3 m = unpackDirection(p);
  return m * (Real(1) / std::sqrt(squaredNorm(m)));
}

}  // namespace mixsph
