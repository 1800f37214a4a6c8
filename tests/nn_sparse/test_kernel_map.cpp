// Kernel maps and site levels on hand-worked cases (nn/kernel_map.h, nn/sparse_tensor.h).
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "nn/kernel_map.h"
#include "nn/sparse_tensor.h"

namespace {

using sfa::nn::KernelMap;
using sfa::nn::SiteGrid;
using Pairs = std::vector<std::pair<int32_t, int32_t>>;

Pairs tap_pairs(const KernelMap& m, int64_t t) {
  Pairs p;
  for (int64_t n = m.begin[t]; n < m.begin[t + 1]; ++n) p.emplace_back(m.in[n], m.out[n]);
  return p;
}

// Grid 1×1×3×3, sites (j, k) = (0,0) row 0, (0,1) row 1, (1,1) row 2 (keys 0, 1, 4).
TEST(KernelMap, SubmanifoldHandCase) {
  const SiteGrid g{1, 1, 3, 3};
  const KernelMap m = sfa::nn::submanifold_map({0, 1, 4}, g, 3);
  ASSERT_EQ(m.taps, 27);
  EXPECT_EQ(m.identity_tap, 13);
  EXPECT_EQ(m.begin.back(), 9);  // 3 centre pairs + 3 neighbour pairs each way
  EXPECT_EQ(tap_pairs(m, 13), (Pairs{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_EQ(tap_pairs(m, 14), (Pairs{{1, 0}}));  // dw = +1: row 0 reads (0, 1)
  EXPECT_EQ(tap_pairs(m, 12), (Pairs{{0, 1}}));  // dw = -1
  EXPECT_EQ(tap_pairs(m, 16), (Pairs{{2, 1}}));  // dh = +1
  EXPECT_EQ(tap_pairs(m, 10), (Pairs{{1, 2}}));  // dh = -1
  EXPECT_EQ(tap_pairs(m, 17), (Pairs{{2, 0}}));  // dh = dw = +1
  EXPECT_EQ(tap_pairs(m, 9), (Pairs{{0, 2}}));   // dh = dw = -1
  for (int64_t t : {0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 15, 18, 26}) EXPECT_TRUE(tap_pairs(m, t).empty()) << t;
}

// Grid 1×2×2×4, sites (i, j, k) = (0,0,0), (0,0,3), (1,1,1) (keys 0, 3, 13) → coarse grid 1×1×1×2.
TEST(KernelMap, DownsampleHandCase) {
  const auto level = sfa::nn::downsample_level({0, 3, 13}, SiteGrid{1, 2, 2, 4});
  EXPECT_TRUE((level.grid == SiteGrid{1, 1, 1, 2}));
  EXPECT_EQ(level.keys, (std::vector<int64_t>{0, 1}));
  const KernelMap& m = level.map;
  EXPECT_EQ(m.in_rows, 3);
  EXPECT_EQ(m.out_rows, 2);
  EXPECT_EQ(tap_pairs(m, 0), (Pairs{{0, 0}}));
  EXPECT_EQ(tap_pairs(m, 1), (Pairs{{1, 1}}));  // (0,0,3): k odd
  EXPECT_EQ(tap_pairs(m, 7), (Pairs{{2, 0}}));  // (1,1,1)
  for (int64_t t = 2; t < 7; ++t) EXPECT_TRUE(tap_pairs(m, t).empty());
}

TEST(KernelMap, BatchesNeverConnect) {
  // Two samples of a 1×1×2 grid, both sites active: neighbours along k inside a sample only.
  const KernelMap m = sfa::nn::submanifold_map({0, 1, 2, 3}, SiteGrid{2, 1, 1, 2}, 3);
  EXPECT_EQ(tap_pairs(m, 14), (Pairs{{1, 0}, {3, 2}}));
  EXPECT_EQ(tap_pairs(m, 12), (Pairs{{0, 1}, {2, 3}}));
}

TEST(KernelMap, HashLookupEqualsDenseGrid) {
  // A grid too large for the dense index (2^25 cells) takes the binary search; same pairs as a small grid.
  const std::vector<int64_t> small_keys{0, 1, 5, 6, 24};
  const KernelMap a = sfa::nn::submanifold_map(small_keys, SiteGrid{1, 1, 5, 5}, 3);
  std::vector<int64_t> big_keys;
  for (int64_t k : small_keys) big_keys.push_back((k / 5) * 8192 + k % 5);
  const KernelMap b = sfa::nn::submanifold_map(big_keys, SiteGrid{1, 4096, 5, 8192}, 3);
  EXPECT_EQ(a.begin, b.begin);
  EXPECT_EQ(a.in, b.in);
  EXPECT_EQ(a.out, b.out);
}

TEST(SparseLevel, FromMaskCoordsAndCache) {
  sfa::Tensor mask = sfa::Tensor::zeros({2, 1, 2, 2, 2});
  mask.data<float>()[3] = 1;      // b 0, (0, 1, 1)
  mask.data<float>()[8 + 4] = 1;  // b 1, (1, 0, 0)
  const auto level = sfa::nn::SparseLevel::from_mask(mask);
  ASSERT_EQ(level->rows(), 2);
  EXPECT_EQ(level->coords().to_vector<int64_t>(), (std::vector<int64_t>{0, 0, 1, 1, 1, 1, 0, 0}));
  EXPECT_EQ(&level->submanifold(3), &level->submanifold(3));
  EXPECT_EQ(level->coarser().get(), level->coarser().get());
  EXPECT_EQ(level->coarser()->rows(), 2);
  EXPECT_EQ(level->coarser()->stride(), 2);
  EXPECT_THROW(sfa::nn::SparseLevel(SiteGrid{1, 2, 2, 2}, {3, 1}), std::invalid_argument);
  EXPECT_THROW(sfa::nn::SparseLevel(SiteGrid{1, 2, 2, 2}, {8}), std::invalid_argument);
}

// The kernels find a block of rows' pairs by binary search (nn/kernels/sparse_conv.cpp): every tap's pairs must be
// sorted by both rows, in the submanifold, the downsampling and a created level's maps (SparseLevel::refine).
TEST(KernelMap, PairsSortedByBothRowsInEveryTap) {
  std::mt19937 g(80);
  std::bernoulli_distribution on(0.3);
  const SiteGrid grid{2, 6, 5, 8};
  std::vector<int64_t> keys, all;
  for (int64_t k = 0; k < grid.cells(); ++k) {
    if (on(g)) keys.push_back(k);
    all.push_back(k);
  }
  const auto level = std::make_shared<const sfa::nn::SparseLevel>(grid, keys);
  const auto full_coarse = sfa::nn::SparseLevel::from_mask(sfa::Tensor::ones({2, 3, 3, 4}));
  const auto created = sfa::nn::SparseLevel::refine(full_coarse, grid, all);  // every child of every coarse site
  ASSERT_EQ(created->coarser(), full_coarse);
  for (const KernelMap* m : {&level->submanifold(3), &level->down_map(), &created->down_map()})
    for (int64_t t = 0; t < m->taps; ++t)
      for (int64_t p = m->begin[t] + 1; p < m->begin[t + 1]; ++p) {
        ASSERT_LT(m->in[p - 1], m->in[p]);
        ASSERT_LT(m->out[p - 1], m->out[p]);
      }
}

}  // namespace
