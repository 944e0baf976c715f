#include "neighbors/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cstring>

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

}  // namespace

Index appendWithinPortable(ConstVec3ArrayView t, Index begin, Index end, const Vec3& x, Real h2, Index skip,
                           Index* out) {
  // Branch-free: every candidate is written, the cursor advances on a hit.
  Index m = 0;
  for (Index j = begin; j < end; ++j) {
    const Real dx = x.x - t.x[j], dy = x.y - t.y[j], dz = x.z - t.z[j];
    out[m] = j;
    m += (dx * dx + dy * dy + dz * dz < h2) & (j != skip) ? 1 : 0;
  }
  return m;
}

Index appendWithin(ConstVec3ArrayView t, Index begin, Index end, const Vec3& x, Real h2, Index skip, Index* out) {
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
    _mm512_storeu_si512(static_cast<void*>(out + m), _mm512_maskz_compress_epi32(hit, index));
    m += Index(__builtin_popcount(unsigned(hit)));
  }
  return m;
#else
  return appendWithinPortable(t, begin, end, x, h2, skip, out);
#endif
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
                           Index* out) {
  Index m = 0;
  for (Index t = begin; t < end; ++t) {
    const Real dx = x.x - c.x[t], dy = x.y - c.y[t], dz = x.z - c.z[t];
    out[m] = c.index[t];
    m += (dx * dx + dy * dy + dz * dz < h2) & (c.index[t] != skip) ? 1 : 0;
  }
  return m;
}

Index appendWithin(const CandidateBuffer& c, Index begin, Index end, const Vec3& x, Real h2, Index skip, Index* out) {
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
    _mm512_storeu_si512(static_cast<void*>(out + m), _mm512_maskz_compress_epi32(hit, index));
    m += Index(__builtin_popcount(unsigned(hit)));
  }
  return m;
#else
  return appendWithinPortable(c, begin, end, x, h2, skip, out);
#endif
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

void NeighborList::build(const ExecutionPolicy& policy, const UniformGrid& grid, Real h, ConstVec3ArrayView query,
                         ConstVec3ArrayView targets, std::span<const Index> targetCellStart, bool excludeSelf,
                         std::span<const std::uint8_t> cellsNearTargets) {
  const Index n = query.size();
  const Real h2 = h * h;
  const Index* cs = targetCellStart.data();
  const bool filter = !cellsNearTargets.empty();
  auto hasTargets = [&](const Vec3& x) { return !filter || cellsNearTargets[grid.cellIndex(x)] != 0; };
  offsets_.resize(std::size_t(n) + 1);
  offsets_[0] = 0;
  const Index self = excludeSelf ? 1 : 0;
  forEachParticle(policy, n, [&](Index i) {
    const Vec3 xi = query[i];
    offsets_[i + 1] = hasTargets(xi) ? countWithin(grid, h2, xi, targets, cs) - self : 0;
  });
  for (Index i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  const std::size_t needed = std::size_t(offsets_[n]) + kSlack;
  if (indices_.size() < needed) indices_.resize(needed + needed / 8);

  // Candidates are scanned 16 at a time; a scan may write up to 16 entries past the hits it
  // keeps. Within a block, particles are filled in order, so what runs past particle i's list
  // is overwritten by the particles after it. Particles whose list ends within 16 entries of
  // the block's end go through a buffer instead, so that nothing is written into the next
  // block, which another thread may be filling.
  constexpr Index kBlock = 512, kScan = 16;
  forEachBlock(
      policy, n,
      [&](Index begin, Index end, Index) {
        const Index blockEnd = offsets_[end];
        for (Index i = begin; i < end; ++i) {
          if (offsets_[i + 1] == offsets_[i]) continue;
          const Vec3 xi = query[i];
          Index* out = indices_.data() + offsets_[i];
          const Index skip = excludeSelf ? i : ~Index(0);
          const bool direct = offsets_[i + 1] + kScan <= blockEnd;
          std::array<Index, 2 * kScan> buf;
          Index found = 0;
          grid.forEachNeighborRow(xi, [&](Index c0, Index c1) {
            const Index b = cs[c0], e = cs[c1 + 1];
            for (Index j0 = b; j0 < e; j0 += kScan) {
              const Index j1 = std::min(e, j0 + kScan);
              if (direct) {
                found += appendWithin(targets, j0, j1, xi, h2, skip, out + found);
              } else {
                const Index m = appendWithin(targets, j0, j1, xi, h2, skip, buf.data());
                std::copy_n(buf.data(), m, out + found);
                found += m;
              }
            }
          });
        }
      },
      kBlock);
  std::fill_n(indices_.data() + offsets_[n], kSlack, Index(0));
}

namespace {

// Gathers the targets of the 27 cells around cell (cx, cy, cz) into `buf`; false if they do
// not fit.
bool gatherCandidates(const UniformGrid& grid, int cx, int cy, int cz, ConstVec3ArrayView t, const Index* cs,
                      CandidateBuffer& buf) {
  const auto& d = grid.dims();
  buf.count = 0;
  const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, d[0] - 1);
  for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, d[2] - 1); ++z)
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, d[1] - 1); ++y) {
      const Index b = cs[grid.cellIndex(x0, y, z)], e = cs[grid.cellIndex(x1, y, z) + 1];
      if (buf.count + (e - b) > CandidateBuffer::kCapacity) return false;
      for (Index j = b; j < e; ++j) {
        const Index o = buf.count + (j - b);
        buf.x[o] = t.x[j];
        buf.y[o] = t.y[j];
        buf.z[o] = t.z[j];
        buf.index[o] = j;
      }
      buf.count += e - b;
    }
  // Padding for the 16-wide scans (never counted: beyond count).
  for (Index o = buf.count; o < buf.count + 16; ++o) {
    buf.x[o] = buf.y[o] = buf.z[o] = Real(0);
    buf.index[o] = 0;
  }
  return true;
}

}  // namespace

