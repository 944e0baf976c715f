// Neighbour search: the cell sort and the lists against brute force; the buffers they grow.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <set>
#include <string>

#include "core/storage.hpp"
#include "neighbors/cell_sort.hpp"
#include "neighbors/neighbor_lanes.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/field_store.hpp"

using namespace mixsph;

namespace {

struct SortedSet {
  Vec3Columns x;
  std::vector<Index> id;  // original index of each sorted particle
  std::vector<Index> cellStart;
};

SortedSet sortByCell(const UniformGrid& grid, const Box& domain, const std::vector<Vec3>& points) {
  CellSort sort;
  const Vec3Columns columns(points);
  sort.sort({}, grid, domain, columns.view());
  SortedSet s;
  for (Index i : sort.order()) {
    s.x.push_back(points[i]);
    s.id.push_back(i);
  }
  s.cellStart.assign(sort.cellStart().begin(), sort.cellStart().end());
  return s;
}

// n points drawn uniformly in the cube [0, side]^3.
std::vector<Vec3> randomPoints(std::mt19937& rng, std::size_t n, float side) {
  std::uniform_real_distribution<float> u(0.f, side);
  std::vector<Vec3> x(n);
  for (Vec3& p : x) p = {u(rng), u(rng), u(rng)};
  return x;
}

// Pairs (id_i, id_j) with |x_i - x_j| < h, i != j.
std::set<std::pair<Index, Index>> bruteForce(const std::vector<Vec3>& x, Real h) {
  std::set<std::pair<Index, Index>> pairs;
  for (Index i = 0; i < x.size(); ++i)
    for (Index j = 0; j < x.size(); ++j)
      if (i != j && squaredNorm(x[i] - x[j]) < h * h) pairs.insert({i, j});
  return pairs;
}

std::set<std::pair<Index, Index>> fromList(const NeighborList& list, const std::vector<Index>& id) {
  std::set<std::pair<Index, Index>> pairs;
  for (Index i = 0; i < list.size(); ++i)
    for (Index j : list[i]) pairs.insert({id[i], id[j]});
  return pairs;
}

// Both lists hold the same neighbours, list by list.
void expectSameLists(const NeighborList& a, const NeighborList& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Index i = 0; i < a.size(); ++i) ASSERT_TRUE(std::ranges::equal(a[i], b[i])) << what << ", particle " << i;
}

// The self lists of a sorted set (a particle is not its own neighbour), built into `one` on
// one thread and into `two` on two, which must agree list by list.
void buildSortedOnOneAndTwoThreads(NeighborList& one, NeighborList& two, const UniformGrid& grid, Real h,
                                   const SortedSet& s, const std::string& what) {
  one.buildSorted({}, grid, h, s.x.view(), s.cellStart, s.x.view(), s.cellStart, true);
  two.buildSorted(ExecutionPolicy{2}, grid, h, s.x.view(), s.cellStart, s.x.view(), s.cellStart, true);
  expectSameLists(one, two, "two threads, " + what);
}

}  // namespace

// Any number of threads, sorting fresh or re-sorting moved particles, gives the one stable
// order.
TEST(CellSort, GivesTheSameOrderForAnyThreadCount) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.05f, 1.05f);  // some outside the domain
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(1, 1, 1), 0.05);
  const Box domain{{0, 0, 0}, {1, 1, 1}};
  std::vector<Vec3> x(20000);
  for (Vec3& p : x) p = {u(rng), u(rng) * u(rng), u(rng)};  // uneven: more particles low down
  CellSort one, two, three;
  for (int round = 0; round < 2; ++round) {
    if (round == 1)
      for (Vec3& p : x) p.y = Real(1) - p.y;
    const Vec3Columns c(x);
    one.sort(ExecutionPolicy{1}, grid, domain, c.view());
    two.sort(ExecutionPolicy{2}, grid, domain, c.view());
    three.sort(ExecutionPolicy{3}, grid, domain, c.view());
    ASSERT_TRUE(std::ranges::equal(one.order(), two.order()));
    ASSERT_TRUE(std::ranges::equal(one.order(), three.order()));
    ASSERT_TRUE(std::ranges::equal(one.cellStart(), two.cellStart()));
    ASSERT_TRUE(std::ranges::equal(one.cellStart(), three.cellStart()));
    for (Index i = 0; i < one.order().size(); ++i) {
      const Index c0 = grid.cellIndex(x[one.order()[i]]);
      ASSERT_GE(i, one.cellStart()[c0]);
      ASSERT_LT(i, one.cellStart()[c0 + 1]);
      if (i > 0 && grid.cellIndex(x[one.order()[i - 1]]) == c0) {
        ASSERT_LT(one.order()[i - 1], one.order()[i]);
      }
    }
  }
}

