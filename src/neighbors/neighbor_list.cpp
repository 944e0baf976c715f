#include "neighbors/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include "core/storage.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace mixsph {

namespace {

// Counts the targets within h of xi in the rows around xi's cell (i itself included when it
// is among the targets). A plain reduction over contiguous columns: it vectorises.
Index countWithin(const UniformGrid& grid, Real h2, const Vec3& xi, ConstVec3ArrayView t, const Index* cellStart) {
  Index count = 0;
  grid.forEachNeighborRow(xi, [&](Index c0, Index c1) {
    const Index b = cellStart[c0], e = cellStart[c1 + 1];
    for (Index j = b; j < e; ++j) {
      const Real dx = xi.x - t.x[j], dy = xi.y - t.y[j], dz = xi.z - t.z[j];
      count += dx * dx + dy * dy + dz * dz < h2 ? 1 : 0;
    }
  });
  return count;
}

// The targets of the rows around x's cell lie in [first row's begin, last row's end): the
// rows are visited in increasing cell order.
std::pair<Index, Index> rowSpan(const UniformGrid& grid, const Vec3& x, const Index* cellStart) {
  Index begin = 0, end = 0;
  bool firstRow = true;
  grid.forEachNeighborRow(x, [&](Index c0, Index c1) {
    if (firstRow) begin = cellStart[c0];
    firstRow = false;
    end = cellStart[c1 + 1];
  });
  return {begin, end};
}

using Entry = NeighborList::Entry;

// The scan's output after `hits` more.
EntryOut advanced(const EntryOut& o, Index hits) {
  return {o.out + std::size_t(hits) * (o.wide ? 2 : 1), o.base, o.wide};
}

// Calls scan(put) with put(m, j) writing hit m, j, in o's encoding (hoisted out of the loop).
template <class Scan>
Index withEncoding(const EntryOut& o, Scan&& scan) {
  if (o.wide) return scan([&](Index m, Index j) { std::memcpy(o.out + 2 * std::size_t(m), &j, sizeof j); });
  return scan([&](Index m, Index j) { o.out[m] = Entry(j - o.base); });
}

#if defined(__AVX512F__) && !defined(MIXSPH_DOUBLE)
// Writes the hits of `index` compressed to the front, as o's entries from hit m on: a whole
// register (16 indices) is stored, the caller leaves room.
[[gnu::always_inline]] inline void storeHits(const EntryOut& o, Index m, __mmask16 hit, __m512i index) {
  const __m512i kept = _mm512_maskz_compress_epi32(hit, index);
  if (o.wide) {
    _mm512_storeu_si512(static_cast<void*>(o.out + 2 * std::size_t(m)), kept);
  } else {
    // (The unmasked form's undefined pass-through trips GCC 12's -Wmaybe-uninitialized.)
    const __m256i narrow =
        _mm512_maskz_cvtepi32_epi16(__mmask16(0xFFFF), _mm512_sub_epi32(kept, _mm512_set1_epi32(int(o.base))));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(o.out + m), narrow);
  }
}
#endif

}  // namespace

Index appendWithinPortable(ConstVec3ArrayView t, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                           EntryOut out) {
  // Branch-free: every candidate is written, the cursor advances on a hit.
  return withEncoding(out, [&](auto&& put) {
    Index m = 0;
    for (Index j = begin; j < end; ++j) {
      const Real dx = x.x - t.x[j], dy = x.y - t.y[j], dz = x.z - t.z[j];
      put(m, j);
      m += (dx * dx + dy * dy + dz * dz < h2) & (j != skip) ? 1 : 0;
    }
    return m;
  });
}

