#pragma once
// Compact neighbour lists: for each query particle i, the indices of the target particles j
// with |x_i - x_j| < h, in increasing j, one contiguous run of a shared storage. Built once per
// step and read by every pass of the step. Storage is reused from step to step, so a step
// allocates nothing once the particle count has settled.
//
// Entries are 16 bits: j - base(i), with base(i) the first target of the cell neighbourhood
// that i's neighbours were drawn from. Targets are sorted by cell, cells numbered x fastest,
// so a neighbourhood spans about two layers of cells of the targets: 16 bits hold it unless a
// layer has some 30,000 particles. A list whose neighbourhood spans more is wide (wide(i)):
// each of its entries is then the whole j, in two entries. Narrow lists take half the memory
// of 32-bit ones, and every neighbour loop reads half the bytes. At least 2 kPadding entries
// of the storage follow every list, so that the vectorised neighbour loops
// (neighbor_lanes.hpp) may load a whole group past any list's end.

#include <cstdint>
#include <cstring>
#include <iterator>
#include <span>
#include <vector>

#include "core/parallel.hpp"
#include "core/vec3_array.hpp"
#include "neighbors/uniform_grid.hpp"

namespace mixsph {

// Particle i's neighbours, decoded: for loops that are not hot (those use neighbor_lanes.hpp).
class NeighborRange {
 public:
  using Entry = std::uint16_t;
  // The neighbour stored at e: base + the entry, or (wide) the whole index in two entries.
  static Index decode(const Entry* e, Index base, bool wide) {
    if (!wide) return base + Index(*e);
    Index j;
    std::memcpy(&j, e, sizeof j);
    return j;
  }
  class iterator {
   public:
    using value_type = Index;
    using difference_type = std::ptrdiff_t;
    using iterator_concept = std::forward_iterator_tag;
    iterator() = default;
    iterator(const Entry* p, Index base, int stride) : p_(p), base_(base), stride_(stride) {}
    Index operator*() const { return decode(p_, base_, stride_ == 2); }
    iterator& operator++() {
      p_ += stride_;
      return *this;
    }
    iterator operator++(int) {
      iterator before = *this;
      ++*this;
      return before;
    }
    bool operator==(const iterator& o) const { return p_ == o.p_; }

   private:
    const Entry* p_ = nullptr;
    Index base_ = 0;
    int stride_ = 1;
  };

  NeighborRange(const Entry* begin, Index count, Index base, bool wide)
      : begin_(begin), count_(count), base_(base), stride_(wide ? 2 : 1) {}
  iterator begin() const { return {begin_, base_, stride_}; }
  iterator end() const { return {begin_ + std::size_t(count_) * std::size_t(stride_), base_, stride_}; }
  Index size() const { return count_; }
  bool empty() const { return count_ == 0; }

