#pragma once
// Neighbour loops that the compiler vectorises. A particle's neighbours are visited kLanes
// at a time; the body receives its lane t, the neighbour j and a weight w that is 1 for a
// real neighbour and 0 for the padding of the last group (whose j is still a valid index, so
// every load stays unconditional and the loop vectorises with gathers). Bodies accumulate
// into per-lane arrays, summed at the end by laneSum(): a fixed order, the same for any
// thread count.
//
// Bodies must stay finite for any pair of particles, j == i included (padding lanes take the
// list's base, which may be i): the kernels and regularised denominators used here are.

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>

#include "core/parallel.hpp"
#include "core/vec3.hpp"
#include "core/vec3_array.hpp"
#include "neighbors/neighbor_list.hpp"

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace mixsph {

inline constexpr int kLanes = NeighborList::kPadding;

namespace detail {

// Decodes `size` entries of a list into js, and fills js up to the next multiple of kLanes
// with the list's base. Entries are loaded whole groups at a time (the storage has room past
// every list); only the last group's are masked.
inline void decodeEntries(const NeighborList::Entry* e, bool wide, Index base, Index size, Index* js) {
#if defined(__AVX2__)
  static_assert(kLanes == 8);
  const __m256i vbase = _mm256_set1_epi32(int(base));
  const Index full = size & ~Index(kLanes - 1);
  auto narrow = [&](Index g) {
    return _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(e + g)));
  };
  auto whole = [&](Index g) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(e + 2 * g)); };
  auto store = [&](Index g, __m256i j) { _mm256_store_si256(reinterpret_cast<__m256i*>(js + g), j); };
  if (!wide) {
    for (Index g = 0; g < full; g += kLanes) store(g, _mm256_add_epi32(vbase, narrow(g)));
  } else {
    for (Index g = 0; g < full; g += kLanes) store(g, whole(g));
  }
  if (full == size) return;
  const __m256i real =
      _mm256_cmpgt_epi32(_mm256_set1_epi32(int(size - full)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  if (!wide)
    store(full, _mm256_add_epi32(vbase, _mm256_and_si256(real, narrow(full))));
  else
    store(full, _mm256_blendv_epi8(vbase, whole(full), real));
#else
  const Index padded = (size + kLanes - 1) / kLanes * kLanes;
  for (Index k = 0; k < padded; ++k)
    js[k] = k < size ? NeighborRange::decode(e + std::size_t(k) * (wide ? 2 : 1), base, wide) : base;
#endif
}

#if defined(__AVX2__)
// The lanes set in each 8-bit mask, in order, one per byte.
inline constexpr auto kPackOrder = [] {
  std::array<std::uint64_t, 256> order{};
  for (unsigned mask = 0; mask < 256; ++mask) {
    int n = 0;
    for (unsigned t = 0; t < 8; ++t)
      if (mask & (1u << t)) order[mask] |= std::uint64_t(t) << (8 * n++);
  }
  return order;
}();
#endif

// Appends the lanes of a group whose weight is not zero to (js, ws), in order, and adds their
// count to `packed`; mask has bit t set where w[t] is not zero, and (js, ws) have room for
// kLanes entries whatever the count.
template <class R>
inline void packLanes(const Index* group, const R* w, unsigned mask, Index* js, R* ws, int& packed) {
#if defined(__AVX2__)
  if constexpr (std::is_same_v<R, float>) {
    static_assert(kLanes == 8);
    const __m256 wv = _mm256_load_ps(w);
    const __m256i order = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(kPackOrder[mask])));
    const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(group));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(js), _mm256_permutevar8x32_epi32(j, order));
    _mm256_storeu_ps(ws, _mm256_permutevar8x32_ps(wv, order));
    packed += __builtin_popcount(mask);
    return;
  }
#endif
  int n = 0;
  for (int t = 0; t < kLanes; ++t) {
    js[n] = group[t];
    ws[n] = w[t];
    n += int((mask >> t) & 1u);
  }
  packed += n;
}

}  // namespace detail