namespace {

// The scans' bodies, inlined into the builds (the public functions below call them too).
[[gnu::always_inline]] inline Index scanRange(ConstVec3ArrayView t, Index begin, Index end, const Vec3& x, Real h2,
                                              Index skip, EntryOut out) {
#if defined(__AVX512F__) && !defined(MIXSPH_DOUBLE)
  // Sixteen candidates at a time: compare, compress the hits into a register, store them
  // whole (the caller leaves room) and advance by their count.
  const __m512 px = _mm512_set1_ps(x.x), py = _mm512_set1_ps(x.y), pz = _mm512_set1_ps(x.z);
  const __m512 limit = _mm512_set1_ps(h2);
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i self = _mm512_set1_epi32(int(skip));
  Index m = 0;
  for (Index j = begin; j < end; j += 16) {
    const Index left = end - j;
    const __mmask16 valid = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1);
    const __m512 dx = _mm512_sub_ps(px, _mm512_maskz_loadu_ps(valid, t.x + j));
    const __m512 dy = _mm512_sub_ps(py, _mm512_maskz_loadu_ps(valid, t.y + j));
    const __m512 dz = _mm512_sub_ps(pz, _mm512_maskz_loadu_ps(valid, t.z + j));
    const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
    const __m512i index = _mm512_add_epi32(_mm512_set1_epi32(int(j)), lane);
    const __mmask16 hit = _mm512_mask_cmp_ps_mask(valid, d2, limit, _CMP_LT_OQ) & _mm512_cmpneq_epi32_mask(index, self);
    storeHits(out, m, hit, index);
    m += Index(__builtin_popcount(unsigned(hit)));
  }
  return m;
#else
  return appendWithinPortable(t, begin, end, x, h2, skip, out);
#endif
}

}  // namespace

Index appendWithin(ConstVec3ArrayView t, Index begin, Index end, const Vec3& x, Real h2, Index skip, EntryOut out) {
  return scanRange(t, begin, end, x, h2, skip, out);
}

Index countWithin(const CandidateBuffer& c, const Vec3& x, Real h2, Index skip) {
  Index count = 0;
  for (Index t = 0; t < c.count; ++t) {
    const Real dx = x.x - c.x[t], dy = x.y - c.y[t], dz = x.z - c.z[t];
    count += (dx * dx + dy * dy + dz * dz < h2) & (c.index[t] != skip) ? 1 : 0;
  }
  return count;
}

Index appendWithinPortable(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                           EntryOut out) {
  return withEncoding(out, [&](auto&& put) {
    Index m = 0;
    for (Index t = begin; t < end; ++t) {
      const Real dx = x.x - c.x[t], dy = x.y - c.y[t], dz = x.z - c.z[t];
      put(m, c.index[t]);
      m += (dx * dx + dy * dy + dz * dz < h2) & (c.index[t] != skip) ? 1 : 0;
    }
    return m;
  });
}

namespace {

[[gnu::always_inline]] inline Index scanBuffer(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2,
                                               Index skip, EntryOut out) {
#if defined(__AVX512F__) && !defined(MIXSPH_DOUBLE)
  const __m512 px = _mm512_set1_ps(x.x), py = _mm512_set1_ps(x.y), pz = _mm512_set1_ps(x.z);
  const __m512 limit = _mm512_set1_ps(h2);
  const __m512i self = _mm512_set1_epi32(int(skip));
  Index m = 0;
  for (Index t = begin; t < end; t += 16) {
    const Index left = end - t;
    const __mmask16 valid = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1);
    const __m512 dx = _mm512_sub_ps(px, _mm512_loadu_ps(c.x + t));
    const __m512 dy = _mm512_sub_ps(py, _mm512_loadu_ps(c.y + t));
    const __m512 dz = _mm512_sub_ps(pz, _mm512_loadu_ps(c.z + t));
    const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
    const __m512i index = _mm512_loadu_si512(static_cast<const void*>(c.index + t));
    const __mmask16 hit = _mm512_mask_cmp_ps_mask(valid, d2, limit, _CMP_LT_OQ) & _mm512_cmpneq_epi32_mask(index, self);
    storeHits(out, m, hit, index);
    m += Index(__builtin_popcount(unsigned(hit)));
  }
  return m;
#else
  return appendWithinPortable(c, begin, end, x, h2, skip, out);
#endif
}

}  // namespace

Index appendWithin(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2, Index skip, EntryOut out) {
  return scanBuffer(c, begin, end, x, h2, skip, out);
}

