#pragma once
// Where a control acts: the union of shapes (geometry/shape.hpp), or all of space.

#include <memory>
#include <vector>

#include "core/vec3.hpp"
#include "geometry/aabb.hpp"
#include "geometry/shape.hpp"

namespace mixsph {

class Region {
 public:
  Region() = default;  // everywhere
  explicit Region(std::vector<std::unique_ptr<Shape>> shapes);

  bool everywhere() const { return shapes_.empty(); }
  bool contains(const Vec3d& x) const {
    if (shapes_.empty()) return true;
    if (!bounds_.contains(x)) return false;
    for (const auto& s : shapes_)
      if (s->contains(x)) return true;
    return false;
  }
  // A box holding the region (empty for everywhere).
  const Aabb& bounds() const { return bounds_; }
  const std::vector<std::unique_ptr<Shape>>& shapes() const { return shapes_; }

 private:
  std::vector<std::unique_ptr<Shape>> shapes_;
  Aabb bounds_;
};

}  // namespace mixsph