void NeighborList::buildSorted(const ExecutionPolicy& policy, const UniformGrid& grid, Real h, ConstVec3ArrayView query,
                               std::span<const Index> queryCellStart, ConstVec3ArrayView targets,
                               std::span<const Index> targetCellStart, bool excludeSelf,
                               std::span<const std::uint8_t> cellsNearTargets) {
  const Index n = query.size();
  const Real h2 = h * h;
  const Index* qs = queryCellStart.data();
  const Index* cs = targetCellStart.data();
  const auto& d = grid.dims();
  const Index cells = grid.cellCount();
  const bool filter = !cellsNearTargets.empty();
  offsets_.resize(std::size_t(n) + 1);
  offsets_[0] = 0;
  // Cells are handed out in groups; a group's queries are contiguous.
  constexpr Index kGroup = 64;
  auto forEachQueryCell = [&](auto&& perCell) {
    forEachBlock(
        policy, cells,
        [&](Index c0, Index c1, Index) {
          CandidateBuffer buf;
          for (Index c = c0; c < c1; ++c) {
            if (qs[c] == qs[c + 1]) continue;
            if (filter && !cellsNearTargets[c]) {
              perCell(c, nullptr);
              continue;
            }
            const int cx = int(c % Index(d[0])), cy = int((c / Index(d[0])) % Index(d[1])),
                      cz = int(c / (Index(d[0]) * Index(d[1])));
            perCell(c, gatherCandidates(grid, cx, cy, cz, targets, cs, buf) ? &buf : nullptr);
          }
        },
        kGroup);
  };

  // Count. A cell whose neighbourhood overflows the buffer falls back to the row scan.
  forEachQueryCell([&](Index c, const CandidateBuffer* buf) {
    for (Index i = qs[c]; i < qs[c + 1]; ++i) {
      const Index skip = excludeSelf ? i : ~Index(0);
      if (buf) {
        offsets_[i + 1] = countWithin(*buf, query[i], h2, skip);
      } else if (filter && !cellsNearTargets[c]) {
        offsets_[i + 1] = 0;
      } else {
        offsets_[i + 1] = countWithin(grid, h2, query[i], targets, cs) - (excludeSelf ? 1 : 0);
      }
    }
  });
  for (Index i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  const std::size_t needed = std::size_t(offsets_[n]) + kSlack;
  if (indices_.size() < needed) indices_.resize(needed + needed / 32);

  // Fill. Scans write up to 16 entries past what they keep; what runs past particle i's list
  // is overwritten by the particles after it in the same group of cells. Particles whose list
  // ends within 16 entries of their group's end go through a small buffer instead, so that
  // nothing is written into the next group, which another thread may be filling.
  constexpr Index kScan = 16;
  forEachBlock(
      policy, cells,
      [&](Index c0, Index c1, Index) {
        const Index groupEnd = offsets_[qs[c1]];
        CandidateBuffer buf;
        for (Index c = c0; c < c1; ++c) {
          if (qs[c] == qs[c + 1] || (filter && !cellsNearTargets[c])) continue;
          const int cx = int(c % Index(d[0])), cy = int((c / Index(d[0])) % Index(d[1])),
                    cz = int(c / (Index(d[0]) * Index(d[1])));
          const bool buffered = gatherCandidates(grid, cx, cy, cz, targets, cs, buf);
          for (Index i = qs[c]; i < qs[c + 1]; ++i) {
            if (offsets_[i + 1] == offsets_[i]) continue;
            const Vec3 xi = query[i];
            Index* out = indices_.data() + offsets_[i];
            const Index skip = excludeSelf ? i : ~Index(0);
            const bool direct = offsets_[i + 1] + kScan <= groupEnd;
            std::array<Index, 2 * kScan> tmp;
            Index found = 0;
            auto scan = [&](auto&& append, Index b, Index e) {
              for (Index j0 = b; j0 < e; j0 += kScan) {
                const Index j1 = std::min(e, j0 + kScan);
                if (direct) {
                  found += append(j0, j1, out + found);
                } else {
                  const Index m = append(j0, j1, tmp.data());
                  std::copy_n(tmp.data(), m, out + found);
                  found += m;
                }
              }
            };
            if (buffered) {
              scan([&](Index b, Index e, Index* o) { return appendWithin(buf, b, e, xi, h2, skip, o); }, 0, buf.count);
            } else {
              grid.forEachNeighborRow(xi, [&](Index r0, Index r1) {
                scan([&](Index b, Index e, Index* o) { return appendWithin(targets, b, e, xi, h2, skip, o); }, cs[r0],
                     cs[r1 + 1]);
              });
            }
          }
        }
      },
      kGroup);
  std::fill_n(indices_.data() + offsets_[n], kSlack, Index(0));
}

}  // namespace mixsph