std::vector<std::uint8_t> targetsNearCells(const UniformGrid& grid, std::span<const Index> targetCellStart) {
  const auto& d = grid.dims();
  std::vector<std::uint8_t> near(grid.cellCount(), 0);
  for (int z = 0; z < d[2]; ++z)
    for (int y = 0; y < d[1]; ++y)
      for (int x = 0; x < d[0]; ++x) {
        const Index c = grid.cellIndex(x, y, z);
        if (targetCellStart[c] == targetCellStart[c + 1]) continue;
        for (int dz = std::max(z - 1, 0); dz <= std::min(z + 1, d[2] - 1); ++dz)
          for (int dy = std::max(y - 1, 0); dy <= std::min(y + 1, d[1] - 1); ++dy)
            for (int dx = std::max(x - 1, 0); dx <= std::min(x + 1, d[0] - 1); ++dx)
              near[grid.cellIndex(dx, dy, dz)] = 1;
      }
  return near;
}

void NeighborList::reserve(std::size_t entries, bool keep) {
  if (keep)
    growKeeping(entries_, entries);
  else
    growDiscarding(entries_, entries, 32);  // 3 % to spare: lists lengthen slowly
}

namespace {

constexpr Index kWide = NeighborList::kWideBit;

// The base word of lists drawn from the targets [begin, end): narrow if they fit 16 bits.
Index baseWord(Index begin, Index end) {
  return end - begin > NeighborList::kNarrowSpan ? (begin | kWide) : begin;
}
// Storage entries of a list of `count` neighbours.
Index entriesOf(Index count, Index word) {
  return (word & kWide) ? 2 * count : count;
}
// Where the hits of a list with this base word go.
EntryOut entryOut(Entry* out, Index word) {
  return {out, word & ~kWide, (word & kWide) != 0};
}
// The base word of x's list: drawn from the buffered candidates of its cell (in increasing
// index order), or without them from the rows around its cell.
Index listWord(const UniformGrid& grid, const Vec3& x, const Index* cellStart, const CandidateBuffer* cand) {
  if (cand) return cand->count > 0 ? baseWord(cand->index[0], cand->index[cand->count - 1] + 1) : 0;
  const auto [begin, end] = rowSpan(grid, x, cellStart);
  return baseWord(begin, end);
}
void checkTargetCount(ConstVec3ArrayView targets) {
  if (targets.size() >= kWide) throw std::length_error("neighbour search: more than 2^31 target particles");
}

}  // namespace

void NeighborList::build(const ExecutionPolicy& policy, const UniformGrid& grid, Real h, ConstVec3ArrayView query,
                         ConstVec3ArrayView targets, std::span<const Index> targetCellStart, bool excludeSelf,
                         std::span<const std::uint8_t> cellsNearTargets) {
  checkTargetCount(targets);
  const Index n = query.size();
  const Real h2 = h * h;
  const Index* cs = targetCellStart.data();
  const bool filter = !cellsNearTargets.empty();
  auto hasTargets = [&](const Vec3& x) { return !filter || cellsNearTargets[grid.cellIndex(x)] != 0; };
  start_.resize(n);
  count_.resize(n);
  base_.resize(n);
  const Index self = excludeSelf ? 1 : 0;
  // Counts first, then one contiguous run per particle; each block of particles is a
  // segment, with kSlack free entries after it.
  constexpr Index kBlock = 512, kScan = 16;
  forEachParticle(policy, n, [&](Index i) {
    const Vec3 xi = query[i];
    const bool near = hasTargets(xi);
    count_[i] = near ? countWithin(grid, h2, xi, targets, cs) - self : 0;
    base_[i] = near ? listWord(grid, xi, cs, nullptr) : 0;
  });
  Index total = 0;
  segments_.clear();
  for (Index i = 0; i < n; ++i) {
    if (i % kBlock == 0) {
      segments_.push_back(i);
      if (i > 0) total += kSlack;
    }
    start_[i] = total;
    total += entriesOf(count_[i], base_[i]);
  }
  segments_.push_back(n);
  used_ = total;
  reserve(std::size_t(total) + kSlack, false);

  // Candidates are scanned 16 at a time; a scan may write up to 16 indices past the hits it
  // keeps. Within a block, particles are filled in order, so what runs past particle i's list
  // is overwritten by the particles after it, and what runs past the block's last list stays
  // in the free entries after it.
  for (Index s = 1; s < Index(segments_.size()); ++s) {
    const Index last = segments_[s] - 1;
    std::fill_n(entries_.data() + start_[last] + entriesOf(count_[last], base_[last]), kSlack, Entry(0));
  }
  forEachBlock(
      policy, n,
      [&](Index begin, Index end, Index) {
        for (Index i = begin; i < end; ++i) {
          if (count_[i] == 0) continue;
          const Vec3 xi = query[i];
          const EntryOut out = entryOut(entries_.data() + start_[i], base_[i]);
          const Index skip = excludeSelf ? i : ~Index(0);
          Index found = 0;
          grid.forEachNeighborRow(xi, [&](Index c0, Index c1) {
            const Index b = cs[c0], e = cs[c1 + 1];
            for (Index j0 = b; j0 < e; j0 += kScan)
              found += scanRange(targets, j0, std::min(e, j0 + kScan), xi, h2, skip, advanced(out, found));
          });
        }
      },
      kBlock);
  std::fill_n(entries_.data() + used_, kSlack, Entry(0));
}

