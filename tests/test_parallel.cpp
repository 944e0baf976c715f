// The parallel drivers: every item visited once, by the thread that owns it.

#include <gtest/gtest.h>

#include <vector>

#include "core/parallel.hpp"

using namespace mixsph;

namespace {

// The thread that owns particle i when n are split among `threads`.
int ownerOf(Index i, Index n, int threads) {
  for (int t = 0; t < threads; ++t) {
    const ThreadRange r = ownedRange(n, threads, t);
    if (i >= r.begin && i < r.end) return t;
  }
  return -1;
}

}  // namespace

TEST(Parallel, OwnedRangesCoverTheParticlesInOrderAndEvenly) {
  for (int threads : {1, 2, 3, 7})
    for (Index n : {0, 1, 5, 100, 4097}) {
      Index next = 0;
      for (int t = 0; t < threads; ++t) {
        const ThreadRange r = ownedRange(n, threads, t);
        EXPECT_EQ(r.begin, next);
        EXPECT_LE(r.end - r.begin, n / threads + 1);
        EXPECT_GE(r.end - r.begin, n / threads);
        next = r.end;
      }
      EXPECT_EQ(next, n);
    }
}

TEST(Parallel, EachParticleIsVisitedOnceByItsOwner) {
  for (int threads : {1, 2, 3}) {
    const Index n = 1001;
    std::vector<int> visits(n, 0), by(n, -1);
    forEachParticle(ExecutionPolicy{threads}, n, [&](Index i) {
      ++visits[i];
      by[i] = teamThread();
    });
    for (Index i = 0; i < n; ++i) {
      EXPECT_EQ(visits[i], 1);
      EXPECT_EQ(by[i], ownerOf(i, n, threads)) << "particle " << i << ", " << threads << " threads";
    }
  }
}

TEST(Parallel, EachBlockIsRunOnceByTheOwnerOfItsFirstParticle) {
  for (int threads : {1, 2, 3}) {
    const Index n = 10 * 64 + 7, block = 64;
    const Index blocks = blockCount(n, block);
    std::vector<int> visits(blocks, 0), by(blocks, -1);
    forEachBlock(
        ExecutionPolicy{threads}, n,
        [&](Index begin, Index end, Index b) {
          EXPECT_EQ(begin, b * block);
          EXPECT_EQ(end, std::min(n, begin + block));
          ++visits[b];
          by[b] = teamThread();
        },
        block);
    for (Index b = 0; b < blocks; ++b) {
      EXPECT_EQ(visits[b], 1);
      EXPECT_EQ(by[b], ownerOf(b * block, n, threads)) << "block " << b << ", " << threads << " threads";
    }
  }
}

TEST(Parallel, SegmentsGoByParticlesWhateverTheirSizes) {
  // Uneven segments, empty ones among them and at the end: 40 particles.
  const std::vector<Index> start{0, 0, 3, 3, 30, 31, 38, 40, 40, 40};
  const Index n = start.back(), segments = Index(start.size()) - 1;
  for (int threads : {1, 2, 3, 50}) {
    std::vector<int> visits(segments, 0), by(segments, -1);
    forEachSegment(ExecutionPolicy{threads}, start, [&](Index s) {
      ++visits[s];
      by[s] = teamThread();
    });
    for (Index s = 0; s < segments; ++s) {
      EXPECT_EQ(visits[s], 1) << "segment " << s << ", " << threads << " threads";
      // A segment goes to the owner of its first particle; those beginning at n, to the last.
      const int owner = start[s] < n ? ownerOf(start[s], n, threads) : threads - 1;
      EXPECT_EQ(by[s], owner) << "segment " << s << ", " << threads << " threads";
    }
  }
}

TEST(Parallel, ListWhereListsInOrderWhateverTheThreadsAndRunsEachBlockOnce) {
  for (Index n : {0, 1, 4095, 4096, 10000, 20001}) {
    auto keep = [](Index i) { return Index((i * 2654435761u) % 7 < 2); };
    std::vector<Index> expected;
    for (Index i = 0; i < n; ++i)
      if (keep(i)) expected.push_back(i);
    for (int threads : {1, 2, 3}) {
      std::vector<Index> offsets, list = {42};
      std::vector<int> seen(n, 0);
      listWhere(
          ExecutionPolicy{threads}, n, keep,
          [&](Index begin, Index end) {
            for (Index i = begin; i < end; ++i) ++seen[i];
          },
          offsets, list);
      EXPECT_EQ(list, expected) << n << " particles, " << threads << " threads";
      for (Index i = 0; i < n; ++i) ASSERT_EQ(seen[i], 1) << i;
    }
  }
}
