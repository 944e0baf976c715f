#pragma once
// Compact (CSR) neighbour lists: for each query particle i, the indices of the target
// particles j with |x_i - x_j| < h, in increasing j. Built once per step and read by every
// pass of the step. Storage is reused from step to step, so a step allocates nothing once
// the particle count has settled.

#include <span>
#include <vector>

#include "core/parallel.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

class NeighborList {
 public:
  // Neighbours of the query points among the targets. Targets must be sorted by cell of
  // `grid` with `targetCellStart` their cell ranges. With `excludeSelf`, query i and target
  // i are the same particle and i is not its own neighbour.
  void build(const ExecutionPolicy& policy, const UniformGrid& grid, Real h, std::span<const Vec3> query,
             std::span<const Vec3> targets, std::span<const Index> targetCellStart, bool excludeSelf);

  Index size() const { return Index(offsets_.size()) - 1; }
  std::span<const Index> operator[](Index i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  std::span<const Index> offsets() const { return offsets_; }
  std::span<const Index> indices() const { return {indices_.data(), offsets_.back()}; }
  Index pairCount() const { return offsets_.back(); }
  std::size_t allocatedBytes() const { return (offsets_.capacity() + indices_.capacity()) * sizeof(Index); }

 private:
  std::vector<Index> offsets_{0};
  std::vector<Index> indices_;
};

}  // namespace mixsph