TEST(CellSort, OrdersByCellStablyAndRemovesParticlesOutsideTheDomain) {
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(1, 1, 1), 0.25);
  const Box domain{{0, 0, 0}, {1, 1, 1}};
  const std::vector<Vec3> x{{0.9f, 0.1f, 0.1f},   {0.1f, 0.1f, 0.1f}, {2.f, 0.f, 0.f},
                            {0.15f, 0.12f, 0.1f}, {0.5f, 0.5f, 0.5f}, {-0.1f, 0.5f, 0.5f}};
  CellSort sort;
  sort.sort({}, grid, domain, Vec3Columns(x).view());
  EXPECT_EQ(sort.removedCount(), 2u);
  const std::vector<Index> expected{1, 3, 0, 4};  // cell 0 (stable: 1 before 3), cell 3, cell 42
  EXPECT_EQ(std::vector<Index>(sort.order().begin(), sort.order().end()), expected);
  EXPECT_EQ(sort.cellStart()[0], 0u);
  EXPECT_EQ(sort.cellStart()[1], 2u);
  EXPECT_EQ(sort.cellStart()[grid.cellCount()], 4u);

  // The order in the caller's storage (the solver's, in rho's): the same order and removed
  // particles, read from there; storage too small for it is not used.
  std::vector<Index> storage(x.size() + 3, 99), small(x.size() - 1, 99);
  CellSort held, fallback;
  held.sort({}, grid, domain, Vec3Columns(x).view(), {}, {}, storage);
  fallback.sort({}, grid, domain, Vec3Columns(x).view(), {}, {}, small);
  for (const CellSort* s : {&held, &fallback}) {
    EXPECT_EQ(std::vector<Index>(s->order().begin(), s->order().end()), expected);
    EXPECT_EQ(std::vector<Index>(s->removed().begin(), s->removed().end()), (std::vector<Index>{2, 5}));
  }
  EXPECT_EQ(held.order().data(), storage.data());
  EXPECT_EQ(storage[x.size()], 99u);  // nothing past the particles' count
  EXPECT_TRUE(std::ranges::all_of(small, [](Index v) { return v == 99; }));
  EXPECT_EQ(held.allocatedBytes(), sort.allocatedBytes() - x.size() * sizeof(Index));
}

// The solver's sort writes the order into a scratch field's storage: permuting the store must
// not stage the state fields in that field, the largest scratch one here, while it reads the order.
TEST(FieldStore, PermutesWithTheOrderInAScratchFieldsStorage) {
  FieldStore store;
  const auto id = store.add<Index>("id");
  const auto x = store.add<Vec3>("x");
  const auto wide = store.add<Vec3>("wide", 1, FieldRole::Scratch);
  const auto narrow = store.add<Real>("narrow", 1, FieldRole::Scratch);
  const Index n = 1000;
  store.resize(n);
  for (Index i = 0; i < n; ++i) {
    store.get(id)[i] = i;
    store.get(x)[i] = Vec3(Real(i), 0, 0);
  }
  for (const bool inWide : {true, false}) {
    const std::span<Index> storage = inWide ? store.scratchAs<Index>(wide) : store.scratchAs<Index>(narrow);
    std::vector<Index> expected(n);
    for (Index i = 0; i < n; ++i) expected[i] = store.get(id)[(i * 7 + 3) % n];  // 7 is prime to 1000
    for (Index i = 0; i < n; ++i) storage[i] = (i * 7 + 3) % n;
    store.permute({}, storage.first(n));
    EXPECT_TRUE(std::ranges::equal(store.get(id), expected)) << (inWide ? "wide" : "narrow");
    for (Index i = 0; i < n; ++i) ASSERT_EQ(store.get(x)[i].x, Real(expected[i])) << (inWide ? "wide" : "narrow");
  }
}

