#pragma once
// The one place that owns threading. Physics stages are written per particle and handed
// to these drivers; no stage contains an OpenMP pragma of its own.
//
// Determinism: every driver splits work so that each particle's result is computed by
// exactly one thread from the same inputs, whatever the thread count; the reductions
// combine fixed-size blocks in a fixed order, so sums do not depend on the thread count.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

// How many threads the loops use. threads = 0 means OpenMP's default (all cores, or
// OMP_NUM_THREADS).
struct ExecutionPolicy {
  int threads = 0;
};

int resolvedThreadCount(const ExecutionPolicy& policy);

// fn(i) for i in [0, n), static schedule.
template <class Fn>
void forEachParticle(const ExecutionPolicy& policy, Index n, Fn&& fn) {
  const int threads = resolvedThreadCount(policy);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Index i = 0; i < n; ++i) fn(i);
}

// Fixed block size for reductions; part of the contract that makes them reproducible.
inline constexpr Index kReductionBlock = 4096;

inline Index blockCount(Index n, Index block = kReductionBlock) {
  return (n + block - 1) / block;
}

// fn(begin, end, b) for the blocks b = [b*block, min(n, (b+1)*block)), dynamic schedule
// (blocks may differ in cost), each block run by one thread.
template <class Fn>
void forEachBlock(const ExecutionPolicy& policy, Index n, Fn&& fn, Index block = kReductionBlock) {
  const Index blocks = blockCount(n, block);
  const int threads = resolvedThreadCount(policy);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (Index b = 0; b < blocks; ++b) fn(b * block, std::min(n, (b + 1) * block), b);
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
