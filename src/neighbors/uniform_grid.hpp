#pragma once
// A uniform grid of cubic cells over a box; cells are numbered x fastest, so the three cells
// (cx-1..cx+1, cy, cz) of a row are consecutive and, once particles are sorted by cell, so are
// their particles: a neighbourhood is nine contiguous ranges.

#include <algorithm>
#include <array>
#include <cmath>

#include "core/vec3.hpp"

namespace mixsph {

class UniformGrid {
 public:
  UniformGrid() = default;
  // Cells of edge `cellSize` (>= the search radius) covering [lo, hi].
  UniformGrid(const Vec3d& lo, const Vec3d& hi, double cellSize) : origin_(lo), cellSize_(Real(cellSize)) {
    invCell_ = Real(1.0 / cellSize);
    for (int d = 0; d < 3; ++d) dims_[d] = std::max(1, int(std::ceil((hi[d] - lo[d]) / cellSize)));
  }

  const std::array<int, 3>& dims() const { return dims_; }
  Index cellCount() const { return Index(dims_[0]) * Index(dims_[1]) * Index(dims_[2]); }
  Real cellSize() const { return cellSize_; }
  const Vec3& origin() const { return origin_; }

  // Cell coordinates of x, clamped into the grid.
  std::array<int, 3> cellCoords(const Vec3& x) const {
    std::array<int, 3> c;
    for (int d = 0; d < 3; ++d) {
      const int v = int(std::floor((x[d] - origin_[d]) * invCell_));
      c[d] = std::clamp(v, 0, dims_[d] - 1);
    }
    return c;
  }
  Index cellIndex(int cx, int cy, int cz) const {
    return (Index(cz) * Index(dims_[1]) + Index(cy)) * Index(dims_[0]) + Index(cx);
  }
  Index cellIndex(const Vec3& x) const {
    const auto c = cellCoords(x);
    return cellIndex(c[0], c[1], c[2]);
  }

  // Calls visit(c0, c1) for the (up to) nine rows of cells [c0, c1] around x's cell.
  template <class Visit>
  void forEachNeighborRow(const Vec3& x, Visit&& visit) const {
    const auto c = cellCoords(x);
    const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, dims_[0] - 1);
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, dims_[2] - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
        visit(cellIndex(x0, y, z), cellIndex(x1, y, z));
  }

 private:
  Vec3 origin_{};
  Real cellSize_ = 1, invCell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
};

}  // namespace mixsph