TEST(NeighborList, EqualsBruteForceOnRandomParticles) {
  std::mt19937 rng(7);
  const std::vector<Vec3> x = randomPoints(rng, 3000, 0.3f);
  const Real h = 0.04f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.3, 0.3, 0.3), h);
  const SortedSet s = sortByCell(grid, Box{{0, 0, 0}, {0.3, 0.3, 0.3}}, x);
  NeighborList list;
  list.build({}, grid, h, s.x.view(), s.x.view(), s.cellStart, true);
  const auto expected = bruteForce(x, h);
  EXPECT_EQ(fromList(list, s.id), expected);
  EXPECT_GT(expected.size(), 10000u);
  // Each list is in increasing index order (neighbours are visited in memory order).
  for (Index i = 0; i < list.size(); ++i) EXPECT_TRUE(std::is_sorted(list[i].begin(), list[i].end()));
}

TEST(NeighborList, FindsPairsAcrossCellFacesAndAtTheDomainEdges) {
  // A lattice whose points sit exactly on cell faces and on the domain's faces and corners.
  const Real h = 0.1f;
  std::vector<Vec3> x;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 2; ++k) x.push_back({Real(0.05 * i), Real(0.05 * j), Real(0.05 * k)});
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.5, 0.5, 0.1), h);
  // (The domain test is in double; 0.05f * 2 is a little above 0.1.)
  const SortedSet s = sortByCell(grid, Box{{0, 0, 0}, {0.5 + 1e-6, 0.5 + 1e-6, 0.1 + 1e-6}}, x);
  ASSERT_EQ(s.x.size(), x.size());
  NeighborList list;
  list.build({}, grid, Real(0.0999), s.x.view(), s.x.view(), s.cellStart, true);
  EXPECT_EQ(fromList(list, s.id), bruteForce(x, Real(0.0999)));
}

TEST(NeighborList, IsUnchangedBySortingAgain) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 0.2f);
  std::vector<Vec3> x(2000);
  for (Vec3& p : x) p = {u(rng), u(rng), u(rng)};
  const Real h = 0.03f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.2, 0.2, 0.2), h);
  const Box domain{{0, 0, 0}, {0.2, 0.2, 0.2}};
  const SortedSet once = sortByCell(grid, domain, x);
  std::vector<Vec3> sortedOnce;
  for (Index i = 0; i < once.x.size(); ++i) sortedOnce.push_back(once.x[i]);
  const SortedSet twice = sortByCell(grid, domain, sortedOnce);
  EXPECT_EQ(once.x.size(), twice.x.size());
  // Sorting sorted particles is the identity.
  for (Index i = 0; i < twice.id.size(); ++i) EXPECT_EQ(twice.id[i], i);
  NeighborList a;
  a.build({}, grid, h, once.x.view(), once.x.view(), once.cellStart, true);
  NeighborList b;
  std::vector<Index> ids(twice.id.size());
  for (Index i = 0; i < ids.size(); ++i) ids[i] = once.id[twice.id[i]];
  b.build({}, grid, h, twice.x.view(), twice.x.view(), twice.cellStart, true);
  EXPECT_EQ(fromList(a, once.id), fromList(b, ids));
}