// fn(js, m, first) for each group of kLanes neighbours of i: js their indices, the first m
// real and the rest the list's base (a valid index), first the group's position in the list.
template <class Fn>
inline void forEachNeighborGroup(const NeighborList& list, Index i, Fn&& fn) {
  const Index n = list.count(i), base = list.base(i);
  const bool wide = list.wide(i);
  const NeighborList::Entry* nb = list.rawEntries() + list.first(i);
  // The list is decoded a chunk at a time into indices, which the body's loop then reads as
  // it would a list of indices: decoded within that loop, the 16-bit entries would set the
  // width of its vectors, and the indices would be extracted from them one by one.
  constexpr Index kChunk = 8 * kLanes;
  alignas(32) Index js[kChunk];
  for (Index group = 0; group < n; group += kLanes) {
    const Index offset = group % kChunk;
    if (offset == 0)
      detail::decodeEntries(nb + std::size_t(group) * (wide ? 2 : 1), wide, base, std::min(kChunk, n - group), js);
    fn(static_cast<const Index*>(js + offset), int(std::min<Index>(kLanes, n - group)), group);
  }
}

// fn(js, ws) for groups of kLanes of the neighbours j of i whose weight weight(j) is not zero:
// js their indices, ws their weights, the last group padded with weight 0 (and a valid j).
// For sums over a few of the neighbours (those whose factor changed): the groups hold only
// them, where forEachNeighborGroup's would also evaluate every neighbour beside one of them.
// The neighbours are packed without a branch, in the list's order; weight(j) must be finite
// for any valid j (it is called on the padding lanes too).
template <class Weight, class Fn>
inline void forEachWeightedNeighborGroup(const NeighborList& list, Index i, Weight&& weight, Fn&& fn) {
  alignas(32) Index js[2 * kLanes];
  alignas(32) Real ws[2 * kLanes];
  int packed = 0;
  forEachNeighborGroup(list, i, [&](const Index* group, int m, Index) {
    // The group's weights and which are not zero; a group without any is skipped whole.
    alignas(32) Real w[kLanes];
    unsigned mask = 0;
    for (int t = 0; t < kLanes; ++t) {
      w[t] = (t < m ? Real(1) : Real(0)) * weight(group[t]);
      mask |= (w[t] != Real(0) ? 1u : 0u) << t;
    }
    if (!mask) return;
    detail::packLanes(group, w, mask, js + packed, ws + packed, packed);
    if (packed >= kLanes) {
      fn(static_cast<const Index*>(js), static_cast<const Real*>(ws));
      packed -= kLanes;
      for (int t = 0; t < packed; ++t) {
        js[t] = js[kLanes + t];
        ws[t] = ws[kLanes + t];
      }
    }
  });
  if (packed == 0) return;
  for (int t = packed; t < kLanes; ++t) {
    js[t] = js[0];
    ws[t] = Real(0);
  }
  fn(static_cast<const Index*>(js), static_cast<const Real*>(ws));
}

// body(t, j, w) for every lane t of every group: j the neighbour, w its weight; or body(t, j,
// w, slot) with slot the neighbour's position in i's list (for per-pair data stored alongside
// the list; padding lanes get slots past the list's end).
template <class Body>
inline void forEachNeighborLane(const NeighborList& list, Index i, Body&& body) {
  forEachNeighborGroup(list, i, [&](const Index* js, int m, Index first) {
    for (int t = 0; t < kLanes; ++t) {
      if constexpr (std::is_invocable_v<Body&, int, Index, Real, std::size_t>)
        body(t, js[t], t < m ? Real(1) : Real(0), std::size_t(first) + std::size_t(t));
      else
        body(t, js[t], t < m ? Real(1) : Real(0));
    }
  });
}