Bounds boundsOf(ConstVec3ArrayView q, Index begin, Index end) {
  Bounds b{q[begin], q[begin]};
  for (Index i = begin + 1; i < end; ++i) {
    b.lo = {std::min(b.lo.x, q.x[i]), std::min(b.lo.y, q.y[i]), std::min(b.lo.z, q.z[i])};
    b.hi = {std::max(b.hi.x, q.x[i]), std::max(b.hi.y, q.y[i]), std::max(b.hi.z, q.z[i])};
  }
  return b;
}

bool gatherCandidates(const UniformGrid& grid, int cx, int cy, int cz, ConstVec3ArrayView t, const Index* cs,
                      const Bounds& near, Real h2, CandidateBuffer& buf) {
  const auto& d = grid.dims();
  buf.count = 0;
  const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, d[0] - 1);
  for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, d[2] - 1); ++z)
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, d[1] - 1); ++y) {
      const Index b = cs[grid.cellIndex(x0, y, z)], e = cs[grid.cellIndex(x1, y, z) + 1];
      if (buf.count + (e - b) > CandidateBuffer::kCapacity) return false;
      Index o = buf.count, j = b;
#if defined(__AVX512F__) && !defined(MIXSPH_DOUBLE)
      // Sixteen at a time: the distances to the box, and the kept ones compressed into place.
      const __m512 lox = _mm512_set1_ps(near.lo.x), loy = _mm512_set1_ps(near.lo.y), loz = _mm512_set1_ps(near.lo.z);
      const __m512 hix = _mm512_set1_ps(near.hi.x), hiy = _mm512_set1_ps(near.hi.y), hiz = _mm512_set1_ps(near.hi.z);
      const __m512 zero = _mm512_setzero_ps(), limit = _mm512_set1_ps(h2);
      const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
      // (_mm512_max_ps's undefined pass-through trips GCC 12's -Wmaybe-uninitialized.)
      auto max16 = [](__m512 p, __m512 q) { return _mm512_mask_max_ps(p, __mmask16(0xFFFF), p, q); };
      auto excess = [&](__m512 p, __m512 lo, __m512 hi) {
        const __m512 over = max16(max16(_mm512_sub_ps(lo, p), _mm512_sub_ps(p, hi)), zero);
        return _mm512_mul_ps(over, over);
      };
      for (; j < e; j += 16) {
        const Index left = e - j;
        const __mmask16 valid = left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1);
        const __m512 px = _mm512_maskz_loadu_ps(valid, t.x + j), py = _mm512_maskz_loadu_ps(valid, t.y + j),
                     pz = _mm512_maskz_loadu_ps(valid, t.z + j);
        const __m512 d2 =
            _mm512_add_ps(_mm512_add_ps(excess(px, lox, hix), excess(py, loy, hiy)), excess(pz, loz, hiz));
        const __mmask16 keep = _mm512_mask_cmp_ps_mask(valid, d2, limit, _CMP_LT_OQ);
        // Compressed in registers and stored whole (the buffer has 16 to spare): a compressing
        // store to memory is microcoded on AMD's Zen 4, where it made the search 3 to 4 times slower.
        _mm512_storeu_ps(buf.x + o, _mm512_maskz_compress_ps(keep, px));
        _mm512_storeu_ps(buf.y + o, _mm512_maskz_compress_ps(keep, py));
        _mm512_storeu_ps(buf.z + o, _mm512_maskz_compress_ps(keep, pz));
        _mm512_storeu_si512(static_cast<void*>(buf.index + o),
                            _mm512_maskz_compress_epi32(keep, _mm512_add_epi32(_mm512_set1_epi32(int(j)), lane)));
        o += Index(__builtin_popcount(unsigned(keep)));
      }