 private:
  const Entry* begin_;
  Index count_, base_;
  int stride_;
};

class NeighborList {
 public:
  using Entry = NeighborRange::Entry;
  static constexpr int kPadding = 8;
  // A narrow list's neighbours lie in [base, base + kNarrowSpan). A list's base word is its
  // base, with kWideBit set if the list is wide.
  static constexpr Index kNarrowSpan = Index(1) << 16;
  static constexpr Index kWideBit = Index(1) << 31;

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
  // Particle i's neighbours take count(i) entries of the storage from first(i) on (twice as
  // many if wide(i)), in increasing index order. Lists of consecutive particles are mostly
  // adjacent, with gaps between groups of cells.
  Index first(Index i) const { return start_[i]; }
  Index count(Index i) const { return count_[i]; }
  Index base(Index i) const { return base_[i] & ~kWideBit; }  // a valid target index
  bool wide(Index i) const { return (base_[i] & kWideBit) != 0; }
  NeighborRange operator[](Index i) const { return {entries_.data() + start_[i], count_[i], base(i), wide(i)}; }
  const Entry* rawEntries() const { return entries_.data(); }
  // Particles [segments()[s], segments()[s + 1]) have adjacent lists, and at least kSlack
  // entries after the segment's last list belong to no list: per-pair data indexed by storage
  // position may be written up to kLanes - 1 entries past each list's end, by one thread that
  // goes through the whole segment in order (forEachParticleBySegment).
  std::span<const Index> segments() const { return segments_; }
  // The number of (i, j) pairs, of wide lists, and the storage entries in use, gaps included
  // (per-pair data kept alongside the lists is indexed by storage position).
  Index pairCount() const {  // O(n): for reports and tests
    Index pairs = 0;
    for (Index i = 0; i < size(); ++i) pairs += count(i);
    return pairs;
  }
  Index wideCount() const {  // O(n): for reports and tests
    Index lists = 0;
    for (Index i = 0; i < size(); ++i) lists += wide(i) ? 1 : 0;
    return lists;
  }
  Index storageUsed() const { return used_; }
  std::size_t allocatedBytes() const {
    return (start_.capacity() + count_.capacity() + base_.capacity() + segments_.capacity() + groupUsed_.capacity() +
            groupQueries_.capacity() + groupRegion_.capacity() + redoBegin_.capacity()) *
               sizeof(Index) +
           entries_.capacity() * sizeof(Entry);
  }

 private:
  // The vectorised scan stores whole registers of 16 indices, running up to 16 indices (32
  // entries, wide) past a list's end; every region keeps that much room after its last list.
  static constexpr Index kSlack = 32;
  // Room for `entries`, with the current contents kept or not.
  void reserve(std::size_t entries, bool keep);

  std::vector<Index> start_, count_, base_, segments_;  // base_: base words
  std::vector<Entry> entries_ = std::vector<Entry>(kSlack, 0);
  Index used_ = 0;
  // buildSorted's groups of cells: entries and queries of each the last time, this time's
  // regions, and those of the groups filled again.
  std::vector<Index> groupUsed_, groupQueries_, groupRegion_, redoBegin_;
};

// Per cell of `grid`: 1 if a target lies in the cell or one of its 26 neighbours.
std::vector<std::uint8_t> targetsNearCells(const UniformGrid& grid, std::span<const Index> targetCellStart);

// Where a scan writes its hits: narrow entries j - base, or wide ones (j in two entries).
struct EntryOut {
  NeighborList::Entry* out;
  Index base;
  bool wide;
};

// Appends to `out` the j in [begin, end) with |x - target_j|^2 < h2 and j != skip, in
// increasing order; returns how many. Writes up to 16 indices (and up to end - begin) past
// the last one kept: `out` must have room for max(end - begin, 16) more.
// (Exposed for the test that checks the vectorised and the portable versions agree.)
Index appendWithin(ConstVec3ArrayView targets, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                   EntryOut out);
Index appendWithinPortable(ConstVec3ArrayView targets, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                           EntryOut out);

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
// 16 indices past the last one kept.
Index countWithin(const CandidateBuffer& c, const Vec3& x, Real h2, Index skip);
Index appendWithin(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2, Index skip, EntryOut out);
Index appendWithinPortable(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                           EntryOut out);

// The bounding box of the points [begin, end) of q (begin < end).
struct Bounds {
  Vec3 lo, hi;
};
Bounds boundsOf(ConstVec3ArrayView q, Index begin, Index end);

// Gathers into `buf` the targets t of the 27 cells around cell (cx, cy, cz) (cs: the targets'
// cell starts) that lie within h of the box `near` (only they can be within h of a point in
// it), in increasing index; false if the cells hold more than the buffer does. The 16 slots
// after the last are zero.
bool gatherCandidates(const UniformGrid& grid, int cx, int cy, int cz, ConstVec3ArrayView t, const Index* cs,
                      const Bounds& near, Real h2, CandidateBuffer& buf);

}  // namespace mixsph