// fn(i) for every particle of `list`, each of its segments by one thread in increasing i:
// for loops that store per-pair data at storage positions, kLanes - 1 past each list's end.
template <class Fn>
void forEachParticleBySegment(const ExecutionPolicy& policy, const NeighborList& list, Fn&& fn) {
  const std::span<const Index> seg = list.segments();
  forEachSegment(policy, seg, [&](Index s) {
    for (Index i = seg[s]; i < seg[s + 1]; ++i) fn(i);
  });
}

#if defined(__AVX__)
namespace detail {
// The four floats that load(t) gives for each lane t, transposed into a, b, c and d (d may be
// null: the fourth is then not kept).
template <class Load>
inline void transposeLanes(Load&& load, float* a, float* b, float* c, float* d) {
  auto pair = [&](int t) { return _mm256_insertf128_ps(_mm256_castps128_ps256(load(t)), load(t + 4), 1); };
  const __m256 r0 = pair(0), r1 = pair(1), r2 = pair(2), r3 = pair(3);
  const __m256 lo01 = _mm256_unpacklo_ps(r0, r1), hi01 = _mm256_unpackhi_ps(r0, r1);
  const __m256 lo23 = _mm256_unpacklo_ps(r2, r3), hi23 = _mm256_unpackhi_ps(r2, r3);
  _mm256_storeu_ps(a, _mm256_shuffle_ps(lo01, lo23, 0x44));
  _mm256_storeu_ps(b, _mm256_shuffle_ps(lo01, lo23, 0xEE));
  _mm256_storeu_ps(c, _mm256_shuffle_ps(hi01, hi23, 0x44));
  if (d) _mm256_storeu_ps(d, _mm256_shuffle_ps(hi01, hi23, 0xEE));
}
}  // namespace detail
#endif

// Records of kRecordReals Reals per particle (x, y, z and a fourth value, as the pressure solves'
// points), read for the kLanes lanes of a group: a[t], b[t], c[t], d[t] are record js[t]'s. With
// AVX and float, one 16-byte load per lane and a transpose: GCC builds the vectors of a lane loop
// from a scalar load and an insert per value and lane, and this CPU's gathers are slower still
// (with them in the solves' two pair loops, transport.json's first 0.2 s under DFSPH took 1.44
// times as long).
inline constexpr Index kRecordReals = 4;

// Every particle's record from its position x_i and fourth(i).
template <class Fourth>
void writeRecords(const ExecutionPolicy& policy, ConstVec3ArrayView x, std::span<Real> records, Fourth&& fourth) {
  forEachParticle(policy, x.size(), [&](Index i) {
    Real* r = &records[std::size_t(i) * kRecordReals];
    r[0] = x.x[i];
    r[1] = x.y[i];
    r[2] = x.z[i];
    r[3] = fourth(i);
  });
}

namespace detail {
// gatherRecords' body: the fourth values too where d is not null.
template <class R>
inline void gatherRecordLanes(const R* records, const Index* js, R* a, R* b, R* c, R* d) {
#if defined(__AVX__)
  if constexpr (std::is_same_v<R, float>) {
    static_assert(kLanes == 8);
    transposeLanes([&](int t) { return _mm_loadu_ps(records + kRecordReals * std::size_t(js[t])); }, a, b, c, d);
    return;
  }
#endif
  for (int t = 0; t < kLanes; ++t) {
    const R* r = records + kRecordReals * std::size_t(js[t]);
    a[t] = r[0];
    b[t] = r[1];
    c[t] = r[2];
    if (d) d[t] = r[3];
  }
}
}  // namespace detail

template <class R>
inline void gatherRecords(const R* records, const Index* js, R (&a)[kLanes], R (&b)[kLanes], R (&c)[kLanes],
                          R (&d)[kLanes]) {
  detail::gatherRecordLanes(records, js, a, b, c, d);
}

// The first three values of the records alone (x_j of the points, v_j of the solves' velocity records).
template <class R>
inline void gatherRecords(const R* records, const Index* js, R (&a)[kLanes], R (&b)[kLanes], R (&c)[kLanes]) {
  detail::gatherRecordLanes(records, js, a, b, c, static_cast<R*>(nullptr));
}