TEST(NeighborList, QueriesAgainstADifferentSet) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 0.2f);
  std::vector<Vec3> targets(1500), query(500);
  for (Vec3& p : targets) p = {u(rng), u(rng), u(rng)};
  for (Vec3& p : query) p = {u(rng), u(rng), u(rng)};
  const Real h = 0.025f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.2, 0.2, 0.2), h);
  const SortedSet t = sortByCell(grid, Box{{0, 0, 0}, {0.2, 0.2, 0.2}}, targets);
  NeighborList list;
  list.build({}, grid, h, Vec3Columns(query).view(), t.x.view(), t.cellStart, false);
  for (Index i = 0; i < query.size(); ++i) {
    std::set<Index> expected, found;
    for (Index j = 0; j < targets.size(); ++j)
      if (squaredNorm(query[i] - targets[j]) < h * h) expected.insert(j);
    for (Index j : list[i]) found.insert(t.id[j]);
    EXPECT_EQ(found, expected) << "query " << i;
  }
}

// The hits of a scan, decoded from either encoding.
std::vector<Index> decodeHits(const std::vector<NeighborList::Entry>& out, Index hits, Index base, bool wide) {
  std::vector<Index> j(hits);
  for (Index k = 0; k < hits; ++k) {
    if (wide)
      std::memcpy(&j[k], out.data() + 2 * k, sizeof(Index));
    else
      j[k] = base + out[k];
  }
  return j;
}

TEST(NeighborList, VectorisedAndPortableScansAgreeInBothEncodings) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 0.05f);
  std::vector<Vec3> pts(300);
  for (Vec3& p : pts) p = {u(rng), u(rng), u(rng)};
  const Vec3Columns t(pts);
  CandidateBuffer buf;  // the same points as buffered candidates, with indices far apart
  for (Index k = 0; k < 300; ++k) {
    buf.x[k] = pts[k].x;
    buf.y[k] = pts[k].y;
    buf.z[k] = pts[k].z;
    buf.index[k] = 100000 + 1000 * k;
  }
  buf.count = 300;
  std::vector<NeighborList::Entry> a(800), b(800);
  const Real h2 = Real(0.02 * 0.02);
  for (const bool wide : {false, true}) {
    for (Index begin : {0u, 3u, 17u}) {
      for (Index end : {begin, begin + 1, begin + 15, begin + 16, begin + 33, Index(300)}) {
        const Index skip = begin + 5;
        const Index base = wide ? 0 : begin;
        const Index na = appendWithin(t.view(), begin, end, pts[10], h2, skip, {a.data(), base, wide});
        const Index nb = appendWithinPortable(t.view(), begin, end, pts[10], h2, skip, {b.data(), base, wide});
        ASSERT_EQ(na, nb) << begin << ".." << end;
        const std::vector<Index> hits = decodeHits(a, na, base, wide);
        EXPECT_EQ(hits, decodeHits(b, nb, base, wide));
        std::vector<Index> expected;
        for (Index j = begin; j < end; ++j)
          if (j != skip && squaredNorm(pts[10] - pts[j]) < h2) expected.push_back(j);
        EXPECT_EQ(hits, expected);
        if (!wide) continue;  // buffered candidates span more than 16 bits: wide only
        const Index ca = appendWithin(buf, begin, end, pts[10], h2, 100000 + 1000 * skip, {a.data(), 0, true});
        const Index cb = appendWithinPortable(buf, begin, end, pts[10], h2, 100000 + 1000 * skip, {b.data(), 0, true});
        ASSERT_EQ(ca, Index(expected.size()));
        ASSERT_EQ(cb, ca);
        const std::vector<Index> ha = decodeHits(a, ca, 0, true), hb = decodeHits(b, cb, 0, true);
        for (Index k = 0; k < ca; ++k) {
          EXPECT_EQ(ha[k], 100000 + 1000 * expected[k]);
          EXPECT_EQ(hb[k], ha[k]);
        }
      }
    }
  }
}

// The vectorised loops see every list, and past its end padding lanes of weight 0 whose
// index is valid.
void expectLanesMatchLists(const NeighborList& list, Index targets) {
  for (Index i = 0; i < list.size(); ++i) {
    std::vector<Index> real;
    Index padding = 0;
    forEachNeighborLane(list, i, [&](int, Index j, Real w) {
      ASSERT_LT(j, targets);
      if (w == Real(1))
        real.push_back(j);
      else
        ++padding;
    });
    ASSERT_TRUE(std::ranges::equal(real, list[i])) << "particle " << i;
    ASSERT_EQ((real.size() + padding) % kLanes, 0u);
    ASSERT_LT(padding, Index(kLanes));
  }
}

