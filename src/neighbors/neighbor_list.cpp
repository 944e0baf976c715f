#include "neighbors/neighbor_list.hpp"

#include <array>

namespace mixsph {

namespace {

// Counts the targets within h of xi in the rows around xi's cell (i itself included when
// it is among the targets).
Index countWithin(const UniformGrid& grid, Real h2, const Vec3& xi, const Vec3* xt, const Index* cellStart) {
  Index count = 0;
  grid.forEachNeighborRow(xi, [&](Index c0, Index c1) {
    const Index b = cellStart[c0], e = cellStart[c1 + 1];
    for (Index j = b; j < e; ++j) {
      const Vec3 d = xi - xt[j];
      count += squaredNorm(d) < h2 ? 1 : 0;
    }
  });
  return count;
}

}  // namespace

void NeighborList::build(const ExecutionPolicy& policy, const UniformGrid& grid, Real h,
                         std::span<const Vec3> query, std::span<const Vec3> targets,
                         std::span<const Index> targetCellStart, bool excludeSelf) {
  const Index n = Index(query.size());
  const Real h2 = h * h;
  const Vec3* xt = targets.data();
  const Index* cs = targetCellStart.data();
  offsets_.resize(std::size_t(n) + 1);
  offsets_[0] = 0;
  const Index self = excludeSelf ? 1 : 0;
  forEachParticle(policy, n, [&](Index i) { offsets_[i + 1] = countWithin(grid, h2, query[i], xt, cs) - self; });
  for (Index i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  if (indices_.size() < offsets_[n]) indices_.resize(std::size_t(offsets_[n]) + offsets_[n] / 8);

  forEachParticle(policy, n, [&](Index i) {
    const Vec3 xi = query[i];
    Index* out = indices_.data() + offsets_[i];
    Index found = 0;
    // Branch-free append into a local buffer: write every candidate, advance on a hit.
    constexpr Index kChunk = 256;
    std::array<Index, kChunk + 1> buf;
    grid.forEachNeighborRow(xi, [&](Index c0, Index c1) {
      const Index b = cs[c0], e = cs[c1 + 1];
      for (Index j0 = b; j0 < e; j0 += kChunk) {
        const Index j1 = std::min(e, j0 + kChunk);
        Index m = 0;
        for (Index j = j0; j < j1; ++j) {
          buf[m] = j;
          const bool hit = squaredNorm(xi - xt[j]) < h2 && (!excludeSelf || j != i);
          m += hit ? 1 : 0;
        }
        for (Index t = 0; t < m; ++t) out[found + t] = buf[t];
        found += m;
      }
    });
  });
}

}  // namespace mixsph