// The same for a span of Vec3 (three Reals per particle): a[t], b[t], c[t] are v[js[t]]. A
// 16-byte load reads one Real past its vector, so the last one is read by itself.
template <class R>
inline void gatherVec3(std::span<const Vec3> v, const Index* js, R (&a)[kLanes], R (&b)[kLanes], R (&c)[kLanes]) {
#if defined(__AVX__)
  if constexpr (std::is_same_v<R, float> && sizeof(Vec3) == 3 * sizeof(float)) {
    static_assert(kLanes == 8);
    const R* base = &v.data()->x;
    const std::size_t last = v.size() - 1;
#if defined(__AVX2__)
    // One test for the group: whether any lane holds the last vector (indices are below 2^31).
    // A compare and a branch in every lane made the transport's prediction 1.17 times as slow
    // (mixsph_bench_stages' TransportNone at 65.6K: 2.15 and 2.16 against 1.83 and 1.84 ms).
    const __m256i group = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(js));
    if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(_mm256_set1_epi32(int(last)), group)) == -1) {
      detail::transposeLanes([&](int t) { return _mm_loadu_ps(base + 3 * std::size_t(js[t])); }, a, b, c, nullptr);
      return;
    }
#endif
    auto load = [&](int t) {
      const std::size_t j = js[t];
      return j < last ? _mm_loadu_ps(base + 3 * j) : _mm_setr_ps(v[j].x, v[j].y, v[j].z, 0.0f);
    };
    detail::transposeLanes(load, a, b, c, nullptr);
    return;
  }
#endif
  for (int t = 0; t < kLanes; ++t) {
    a[t] = v[js[t]].x;
    b[t] = v[js[t]].y;
    c[t] = v[js[t]].z;
  }
}

// fn(t, j, x_ij, d_j, w) for every lane of every group of i's neighbours, with x_ij = xi - x_j
// and d_j the fourth value of j's record (records as gatherRecords reads them); group(js) is
// called first for each group, for what else the lanes read of it.
template <class Group, class Fn>
inline void forEachNeighborRecord(const NeighborList& list, std::span<const Real> records, Index i, const Vec3& xi,
                                  Group&& group, Fn&& fn) {
  forEachNeighborGroup(list, i, [&](const Index* js, int m, Index) {
    alignas(32) Real xj[kLanes], yj[kLanes], zj[kLanes], dj[kLanes];
    gatherRecords(records.data(), js, xj, yj, zj, dj);
    group(js);
    for (int t = 0; t < kLanes; ++t)
      fn(t, js[t], Vec3(xi.x - xj[t], xi.y - yj[t], xi.z - zj[t]), dj[t], t < m ? Real(1) : Real(0));
  });
}

// The lanes' sum as a tree, ((v0 + v4) + (v2 + v6)) + ((v1 + v5) + (v3 + v7)), plus 0 (which
// makes a sum of -0 +0, as adding to 0 did): three vector additions with AVX, where the sum from
// the first lane to the last was seven dependent ones, each lane read back from the stack. The
// same order in every build, so the same bits.
inline Real laneSum(const Real (&v)[kLanes]) {
  static_assert(kLanes == 8);
#if defined(__AVX__)
  if constexpr (std::is_same_v<Real, float>) {
    const __m256 x = _mm256_loadu_ps(v);
    const __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
    const __m128 s2 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
    const __m128 s1 = _mm_add_ss(s2, _mm_movehdup_ps(s2));
    return Real(0) + _mm_cvtss_f32(s1);
  }
#endif
  return Real(0) + (((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7])));
}

inline Vec3 laneSum(const Real (&x)[kLanes], const Real (&y)[kLanes], const Real (&z)[kLanes]) {
  return {laneSum(x), laneSum(y), laneSum(z)};
}

}  // namespace mixsph
