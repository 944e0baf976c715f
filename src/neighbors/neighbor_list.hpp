#pragma once
// Compact neighbour lists: for each query particle i, the indices of the target particles j
// with |x_i - x_j| < h, in increasing j, one contiguous run of a shared storage. Built once per
// step and read by every pass of the step. Storage is reused from step to step, so a step
// allocates nothing once the particle count has settled. kPadding valid indices follow every
// list, so that the vectorised neighbour loops (neighbor_lanes.hpp) may read a full group past
// any list's end.

#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

class NeighborList {
 public:
  static constexpr int kPadding = 8;

  // Neighbours of the query points among the targets. Targets must be sorted by cell of
  // `grid` with `targetCellStart` their cell ranges. With `excludeSelf`, query i and target
  // i are the same particle and i is not its own neighbour. `cellsNearTargets`, if given,
  // flags per cell whether any target lies in its 27-cell neighbourhood (targetsNearCells());
  // queries in unflagged cells are skipped without a look at the targets.
  void build(const ExecutionPolicy& policy, const UniformGrid& grid, Real h, ConstVec3ArrayView query,
             ConstVec3ArrayView targets, std::span<const Index> targetCellStart, bool excludeSelf,
             std::span<const std::uint8_t> cellsNearTargets = {});

  // The same for query points that are themselves sorted by cell (queryCellStart their ranges),
  // the solver's case, faster: the candidates of a cell's 27-cell neighbourhood are gathered
  // once into one contiguous buffer, pruned to those within h of the cell's queries, and
  // scanned for every query of the cell, in one pass: each group of cells fills a region
  // sized from what the same cells held the last time, and only groups that outgrew theirs
  // are counted and filled again.
  void buildSorted(const ExecutionPolicy& policy, const UniformGrid& grid, Real h, ConstVec3ArrayView query,
                   std::span<const Index> queryCellStart, ConstVec3ArrayView targets,
                   std::span<const Index> targetCellStart, bool excludeSelf,
                   std::span<const std::uint8_t> cellsNearTargets = {});

  Index size() const { return Index(start_.size()); }
  // Particle i's neighbours are entries [first(i), first(i) + count(i)) of the storage, in
  // increasing index order. Lists of consecutive particles are mostly adjacent, with gaps
  // between groups of cells; at least kPadding valid indices follow every list.
  Index first(Index i) const { return start_[i]; }
  Index count(Index i) const { return end_[i] - start_[i]; }
  std::span<const Index> operator[](Index i) const {
    return {indices_.data() + start_[i], indices_.data() + end_[i]};
  }
  const Index* rawIndices() const { return indices_.data(); }
  // Particles [segments()[s], segments()[s + 1]) have adjacent lists, and at least kSlack
  // entries after the segment's last list belong to no list: per-pair data indexed by storage
  // position may be written up to kLanes - 1 entries past each list's end, by one thread that
  // goes through the whole segment in order (forEachParticleBySegment).
  std::span<const Index> segments() const { return segments_; }
  // The number of (i, j) pairs, and the storage entries in use, gaps included (per-pair
  // data kept alongside the lists is indexed by storage position).
  Index pairCount() const {  // O(n): for reports and tests
    Index pairs = 0;
    for (Index i = 0; i < size(); ++i) pairs += count(i);
    return pairs;
  }
  Index storageUsed() const { return used_; }
  std::size_t allocatedBytes() const {
    return (start_.capacity() + end_.capacity() + segments_.capacity() + indices_.capacity() + groupUsed_.capacity() +
            groupQueries_.capacity() + groupRegion_.capacity() + redoBegin_.capacity()) *
           sizeof(Index);
  }

 private:
  // The vectorised scan stores whole registers of 16 indices, running up to 15 entries past a
  // list's end; every region keeps that much room after its last list.
  static constexpr int kSlack = 16;
  // Room for `entries`, with the current contents kept or not.
  void reserve(std::size_t entries, bool keep);

  std::vector<Index> start_, end_, segments_;
  std::vector<Index> indices_ = std::vector<Index>(kSlack, 0);
  Index used_ = 0;
  // buildSorted's groups of cells: entries and queries of each the last time, this time's
  // regions, and those of the groups filled again.
  std::vector<Index> groupUsed_, groupQueries_, groupRegion_, redoBegin_;
};

// Per cell of `grid`: 1 if a target lies in the cell or one of its 26 neighbours.
std::vector<std::uint8_t> targetsNearCells(const UniformGrid& grid, std::span<const Index> targetCellStart);

// Appends to `out` the j in [begin, end) with |x - target_j|^2 < h2 and j != skip, in
// increasing order; returns how many. Writes up to 16 entries (and up to end - begin) past
// the last one kept: `out` must have room for max(end - begin, 16) more.
// (Exposed for the test that checks the vectorised and the portable versions agree.)
Index appendWithin(ConstVec3ArrayView targets, Index begin, Index end, const Vec3& x, Real h2, Index skip, Index* out);
Index appendWithinPortable(ConstVec3ArrayView targets, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                           Index* out);

// A cell neighbourhood's candidates gathered into contiguous columns, with their indices.
struct CandidateBuffer {
  static constexpr Index kCapacity = 1024;
  alignas(64) Real x[kCapacity + 16];
  alignas(64) Real y[kCapacity + 16];
  alignas(64) Real z[kCapacity + 16];
  alignas(64) Index index[kCapacity + 16];
  Index count = 0;
};
// Counts and appends the buffered candidates within h (excluding `skip`); append writes up to
// 16 entries past the last one kept.
Index countWithin(const CandidateBuffer& c, const Vec3& x, Real h2, Index skip);
Index appendWithin(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2, Index skip, Index* out);
Index appendWithinPortable(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                           Index* out);

}  // namespace mixsph
