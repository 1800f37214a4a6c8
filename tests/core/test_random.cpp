// core/random.h: the engines, the distributions and the seed derivations. The golden values were printed by the
// implementations these replaced (nn::Rng, datagen's and train's derive_seed, procedural::object_engine_seed), so
// every seed keeps naming the same objects, episodes, weights and sample orders.
#include <gtest/gtest.h>

#include <cmath>

#include "core/random.h"

namespace sfa::core {
namespace {

TEST(SplitMix64Rng, MatchesTheEarlierGenerator) {
  Rng rng(42);
  EXPECT_EQ(rng.next_u64(), 13679457532755275413ull);
  EXPECT_EQ(rng.next_u64(), 2949826092126892291ull);
  EXPECT_EQ(rng.normal(), -0.45084987571886009);
}

TEST(SplitMix64Rng, RandintStaysInRangeAndZeroForEmpty) {
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const int64_t k = rng.randint(7);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 7);
  }
  EXPECT_EQ(rng.randint(0), 0);
}

TEST(SeedDerivation, MatchesTheEarlierDerivations) {
  EXPECT_EQ(derive_seed(7, 3), 7758145696617331093ull);
  EXPECT_EQ(derive_seed(0, 0), 12035550249420947055ull);
  EXPECT_EQ(combine_seed(3, 4), 160404932867003102ull);
  EXPECT_EQ(combine_seed(3, 1, 2, 5), 15136026199300037181ull);
  EXPECT_EQ(named_seed("Safe", 3), 16270456185789179925ull);
}

TEST(Mt19937Rng, RawBitsAreTheStandardMt19937_64Sequence) {
  // The C++ standard fixes the 10000th output of a default-seeded mt19937_64: 9981545732273789042.
  Mt19937Rng rng(5489);
  uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = rng.next_u64();
  EXPECT_EQ(x, 9981545732273789042ull);
}

TEST(Mt19937Rng, UniformUsesTheTop53Bits) {
  Mt19937Rng rng(5489);
  // First output of default-seeded mt19937_64 is 14514284786278117030.
  EXPECT_EQ(rng.uniform(), (double)(14514284786278117030ull >> 11) / 9007199254740992.0);
  Mt19937Rng a(7), b(7);
  for (int i = 0; i < 100; ++i) {
    const double u = a.uniform(2.0, 3.0);
    EXPECT_EQ(u, b.uniform(2.0, 3.0));
    EXPECT_GE(u, 2.0);
    EXPECT_LT(u, 3.0);
  }
}

TEST(Mt19937Rng, UniformIntCoversTheInclusiveRangeEvenly) {
  Mt19937Rng rng(11);
  int counts[3] = {0, 0, 0};
  const int n = 30000;
  for (int i = 0; i < n; ++i) {
    const int k = rng.uniform_int(4, 6);
    ASSERT_GE(k, 4);
    ASSERT_LE(k, 6);
    ++counts[k - 4];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 3.0, 0.03 * n / 3.0);  // ~9 standard deviations
  EXPECT_EQ(rng.uniform_int(5, 5), 5);
  EXPECT_THROW(rng.uniform_int(3, 2), std::invalid_argument);
}

TEST(SeedDerivation, NamedSeedDependsOnNameAndSeed) {
  EXPECT_EQ(named_seed("Safe", 3), named_seed("Safe", 3));
  EXPECT_NE(named_seed("Safe", 3), named_seed("Safe", 4));
  EXPECT_NE(named_seed("Safe", 3), named_seed("Microwave", 3));
}

}  // namespace
}  // namespace sfa::core
