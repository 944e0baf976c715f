#pragma once
// Counting sort of particles by grid cell: O(n + cells), stable, so the order (and every
// result computed from it) does not depend on the thread count. Particles outside the
// simulation domain are sorted last and left out of the order, which removes them.

#include <span>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

struct Box {
  Vec3d lo, hi;
  bool contains(const Vec3& x) const {
    for (int d = 0; d < 3; ++d)
      if (!(double(x[d]) >= lo[d] && double(x[d]) <= hi[d])) return false;  // NaN is outside
    return true;
  }
};

class CellSort {
 public:
  // Particles outside `domain` or inside one of the `drop` boxes (sinks) are removed. The cells
  // of the particles go into `keys` when it holds them all (storage the caller has free until
  // the sort is done), into a buffer of the sort's own otherwise; the order likewise into
  // `orderStorage` (storage the caller has free until it last reads order() and removed()).
  void sort(const ExecutionPolicy& policy, const UniformGrid& grid, const Box& domain, ConstVec3ArrayView x,
            std::span<const Box> drop = {}, std::span<Index> keys = {}, std::span<Index> orderStorage = {});

  // New particle i is old particle order()[i]; only particles inside the domain.
  std::span<const Index> order() const { return all().first(kept_); }
  Index removedCount() const { return sorted_ - kept_; }
  // The old indices of the removed particles, in increasing order.
  std::span<const Index> removed() const { return all().subspan(kept_); }
  // Particles of cell c are [cellStart()[c], cellStart()[c+1]) in the new order.
  std::span<const Index> cellStart() const { return cellStart_; }
  // The cells of the last sort, taken back from a checkpoint: what the next step reads of the
  // last sort before it sorts again (an emitter's clearance test, the lists of held particles).
  void restoreCellStart(std::vector<Index> cellStart) { cellStart_ = std::move(cellStart); }
  std::size_t allocatedBytes() const {
    return (key_.capacity() + ownOrder_.capacity() + cellStart_.capacity()) * sizeof(Index);
  }

 private:
  std::span<const Index> all() const {
    return (callerOrder_.empty() ? std::span<const Index>(ownOrder_) : callerOrder_).first(sorted_);
  }
  std::vector<Index> key_, ownOrder_, cellStart_;
  std::span<const Index> callerOrder_;  // the order in the caller's storage, or empty: in ownOrder_
  Index sorted_ = 0, kept_ = 0;
};

}  // namespace mixsph