#endif
      // Branch-free: every candidate is written, the cursor advances for those kept.
      for (; j < e; ++j) {
        const Real px = t.x[j], py = t.y[j], pz = t.z[j];
        const Real ex = std::max(std::max(near.lo.x - px, px - near.hi.x), Real(0));
        const Real ey = std::max(std::max(near.lo.y - py, py - near.hi.y), Real(0));
        const Real ez = std::max(std::max(near.lo.z - pz, pz - near.hi.z), Real(0));
        buf.x[o] = px;
        buf.y[o] = py;
        buf.z[o] = pz;
        buf.index[o] = j;
        o += ex * ex + ey * ey + ez * ez < h2 ? 1 : 0;
      }
      buf.count = o;
    }
  // Padding for the 16-wide scans (never counted: beyond count).
  for (Index o = buf.count; o < buf.count + 16; ++o) {
    buf.x[o] = buf.y[o] = buf.z[o] = Real(0);
    buf.index[o] = 0;
  }
  return true;
}

namespace {

// Targets in the nine rows of cells around x's cell: a bound on how many a scan may write.
Index rowCandidates(const UniformGrid& grid, const Vec3& x, const Index* cs) {
  Index count = 0;
  grid.forEachNeighborRow(x, [&](Index c0, Index c1) { count += cs[c1 + 1] - cs[c0]; });
  return count;
}

}  // namespace

