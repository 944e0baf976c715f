#pragma once
// The one place that owns threading. Physics stages are written per particle and handed
// to these drivers; no stage contains an OpenMP pragma of its own.
//
// Determinism: every driver splits work so that each particle's result is computed by
// exactly one thread from the same inputs, whatever the thread count; the reductions
// combine fixed-size blocks in a fixed order, so sums do not depend on the thread count.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

// How many threads the loops use. threads = 0 means OpenMP's default (all cores, or
// OMP_NUM_THREADS).
struct ExecutionPolicy {
  int threads = 0;
};

int resolvedThreadCount(const ExecutionPolicy& policy);
// Inside a parallel region: this thread's number and the team's size.
int teamThread();
int teamSize();

// Which particles a thread takes: thread t of `threads` owns the contiguous range
// [n t / threads, n (t + 1) / threads). Every particle loop below splits its work by this one
// rule (a loop over segments or blocks by where they begin), so what a thread writes in one
// stage it mostly reads again in the next from its own core's caches. Split another way (the
// neighbour search handing out cell groups dynamically), each core fetched lines the other had
// just written: on unmixing.json the search ran 1.25 times faster on two threads than on one,
// against 1.6 to 1.9 times split by this rule.
struct ThreadRange {
  Index begin, end;
};
inline ThreadRange ownedRange(Index n, int threads, int t) {
  const auto at = [&](int k) { return Index(std::uint64_t(n) * std::uint64_t(k) / std::uint64_t(threads)); };
  return {at(t), at(t + 1)};
}

// fn(t, threads) once on each thread of a team of resolvedThreadCount(policy).
template <class Fn>
void onEachThread(const ExecutionPolicy& policy, Fn&& fn) {
  const int threads = resolvedThreadCount(policy);
#pragma omp parallel num_threads(threads)
  fn(teamThread(), teamSize());
}

// fn(i) for i in [0, n), each thread over its own range (ownedRange).
template <class Fn>
void forEachParticle(const ExecutionPolicy& policy, Index n, Fn&& fn) {
  onEachThread(policy, [&](int t, int threads) {
    const ThreadRange r = ownedRange(n, threads, t);
    for (Index i = r.begin; i < r.end; ++i) fn(i);
  });
}

// fn(s) for the segments s of particles [start[s], start[s + 1]), s < start.size() - 1, with
// `start` increasing: each thread takes the segments that begin in its range, in order, so the
// split goes by particles however unevenly the segments are filled.
template <class Fn>
void forEachSegment(const ExecutionPolicy& policy, std::span<const Index> start, Fn&& fn) {
  if (start.size() < 2) return;
  const Index n = start.back();
  onEachThread(policy, [&](int t, int threads) {
    const ThreadRange r = ownedRange(n, threads, t);
    // Segments that begin at n (empty ones at the end) go to the last thread.
    const auto first = std::lower_bound(start.begin(), start.end() - 1, r.begin);
    const auto last = t + 1 == threads ? start.end() - 1 : std::lower_bound(start.begin(), start.end() - 1, r.end);
    for (auto s = first; s < last; ++s) fn(Index(s - start.begin()));
  });
}

// Fixed block size for reductions; part of the contract that makes them reproducible.
inline constexpr Index kReductionBlock = 4096;

inline Index blockCount(Index n, Index block = kReductionBlock) {
  return (n + block - 1) / block;
}

// fn(begin, end, b) for the blocks b = [b*block, min(n, (b+1)*block)), each block run by
// one thread: the thread whose range (ownedRange) the block begins in.
template <class Fn>
void forEachBlock(const ExecutionPolicy& policy, Index n, Fn&& fn, Index block = kReductionBlock) {
  const Index blocks = blockCount(n, block);
  onEachThread(policy, [&](int t, int threads) {
    const ThreadRange r = ownedRange(n, threads, t);
    const Index b1 = t + 1 == threads ? blocks : blockCount(r.end, block);
    for (Index b = blockCount(r.begin, block); b < b1; ++b) fn(b * block, std::min(n, (b + 1) * block), b);
  });
}

// The same with the blocks handed out one at a time to whichever thread is free: for work
// whose cost differs widely from block to block and that does not touch particle data
// (image tiles), or for a few blocks.
template <class Fn>
void forEachBlockDynamic(const ExecutionPolicy& policy, Index n, Fn&& fn, Index block = kReductionBlock) {
  const Index blocks = blockCount(n, block);
  const int threads = resolvedThreadCount(policy);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (Index b = 0; b < blocks; ++b) fn(b * block, std::min(n, (b + 1) * block), b);
}

// The i in [0, n) with keep(i) (0 or 1), in increasing order, into `list`: counted by blocks,
// then written at the counts' offsets (`offsets` is scratch), without a branch on each i.
// perBlock(begin, end) runs in the counting pass, for work on the same particles. The same list
// for any thread count.
template <class Keep, class PerBlock>
void listWhere(const ExecutionPolicy& policy, Index n, Keep&& keep, PerBlock&& perBlock, std::vector<Index>& offsets,
               std::vector<Index>& list) {
  const Index blocks = blockCount(n);
  offsets.resize(std::size_t(blocks) + 1);
  offsets[0] = 0;
  forEachBlock(policy, n, [&](Index begin, Index end, Index b) {
    Index count = 0;
    for (Index i = begin; i < end; ++i) count += keep(i);
    perBlock(begin, end);
    offsets[std::size_t(b) + 1] = count;
  });
  for (Index b = 0; b < blocks; ++b) offsets[std::size_t(b) + 1] += offsets[b];
  list.resize(offsets[blocks]);
  forEachBlock(policy, n, [&](Index begin, Index end, Index b) {
    if (offsets[b] == offsets[std::size_t(b) + 1]) return;
    Index local[kReductionBlock];
    Index count = 0;
    for (Index i = begin; i < end; ++i) {
      local[count] = i;
      count += keep(i);
    }
    std::copy_n(local, count, list.begin() + offsets[b]);
  });
}

// A reduction over particles whose result is independent of the thread count: each block
// is reduced serially with `blockFn(begin, end) -> T`, then the partials are combined in
// block order with `combine(T, T) -> T`. The partials buffer is kept between calls.
template <class T>
class BlockReduction {
 public:
  template <class BlockFn, class Combine>
  T reduce(const ExecutionPolicy& policy, Index n, T init, BlockFn&& blockFn, Combine&& combine) {
    partials_.resize(blockCount(n));
    forEachBlock(policy, n, [&](Index begin, Index end, Index b) { partials_[b] = blockFn(begin, end); });
    T result = init;
    for (const T& p : partials_) result = combine(result, p);
    return result;
  }

 private:
  std::vector<T> partials_;
};

}  // namespace mixsph