TEST(NeighborList, VectorisedLoopsPadTheLastGroupWithValidIndices) {
  const std::vector<Vec3> pts{{0.f, 0.f, 0.f}, {0.01f, 0.f, 0.f}, {0.5f, 0.5f, 0.5f}};
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(1, 1, 1), 0.1);
  const SortedSet s = sortByCell(grid, Box{{0, 0, 0}, {1, 1, 1}}, pts);
  NeighborList list;
  list.build({}, grid, Real(0.1), s.x.view(), s.x.view(), s.cellStart, true);
  ASSERT_EQ(list.pairCount(), 2u);
  expectLanesMatchLists(list, s.x.size());
}

// The packed loop visits exactly the neighbours of nonzero weight, once each and in the list's
// order, with their weights; the lanes past them have weight 0 and valid indices. Weights
// are zero on about 0, 30, 70 and 100 % of the particles, so groups are skipped whole, packed
// across groups and left partly full.
TEST(NeighborList, WeightedGroupsHoldExactlyTheNeighboursOfNonzeroWeight) {
  std::mt19937 rng(4);
  const std::vector<Vec3> x = randomPoints(rng, 2000, 0.2f);
  const Real h = 0.03f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.2, 0.2, 0.2), h);
  const SortedSet s = sortByCell(grid, Box{{0, 0, 0}, {0.2, 0.2, 0.2}}, x);
  NeighborList list;
  list.buildSorted({}, grid, h, s.x.view(), s.cellStart, s.x.view(), s.cellStart, true);
  const Index n = list.size();
  for (const double share : {0.0, 0.3, 0.7, 1.0}) {
    std::vector<Real> weight(n);
    std::bernoulli_distribution nonzero(share);
    for (Index j = 0; j < n; ++j) weight[j] = nonzero(rng) ? Real(j % 7 + 1) * Real(0.25) : Real(0);
    for (Index i = 0; i < n; ++i) {
      std::vector<Index> expected, seen;
      std::vector<Real> seenWeight;
      for (Index j : list[i])
        if (weight[j] != Real(0)) expected.push_back(j);
      auto weightOf = [&](Index j) { return weight[j]; };
      auto record = [&](const Index* js, const Real* ws) {
        for (int t = 0; t < kLanes; ++t) {
          ASSERT_LT(js[t], n);
          if (ws[t] != Real(0)) {
            seen.push_back(js[t]);
            seenWeight.push_back(ws[t]);
          }
        }
      };
      forEachWeightedNeighborGroup(list, i, weightOf, record);
      ASSERT_EQ(seen, expected) << "particle " << i << ", share " << share;
      for (std::size_t k = 0; k < seen.size(); ++k) ASSERT_EQ(seenWeight[k], weight[seen[k]]);
    }
  }
}

TEST(NeighborList, SortedBuildEqualsBruteForceIncludingOverfullNeighbourhoods) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.f, 0.3f), dense(0.14f, 0.16f);
  std::vector<Vec3> x(3000);
  for (Vec3& p : x) p = {u(rng), u(rng), u(rng)};
  // A cluster far denser than a fluid: its neighbourhoods overflow the candidate buffer.
  for (int k = 0; k < 1500; ++k) x.push_back({dense(rng), dense(rng), dense(rng)});
  const Real h = 0.04f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.3, 0.3, 0.3), h);
  const SortedSet s = sortByCell(grid, Box{{0, 0, 0}, {0.3, 0.3, 0.3}}, x);
  NeighborList list, two;
  buildSortedOnOneAndTwoThreads(list, two, grid, h, s, "overfull");
  EXPECT_EQ(fromList(list, s.id), bruteForce(x, h));
  for (Index i = 0; i < list.size(); ++i) EXPECT_TRUE(std::is_sorted(list[i].begin(), list[i].end()));
  for (Index i = 0; i < list.size(); ++i) ASSERT_EQ(list.first(i), two.first(i));
}