void NeighborList::buildSorted(const ExecutionPolicy& policy, const UniformGrid& grid, Real h, ConstVec3ArrayView query,
                               std::span<const Index> queryCellStart, ConstVec3ArrayView targets,
                               std::span<const Index> targetCellStart, bool excludeSelf,
                               std::span<const std::uint8_t> cellsNearTargets) {
  checkTargetCount(targets);
  const Index n = query.size();
  const Real h2 = h * h;
  const Index* qs = queryCellStart.data();
  const Index* cs = targetCellStart.data();
  const auto& d = grid.dims();
  const Index cells = grid.cellCount();
  const bool filter = !cellsNearTargets.empty();
  start_.resize(n);
  count_.resize(n);
  base_.resize(n);
  // Cells are handed out in groups; a group's queries are contiguous, and so is its region
  // of the storage.
  constexpr Index kGroup = 64, kScan = 16;
  const Index groups = blockCount(cells, kGroup);
  auto cellsOf = [&](Index g) { return std::pair{g * kGroup, std::min(cells, (g + 1) * kGroup)}; };
  auto queriesOf = [&](Index g) {
    const auto [c0, c1] = cellsOf(g);
    return qs[c1] - qs[c0];
  };
  if (groupUsed_.size() != groups) {  // first build, or a new grid
    groupUsed_.assign(groups, 0);
    groupQueries_.assign(groups, 0);
  }
  groupRegion_.resize(std::size_t(groups) + 1);

  // The cells of a group, each with its candidates (pruned and buffered, or the rows of
  // cells when they do not fit the buffer). perCell(c, buf): buf is null for the rows.
  auto forEachCell = [&](Index g, CandidateBuffer& buf, auto&& perCell) {
    const auto [c0, c1] = cellsOf(g);
    for (Index c = c0; c < c1; ++c) {
      if (qs[c] == qs[c + 1] || (filter && !cellsNearTargets[c])) continue;
      const int cx = int(c % Index(d[0])), cy = int((c / Index(d[0])) % Index(d[1])),
                cz = int(c / (Index(d[0]) * Index(d[1])));
      const bool buffered = gatherCandidates(grid, cx, cy, cz, targets, cs, boundsOf(query, qs[c], qs[c + 1]), h2, buf);
      perCell(c, buffered ? &buf : nullptr);
    }
  };
  // Fills group g's lists into [begin, limit) of the storage; the entries used, or ~0 if
  // they might not fit (nothing of the group is valid then).
  constexpr Index kOverflow = ~Index(0);
  auto fillGroup = [&](Index g, Index begin, Index limit, CandidateBuffer& buf) {
    std::array<Entry, 2 * (CandidateBuffer::kCapacity + kScan)> spare;
    const auto [c0, c1] = cellsOf(g);
    for (Index i = qs[c0]; i < qs[c1]; ++i) {  // cells without targets
      start_[i] = begin;
      count_[i] = base_[i] = 0;
    }
    Index cursor = begin;
    bool overflow = false;
    forEachCell(g, buf, [&](Index c, const CandidateBuffer* cand) {
      for (Index i = qs[c]; i < qs[c + 1] && !overflow; ++i) {
        const Vec3 xi = query[i];
        const Index word = listWord(grid, xi, cs, cand);
        const Index bound = entriesOf(cand ? cand->count : rowCandidates(grid, xi, cs), word);
        // Near the region's end the scan writes into `spare` first, and its hits are copied
        // if they fit with the room the region keeps after its last list.
        const bool direct = cursor + bound + kSlack <= limit;
        if (!direct && !cand) {
          overflow = true;
          return;
        }
        const EntryOut out = entryOut(direct ? entries_.data() + cursor : spare.data(), word);
        const Index skip = excludeSelf ? i : ~Index(0);
        Index found = 0;
        if (cand) {
          for (Index j0 = 0; j0 < cand->count; j0 += kScan)
            found += scanBuffer(*cand, j0, std::min(cand->count, j0 + kScan), xi, h2, skip, advanced(out, found));
          if (!direct) {
            if (cursor + entriesOf(found, word) + kSlack > limit) {
              overflow = true;
              return;
            }
            std::copy_n(spare.data(), entriesOf(found, word), entries_.data() + cursor);
          }
        } else {
          grid.forEachNeighborRow(xi, [&](Index r0, Index r1) {
            for (Index j0 = cs[r0]; j0 < cs[r1 + 1]; j0 += kScan)
              found += scanRange(targets, j0, std::min(cs[r1 + 1], j0 + kScan), xi, h2, skip, advanced(out, found));
          });
        }
        start_[i] = cursor;
        count_[i] = found;
        base_[i] = word;
        cursor += entriesOf(found, word);
      }
    });
    if (overflow) return kOverflow;
    std::fill_n(entries_.data() + cursor, kSlack, Entry(0));  // the room after the last list
    return cursor - begin;
  };

  // Regions: what the group's cells held the last time, a 32nd more, and room for the
  // scans. The first build has no history: every group takes the exact path below.
  Index total = 0;
  const double perQuery = n > 0 ? double(used_) / double(n) : 0.0;  // the last build's
  for (Index g = 0; g < groups; ++g) {
    groupRegion_[g] = total;
    const Index queries = queriesOf(g), before = groupQueries_[g];
    if (queries == 0) continue;
    // Scaled by the change in the group's particle count: fluid moves from cell to cell.
    const Index estimate =
        before > 0 ? Index(std::uint64_t(groupUsed_[g]) * queries / before) : Index(perQuery * double(queries));
    total += estimate + estimate / 32 + 2 * kSlack;
  }
  groupRegion_[groups] = total;
  reserve(std::size_t(total) + kSlack, false);
  // A group's lists share its region: the groups are the segments, and the threads take them
  // by the particles they hold, as the passes that read the lists do.
  segments_.resize(std::size_t(groups) + 1);
  for (Index g = 0; g < groups; ++g) segments_[g] = qs[cellsOf(g).first];
  segments_[groups] = n;
  forEachSegment(policy, segments_, [&](Index g) {
    CandidateBuffer buf;
    groupUsed_[g] = queriesOf(g) > 0 ? fillGroup(g, groupRegion_[g], groupRegion_[g + 1], buf) : 0;
  });

  // Groups that outgrew their regions: counted exactly, given regions after the others (in
  // group order, whatever the thread count) and filled again. If those do not fit the
  // storage, every group is counted and the storage refilled from scratch, rather than grown
  // with its contents (which would hold two lists at once).
  std::vector<Index>& redo = groupRegion_;  // reused: the regions are no longer needed
  Index redoCount = 0;
  for (Index g = 0; g < groups; ++g)
    if (groupUsed_[g] == kOverflow) redo[redoCount++] = g;
  auto sizeRedoGroups = [&] {  // each redo group's exact need, with room for the scans
    forEachBlockDynamic(
        policy, redoCount,
        [&](Index r0, Index r1, Index) {
          CandidateBuffer buf;
          for (Index r = r0; r < r1; ++r) {
            Index need = 0, widest = 0;
            forEachCell(redo[r], buf, [&](Index c, const CandidateBuffer* cand) {
              for (Index i = qs[c]; i < qs[c + 1]; ++i) {
                const Index skip = excludeSelf ? i : ~Index(0);
                const Index word = listWord(grid, query[i], cs, cand);
                need += entriesOf(cand ? countWithin(*cand, query[i], h2, skip)
                                       : countWithin(grid, h2, query[i], targets, cs) - (excludeSelf ? 1 : 0),
                                  word);
                // Scans of the rows (cells too full to buffer) need room for all their candidates.
                if (!cand) widest = std::max(widest, entriesOf(rowCandidates(grid, query[i], cs), word));
              }
            });
            groupUsed_[redo[r]] = need + widest + kSlack;
          }
        },
        1);
    Index extra = 0;
    for (Index r = 0; r < redoCount; ++r) extra += groupUsed_[redo[r]];
    return extra;
  };
  if (redoCount > 0) {
    Index extra = sizeRedoGroups();
    if (std::size_t(total) + extra + kSlack > entries_.size()) {
      redoCount = 0;
      for (Index g = 0; g < groups; ++g)
        if (queriesOf(g) > 0) redo[redoCount++] = g;
      extra = sizeRedoGroups();
      total = 0;
      reserve(std::size_t(extra) + kSlack, false);
    }
    std::vector<Index>& redoBegin = redoBegin_;
    redoBegin.resize(std::size_t(redoCount) + 1);
    for (Index r = 0; r < redoCount; ++r) {
      redoBegin[r] = total;
      total += groupUsed_[redo[r]];
    }
    redoBegin[redoCount] = total;
    forEachBlockDynamic(
        policy, redoCount,
        [&](Index r0, Index r1, Index) {
          CandidateBuffer buf;
          for (Index r = r0; r < r1; ++r) groupUsed_[redo[r]] = fillGroup(redo[r], redoBegin[r], redoBegin[r + 1], buf);
        },
        1);
    for (Index r = 0; r < redoCount; ++r)
      if (groupUsed_[redo[r]] == kOverflow)
        throw std::logic_error("neighbour search: a group's lists outgrew their exact count");
  }
  for (Index g = 0; g < groups; ++g) groupQueries_[g] = queriesOf(g);
  used_ = total;
  std::fill_n(entries_.data() + used_, kSlack, Entry(0));
}

}  // namespace mixsph
