// The paper's rapid mixing (Fig. 8, scenes/fast_mixing*_small.json): stirring with a moving
// glass plate mixes two blocks measurably faster than leaving them alone.

#include <gtest/gtest.h>

#include <algorithm>

#include "experiments/mixing.hpp"
#include "test_support.hpp"

using namespace mixsph;

TEST(Mixing, StirringMixesTheBlocksFaster) {
  const double end = 1.2;
  const MixingHistory still = measureMixing(test::sourceDir() + "/scenes/fast_mixing_small.json", end);
  const MixingHistory stirred = measureMixing(test::sourceDir() + "/scenes/fast_mixing_stirred_small.json", end);
  ASSERT_EQ(still.time.size(), stirred.time.size());
  // Two pure blocks of equal volume: the variance of the light fraction starts at 1/4.
  EXPECT_NEAR(still.variance.front(), 0.25, 1e-3);
  EXPECT_EQ(stirred.variance.front(), still.variance.front());
  const double a = still.variance.back() / still.variance.front(), b = stirred.variance.back() / stirred.variance.front();
  RecordProperty("unmixed_still", std::to_string(a));
  RecordProperty("unmixed_stirred", std::to_string(b));
  // The plate reaches the fluid after about half a second; from then on the stirred run is
  // the more mixed one, and by the end by a margin.
  for (std::size_t f = 0; f < still.time.size(); ++f) {
    if (still.time[f] <= 0.8) continue;
    EXPECT_LT(stirred.variance[f], still.variance[f]) << "t = " << still.time[f];
  }
  EXPECT_LT(b, a - 0.05);
}