TEST(NeighborList, SortedBuildAgainstAnotherSortedSet) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(0.f, 0.2f);
  std::vector<Vec3> targets(1500), query(800);
  for (Vec3& p : targets) p = {u(rng), u(rng), u(rng)};
  for (Vec3& p : query) p = {u(rng), u(rng), u(rng)};
  const Real h = 0.025f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.2, 0.2, 0.2), h);
  const Box box{{0, 0, 0}, {0.2, 0.2, 0.2}};
  const SortedSet t = sortByCell(grid, box, targets), q = sortByCell(grid, box, query);
  NeighborList list;
  list.buildSorted({}, grid, h, q.x.view(), q.cellStart, t.x.view(), t.cellStart, false);
  for (Index i = 0; i < q.x.size(); ++i) {
    std::set<Index> expected, found;
    for (Index j = 0; j < targets.size(); ++j)
      if (squaredNorm(query[q.id[i]] - targets[j]) < h * h) expected.insert(j);
    for (Index j : list[i]) found.insert(t.id[j]);
    EXPECT_EQ(found, expected) << "query " << i;
  }
}

// A sorted build sizes each group's storage from the previous build: lists that grew
// (particles crowding together), shrank or vanished must still come out exact, with valid
// indices after every list.
TEST(NeighborList, SortedRebuildsStayExactAsTheParticlesMove) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(0.f, 0.3f);
  const Real h = 0.03f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(0.3, 0.3, 0.3), h);
  const Box box{{0, 0, 0}, {0.3, 0.3, 0.3}};
  std::vector<Vec3> x(4000);
  for (Vec3& p : x) p = {u(rng), u(rng), u(rng)};
  NeighborList list, two;
  for (int round = 0; round < 4; ++round) {
    if (round == 1)  // a third of the particles crowd into a corner: their groups overflow
      for (std::size_t k = 0; k < x.size(); k += 3) x[k] = x[k] * Real(0.3);
    if (round == 2) x.resize(1500);  // fewer particles than the storage has held
    if (round == 3)
      for (Vec3& p : x) p = {u(rng), u(rng), u(rng)};
    const SortedSet s = sortByCell(grid, box, x);
    buildSortedOnOneAndTwoThreads(list, two, grid, h, s, "round " + std::to_string(round));
    const auto expected = bruteForce(x, h);
    ASSERT_EQ(fromList(list, s.id), expected) << "round " << round;
    EXPECT_EQ(list.pairCount(), expected.size()) << "round " << round;  // no pair twice
    expectLanesMatchLists(list, s.x.size());
  }
}

