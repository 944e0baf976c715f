#pragma once
// Neighbour loops that the compiler vectorises. A particle's neighbours are visited kLanes
// at a time; the body receives its lane t, the neighbour j and a weight w that is 1 for a
// real neighbour and 0 for the padding of the last group (whose j is still a valid index, so
// every load stays unconditional and the loop vectorises with gathers). Bodies accumulate
// into per-lane arrays, summed at the end by laneSum(): a fixed order, the same for any
// thread count.
//
// Bodies must stay finite for any pair of particles, j == i included (padding may repeat
// i): the kernels and regularised denominators used here are.

#include <algorithm>
#include <type_traits>

#include "core/parallel.hpp"
#include "core/vec3.hpp"
#include "neighbors/neighbor_list.hpp"

namespace mixsph {

inline constexpr int kLanes = NeighborList::kPadding;

// body(t, j, w), or body(t, j, w, slot) with slot the neighbour's position in i's list (for
// per-pair data stored alongside the list; padding lanes get slots past the list's end).
template <class Body>
inline void forEachNeighborLane(const NeighborList& list, Index i, Body&& body) {
  const Index begin = list.first(i), n = list.count(i);
  const Index* nb = list.rawIndices() + begin;
  for (Index base = 0; base < n; base += kLanes) {
    const int m = int(std::min<Index>(kLanes, n - base));
    const Index* group = nb + base;
    for (int t = 0; t < kLanes; ++t) {
      if constexpr (std::is_invocable_v<Body&, int, Index, Real, std::size_t>)
        body(t, group[t], t < m ? Real(1) : Real(0), std::size_t(base) + std::size_t(t));
      else
        body(t, group[t], t < m ? Real(1) : Real(0));
    }
  }
}

// fn(i) for every particle of `list`, each of its segments by one thread in increasing i:
// for loops that store per-pair data at storage positions, kLanes - 1 past each list's end.
template <class Fn>
void forEachParticleBySegment(const ExecutionPolicy& policy, const NeighborList& list, Fn&& fn) {
  const std::span<const Index> seg = list.segments();
  forEachBlock(
      policy, Index(seg.size()) - 1,
      [&](Index s0, Index s1, Index) {
        for (Index i = seg[s0]; i < seg[s1]; ++i) fn(i);
      },
      1);
}

inline Real laneSum(const Real (&v)[kLanes]) {
  Real s = 0;
  for (int t = 0; t < kLanes; ++t) s += v[t];
  return s;
}

inline Vec3 laneSum(const Real (&x)[kLanes], const Real (&y)[kLanes], const Real (&z)[kLanes]) {
  return {laneSum(x), laneSum(y), laneSum(z)};
}

}  // namespace mixsph
