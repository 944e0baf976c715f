#pragma once
// Points bucketed by cubic cells: the candidates for "which points lie within one cell size of
// x", for the samplers' neighbour queries (a few thousand to a few hundred thousand points,
// built once per pass; the solver's own grid in neighbors/ is made for other work).

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

class PointGrid {
 public:
  explicit PointGrid(double cell) : cell_(cell) {}

  void insert(const Vec3d& x, Index id) { buckets_[key(x, 0, 0, 0)].push_back(id); }
  // fn(id) for the points in the 27 cells around x' cell: every point within `cell` of x, and some
  // beyond.
  template <class Fn>
  void forNear(const Vec3d& x, Fn&& fn) const {
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int c = -1; c <= 1; ++c) {
          const auto it = buckets_.find(key(x, a, b, c));
          if (it != buckets_.end())
            for (Index id : it->second) fn(id);
        }
  }

 private:
  // 21 bits per axis: unique within 2 million cells along each axis.
  std::uint64_t key(const Vec3d& x, int a, int b, int c) const {
    auto axis = [&](double v, int offset) {
      return std::uint64_t(std::int64_t(std::floor(v / cell_)) + offset) & 0x1fffff;
    };
    return (axis(x.x, a) << 42) | (axis(x.y, b) << 21) | axis(x.z, c);
  }

  double cell_;
  std::unordered_map<std::uint64_t, std::vector<Index>> buckets_;
};

}  // namespace mixsph