// A thin, wide slab: a layer of cells holds some 33,000 particles, so the neighbourhoods of
// the middle layer span more than 16 bits of index (wide lists) and those of the outer layers
// do not. Both encodings must come out exact, from both builds, for any thread count and
// through a rebuild.
TEST(NeighborList, ListsSpanningMoreThanSixteenBitsAreWideAndExact) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(0.f, 1.8f), w(0.f, 0.03f);
  const Real h = 0.01f;
  const UniformGrid grid(Vec3d(0, 0, 0), Vec3d(1.8, 1.8, 0.03), h);
  const Box box{{0, 0, 0}, {1.8, 1.8, 0.03}};
  std::vector<Vec3> x(100000);
  for (Vec3& p : x) p = {u(rng), u(rng), w(rng)};
  NeighborList sorted, two;
  for (int round = 0; round < 2; ++round) {
    if (round == 1)  // move every particle a little: the regions of the last build are reused
      for (Vec3& p : x) p = {std::min(p.x * Real(1.01), Real(1.8)), p.y, p.z};
    const SortedSet s = sortByCell(grid, box, x);
    buildSortedOnOneAndTwoThreads(sorted, two, grid, h, s, "round " + std::to_string(round));
    NeighborList rows;
    rows.build({}, grid, h, s.x.view(), s.x.view(), s.cellStart, true);
    EXPECT_GT(sorted.wideCount(), 10000u) << "round " << round;
    EXPECT_LT(sorted.wideCount(), sorted.size() - 10000u) << "round " << round;
    EXPECT_GT(rows.wideCount(), 10000u);
    expectSameLists(sorted, rows, "rows, round " + std::to_string(round));
    expectLanesMatchLists(sorted, s.x.size());
    expectLanesMatchLists(rows, s.x.size());
    // Against all targets, for some particles of each kind (pairs within rounding of h aside).
    for (Index i = 0; i < s.x.size(); i += 499) {
      const std::set<Index> found(sorted[i].begin(), sorted[i].end());
      for (Index j = 0; j < s.x.size(); ++j) {
        const Real r2 = squaredNorm(s.x[i] - s.x[j]);
        if (j == i || std::abs(r2 - h * h) < Real(1e-5) * h * h) continue;
        ASSERT_EQ(found.count(j), r2 < h * h ? 1u : 0u) << "particle " << i << ", neighbour " << j;
      }
    }
    EXPECT_GT(sorted.pairCount(), 300000u);
  }
}

// The per-step buffers grow to what is asked plus the stated spare, not by doubling, and a
// growth that keeps the contents keeps them.
TEST(Storage, GrowsToTheRequestWithItsSpareOnly) {
  std::vector<Index> v;
  growDiscarding(v, 1000);
  EXPECT_EQ(v.size(), 1125u);
  EXPECT_EQ(v.capacity(), 1125u);
  growDiscarding(v, 1100);  // fits: nothing happens
  EXPECT_EQ(v.capacity(), 1125u);
  growDiscarding(v, 3200, 32);
  EXPECT_EQ(v.capacity(), 3300u);
  for (Index i = 0; i < 3300; ++i) v[i] = i;
  growKeeping(v, 4000);
  EXPECT_EQ(v.capacity(), 4500u);
  for (Index i = 0; i < 3300; ++i) ASSERT_EQ(v[i], i);
}

// The record and Vec3 reads of the solves' pair loops give what reading the values one by one
// gives, for every lane, the last particle included (whose Vec3 a 16-byte load would read past).
TEST(NeighborLanes, RecordAndVec3ReadsGiveEachLanesValues) {
  constexpr Index n = 13;
  std::vector<Real> records(4 * n);
  std::vector<Vec3> v(n);
  for (Index i = 0; i < n; ++i) {
    for (int c = 0; c < 4; ++c) records[4 * i + c] = Real(10 * i + c);
    v[i] = Vec3(Real(i), Real(-1.0 * i), Real(0.5 * i));
  }
  const Index js[kLanes] = {n - 1, 0, 5, n - 1, 7, 2, 11, 3};
  Real a[kLanes], b[kLanes], c[kLanes], d[kLanes];
  gatherRecords(records.data(), js, a, b, c, d);
  for (int t = 0; t < kLanes; ++t) {
    EXPECT_EQ(a[t], records[4 * js[t]]) << t;
    EXPECT_EQ(b[t], records[4 * js[t] + 1]) << t;
    EXPECT_EQ(c[t], records[4 * js[t] + 2]) << t;
    EXPECT_EQ(d[t], records[4 * js[t] + 3]) << t;
  }
  // The Vec3 span ends at its last element (a copy of exactly n), so that a read past it shows
  // under the sanitizers.
  const std::unique_ptr<Vec3[]> exact(new Vec3[n]);
  std::copy(v.begin(), v.end(), exact.get());
  gatherVec3(std::span<const Vec3>(exact.get(), n), js, a, b, c);
  for (int t = 0; t < kLanes; ++t) {
    EXPECT_EQ(a[t], v[js[t]].x) << t;
    EXPECT_EQ(b[t], v[js[t]].y) << t;
    EXPECT_EQ(c[t], v[js[t]].z) << t;
  }
}
