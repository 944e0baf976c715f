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

struct PackedNormal {
  std::int16_t u = 0, v = 0;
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
  return {std::int16_t(std::lround(x * kScale)), std::int16_t(std::lround(y * kScale))};
}

// Without a branch, for the walls' force loop.
inline Vec3 unpackNormal(PackedNormal p) {
  constexpr Real kInv = Real(1) / Real(32767);
  Real x = Real(p.u) * kInv, y = Real(p.v) * kInv;
  const Real z = Real(1) - std::abs(x) - std::abs(y);
  const Real fold = std::max(-z, Real(0));
  x -= std::copysign(fold, x);
  y -= std::copysign(fold, y);
  const Real inv = Real(1) / std::sqrt(x * x + y * y + z * z);
  return {x * inv, y * inv, z * inv};
}

}  // namespace mixsph
