#include "neighbors/cell_sort.hpp"

#include <algorithm>

namespace mixsph {

void CellSort::sort(const ExecutionPolicy& policy, const UniformGrid& grid, const Box& domain, ConstVec3ArrayView x,
                    std::span<const Box> drop, std::span<Index> keys, std::span<Index> orderStorage) {
  const Index n = x.size();
  const Index cells = grid.cellCount();
  const Index outside = cells;  // one extra bucket after the last cell
  if (keys.size() < std::size_t(n)) {
    key_.resize(n);
    keys = key_;
  }
  Index* key = keys.data();
  Index* order = nullptr;
  if (orderStorage.size() >= std::size_t(n)) {
    callerOrder_ = orderStorage.first(n);
    order = orderStorage.data();
  } else {
    callerOrder_ = {};
    ownOrder_.resize(n);
    order = ownOrder_.data();
  }
  sorted_ = n;
  if (drop.empty()) {
    forEachParticle(policy, n, [&](Index i) { key[i] = domain.contains(x[i]) ? grid.cellIndex(x[i]) : outside; });
  } else {
    forEachParticle(policy, n, [&](Index i) {
      bool keep = domain.contains(x[i]);
      for (const Box& b : drop) keep = keep && !b.contains(x[i]);
      key[i] = keep ? grid.cellIndex(x[i]) : outside;
    });
  }

  // Histogram, exclusive prefix sum and stable scatter. These are serial: they are a few
  // memory sweeps of n and cells, a small share of a step (docs/performance.md).
  cellStart_.assign(std::size_t(cells) + 2, 0);
  for (Index i = 0; i < n; ++i) ++cellStart_[key[i] + 1];
  for (Index c = 0; c <= cells; ++c) cellStart_[c + 1] += cellStart_[c];
  kept_ = cellStart_[outside];
  // Scatter using cellStart_ as running cursors, then restore it.
  for (Index i = 0; i < n; ++i) order[cellStart_[key[i]]++] = i;
  for (Index c = cells + 1; c > 0; --c) cellStart_[c] = cellStart_[c - 1];
  cellStart_[0] = 0;
  cellStart_.resize(std::size_t(cells) + 1);
}

}  // namespace mixsph
