// Site creation of the generative decoder (nn/sparse_generative.h, SparseLevel::refine): hand cases for the created
// sites, their targets and parents, the transposed conv onto created sites against the dense ConvTranspose3d
// (float64), and its finite differences in double.
#include <gtest/gtest.h>

#include <random>

#include "nn/conv.h"
#include "nn/sparse_conv.h"
#include "nn/sparse_generative.h"
#include "nn/sparse_tensor.h"
#include "tensor/ops.h"
#include "tests/common/op_check.h"

namespace {

using sfa::DType;
using sfa::Tensor;
using sfa::nn::SiteGrid;
using sfa::nn::SparseLevel;
using Level = std::shared_ptr<const SparseLevel>;

sfa::Tensor rnd(const sfa::Shape& s, unsigned seed, sfa::DType dt = sfa::DType::F64) {
  return sfa::testing::uniform_tensor(s, seed, dt);
}

// Coarse grid 1×1×1×3 with sites at k = 0, 1 (not 2); fine grid 1×2×2×6, key (i·2 + j)·6 + k.
const SiteGrid kCoarse{1, 1, 1, 3}, kFine{1, 2, 2, 6};
Level coarse_sites() { return std::make_shared<SparseLevel>(kCoarse, std::vector<int64_t>{0, 1}); }

Tensor hand_logits() {
  Tensor z = Tensor::full({2, 8}, -1.0, DType::F64);
  z.data<double>()[0 * 8 + 7] = 0.5;  // coarse k = 0, octant (1, 1, 1): fine (1, 1, 1) = key 19
  z.data<double>()[1 * 8 + 2] = 2.0;  // coarse k = 1, octant (0, 1, 0): fine (0, 1, 2) = key 8
  return z;
}

TEST(GrowSites, HandCase) {
  const Level coarse = coarse_sites();
  const SparseLevel keep(kFine, {0});  // an encoder site: fine (0, 0, 0)
  const Level grown = sfa::nn::grow_sites(coarse, hand_logits(), keep);
  EXPECT_EQ(grown->keys(), (std::vector<int64_t>{0, 8, 19}));
  EXPECT_EQ(grown->coarser(), coarse);  // created under coarse, not a fresh downsampling
  // The guide adds key 3 (fine (0, 0, 3), parent coarse k = 1) but not 5 (parent k = 2 is no coarse site).
  const std::vector<int64_t> guide{3, 5};
  const Level taught = sfa::nn::grow_sites(coarse, hand_logits(), keep, &guide);
  EXPECT_EQ(taught->keys(), (std::vector<int64_t>{0, 3, 8, 19}));
  // Each fine row paired with its parent's row under the tap of its octant.
  const sfa::nn::KernelMap& m = taught->down_map();
  std::vector<std::pair<int64_t, std::pair<int32_t, int32_t>>> pairs;
  for (int64_t t = 0; t < 8; ++t)
    for (int64_t p = m.begin[t]; p < m.begin[t + 1]; ++p) pairs.push_back({t, {m.in[p], m.out[p]}});
  using P = std::vector<std::pair<int64_t, std::pair<int32_t, int32_t>>>;
  EXPECT_EQ(pairs, (P{{0, {0, 0}}, {1, {1, 1}}, {2, {2, 1}}, {7, {3, 0}}}));
  EXPECT_EQ(m.out_rows, 2);
  EXPECT_EQ(m.in_rows, 4);
}

TEST(GrowSites, KeptSiteWithoutParentIsAnError) {
  const SparseLevel keep(kFine, {4});  // fine (0, 0, 4): parent k = 2, no coarse site
  EXPECT_THROW(sfa::nn::grow_sites(coarse_sites(), hand_logits(), keep), std::invalid_argument);
  const SparseLevel wrong_grid(SiteGrid{1, 2, 2, 8}, {0});
  EXPECT_THROW(sfa::nn::grow_sites(coarse_sites(), hand_logits(), wrong_grid), std::invalid_argument);
  EXPECT_THROW(sfa::nn::grow_sites(coarse_sites(), Tensor::zeros({2, 4}), SparseLevel(kFine, {0})),
               std::invalid_argument);
}

TEST(GrowSites, ChildOccupancyAndParents) {
  const Level coarse = coarse_sites();
  const Tensor t = sfa::nn::child_occupancy(*coarse, kFine, {3, 5, 19}, DType::F64);
  std::vector<double> want(16, 0.0);
  want[0 * 8 + 7] = 1;  // 19: coarse k = 0, octant 7
  want[1 * 8 + 1] = 1;  // 3: coarse k = 1, octant (0, 0, 1); 5 has no coarse site
  EXPECT_EQ(t.to_vector<double>(), want);
  EXPECT_EQ(sfa::nn::parent_keys({0, 3, 8, 19, 5}, kFine), (std::vector<int64_t>{0, 1, 2}));
  // Creatable: every child but the kept site (0, 0, 0) = octant 0 of coarse k = 0.
  std::vector<double> creatable(16, 1.0);
  creatable[0] = 0;
  EXPECT_EQ(sfa::nn::creatable_children(*coarse, SparseLevel(kFine, {0}), DType::F64).to_vector<double>(), creatable);
  // A fine grid of odd extent: the children past its end cannot be created.
  const auto odd = std::make_shared<SparseLevel>(SiteGrid{1, 1, 1, 1}, std::vector<int64_t>{0});
  EXPECT_EQ(sfa::nn::creatable_children(*odd, SparseLevel(SiteGrid{1, 1, 2, 1}, {}), DType::F64).to_vector<double>(),
            (std::vector<double>{1, 0, 1, 0, 0, 0, 0, 0}));
}

// A random coarse level, random logits, and the level they grow (with a few random encoder sites kept).
struct Grown {
  Level coarse, fine;
};
Grown random_grown(unsigned seed) {
  std::mt19937 g(seed);
  std::bernoulli_distribution on(0.4);
  const SiteGrid cg{2, 3, 2, 3}, fg{2, 6, 4, 6};
  std::vector<int64_t> ck;
  for (int64_t k = 0; k < cg.cells(); ++k)
    if (on(g)) ck.push_back(k);
  const Level coarse = std::make_shared<SparseLevel>(cg, ck);
  const Tensor z = rnd({coarse->rows(), 8}, seed + 1);
  std::vector<int64_t> keep;  // children in octant 0 of every other coarse site
  for (size_t r = 0; r < ck.size(); r += 2) {
    const int64_t k = ck[r] % cg.w, j = ck[r] / cg.w % cg.h, i = ck[r] / (cg.w * cg.h) % cg.d, b = ck[r] / (cg.w * cg.h * cg.d);
    keep.push_back(((b * fg.d + 2 * i) * fg.h + 2 * j) * fg.w + 2 * k);
  }
  return {coarse, sfa::nn::grow_sites(coarse, z, SparseLevel(fg, keep))};
}

TEST(GrowSites, TransposedConvOntoCreatedSitesEqualsDense) {
  const Grown l = random_grown(60);
  ASSERT_GT(l.fine->rows(), l.coarse->rows());
  const Tensor f = rnd({l.coarse->rows(), 4}, 61), w = rnd({4, 3, 2, 2, 2}, 62), b = rnd({3}, 63);
  const sfa::nn::SparseTensor y =
      sfa::nn::sparse_conv_transpose3d({l.coarse, f}, l.fine, sfa::nn::to_sparse_weight(w, true), b);
  ASSERT_EQ(y.level, l.fine);
  const Tensor dense = sfa::nn::conv_transpose3d(sfa::nn::to_dense({l.coarse, f}), w, b, 2, 0, 0);
  const Tensor at = sfa::nn::to_sparse(dense, l.fine).features;
  EXPECT_LT(sfa::testing::max_rel_error(y.features, at), 1e-13);
}

TEST(GrowSitesGrad, TransposedConvOntoCreatedSites) {
  const Grown l = random_grown(70);
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) {
        return sfa::nn::sparse_conv_transpose3d({l.coarse, in[0]}, l.fine, in[1], in[2]).features;
      },
      {rnd({l.coarse->rows(), 3}, 71), rnd({8, 3, 2}, 72), rnd({2}, 73)});
}

}  // namespace
