// Sparse ops against the dense conv3d / conv_transpose3d / max_pool3d on random sparse inputs (float64, equal on the
// active sites), central finite differences in double for every op, and 1-vs-2-thread bit identity.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <random>

#include "nn/conv.h"
#include "nn/sparse_conv.h"
#include "nn/sparse_tensor.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/op_check.h"

namespace {

using sfa::DType;
using sfa::Tensor;
using sfa::nn::SparseLevel;
using sfa::nn::SparseTensor;
using Level = std::shared_ptr<const SparseLevel>;

sfa::Tensor rnd(const sfa::Shape& s, unsigned seed, sfa::DType dt = sfa::DType::F64) {
  return sfa::testing::uniform_tensor(s, seed, dt);
}

Level random_level(int64_t N, int64_t D, int64_t H, int64_t W, double occupancy, unsigned seed) {
  std::mt19937 g(seed);
  std::bernoulli_distribution on(occupancy);
  Tensor mask = Tensor::zeros({N, D, H, W});
  for (int64_t n = 0; n < mask.numel(); ++n) mask.data<float>()[n] = on(g) ? 1.f : 0.f;
  return SparseLevel::from_mask(mask);
}

// Max |a − b| over the rows of sparse features a [m, C] and the same sites of dense b [N, C, D, H, W].
double max_diff_at_sites(const Tensor& rows, const Level& level, const Tensor& dense) {
  const Tensor d = sfa::nn::to_sparse(dense.detach(), level).features;
  double e = 0;
  for (int64_t n = 0; n < rows.numel(); ++n)
    e = std::max(e, std::abs(rows.data<double>()[n] - d.data<double>()[n]));
  return e;
}

TEST(SparseConv, SubmanifoldEqualsDenseOnActiveSites) {
  const Level level = random_level(2, 5, 6, 7, 0.3, 1);
  const Tensor f = rnd({level->rows(), 3}, 2), w = rnd({4, 3, 3, 3, 3}, 3), b = rnd({4}, 4);
  const SparseTensor x{level, f};
  const Tensor y = sfa::nn::submanifold_conv3d(x, sfa::nn::to_sparse_weight(w, false), b, 3).features;
  const Tensor dense = sfa::nn::conv3d(sfa::nn::to_dense(x), w, b, 1, 1);
  EXPECT_LT(max_diff_at_sites(y, level, dense), 1e-13);
}

TEST(SparseConv, StridedEqualsDenseAtCoarseSites) {
  const Level level = random_level(2, 6, 4, 8, 0.25, 5);
  const Tensor f = rnd({level->rows(), 3}, 6), w = rnd({5, 3, 2, 2, 2}, 7), b = rnd({5}, 8);
  const SparseTensor x{level, f};
  const SparseTensor y = sfa::nn::sparse_strided_conv3d(x, sfa::nn::to_sparse_weight(w, false), b);
  ASSERT_EQ(y.level, level->coarser());
  const Tensor dense = sfa::nn::conv3d(sfa::nn::to_dense(x), w, b, 2, 0);
  EXPECT_LT(max_diff_at_sites(y.features, y.level, dense), 1e-13);
}

TEST(SparseConv, TransposedEqualsDenseAtFineSites) {
  const Level fine = random_level(2, 6, 4, 8, 0.25, 9);
  const Level coarse = fine->coarser();
  const Tensor f = rnd({coarse->rows(), 4}, 10), w = rnd({4, 3, 2, 2, 2}, 11), b = rnd({3}, 12);
  const SparseTensor x{coarse, f};
  const SparseTensor y = sfa::nn::sparse_conv_transpose3d(x, fine, sfa::nn::to_sparse_weight(w, true), b);
  ASSERT_EQ(y.level, fine);
  const Tensor dense = sfa::nn::conv_transpose3d(sfa::nn::to_dense(x), w, b, 2, 0, 0);
  EXPECT_LT(max_diff_at_sites(y.features, fine, dense), 1e-13);
}

TEST(SparseConv, MaxPoolOfAFullGridEqualsDense) {
  const Tensor all = Tensor::ones({2, 4, 6, 2});
  const Level level = SparseLevel::from_mask(all);
  const Tensor dense = rnd({2, 3, 4, 6, 2}, 13);
  const SparseTensor y = sfa::nn::sparse_max_pool3d(sfa::nn::to_sparse(dense, level));
  const Tensor want = sfa::nn::max_pool3d(dense, 2, 2);
  EXPECT_EQ(max_diff_at_sites(y.features, y.level, want), 0.0);
  EXPECT_EQ(y.level->rows(), 2 * 2 * 3 * 1);
}

TEST(SparseConv, MaxPoolIgnoresInactiveChildren) {
  // One window with two active children holding −2 and −1: the maximum is −1, not the dense zero.
  const Level level = std::make_shared<SparseLevel>(sfa::nn::SiteGrid{1, 2, 2, 2}, std::vector<int64_t>{1, 6});
  const Tensor f = Tensor::from_vector<double>({-2, -1}, {2, 1});
  const SparseTensor y = sfa::nn::sparse_max_pool3d({level, f});
  EXPECT_EQ(y.features.to_vector<double>(), (std::vector<double>{-1}));
}

// --- finite differences (double) ---

TEST(SparseConvGrad, Submanifold) {
  const Level level = random_level(2, 4, 4, 5, 0.35, 20);
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) { return sfa::nn::submanifold_conv3d({level, in[0]}, in[1], in[2], 3).features; },
      {rnd({level->rows(), 2}, 21), rnd({27, 2, 3}, 22), rnd({3}, 23)});
}

TEST(SparseConvGrad, StridedAndTransposed) {
  const Level fine = random_level(2, 4, 4, 6, 0.35, 24);
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) { return sfa::nn::sparse_strided_conv3d({fine, in[0]}, in[1], in[2]).features; },
      {rnd({fine->rows(), 2}, 25), rnd({8, 2, 3}, 26), rnd({3}, 27)});
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) {
        return sfa::nn::sparse_conv_transpose3d({fine->coarser(), in[0]}, fine, in[1], in[2]).features;
      },
      {rnd({fine->coarser()->rows(), 3}, 28), rnd({8, 3, 2}, 29), rnd({2}, 30)});
}

TEST(SparseConvGrad, MaxPoolDenseConversionUnion) {
  const Level level = random_level(2, 4, 4, 4, 0.4, 31);
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) { return sfa::nn::sparse_max_pool3d({level, in[0]}).features; },
      {rnd({level->rows(), 3}, 32)});
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) { return sfa::nn::to_sparse(in[0], level).features; },
      {rnd({2, 3, 4, 4, 4}, 33)});
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) { return sfa::nn::to_dense({level, in[0]}); }, {rnd({level->rows(), 3}, 34)});
  const Level other = random_level(2, 4, 4, 4, 0.4, 35);
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) { return sfa::nn::sparse_union({level, in[0]}, {other, in[1]}).features; },
      {rnd({level->rows(), 2}, 36), rnd({other->rows(), 3}, 37)});
}

TEST(SparseTensorOps, UnionPlacesBothSides) {
  const sfa::nn::SiteGrid g{1, 1, 1, 4};
  const Level a = std::make_shared<SparseLevel>(g, std::vector<int64_t>{0, 2});
  const Level b = std::make_shared<SparseLevel>(g, std::vector<int64_t>{2, 3});
  const SparseTensor u = sfa::nn::sparse_union({a, Tensor::from_vector<double>({1, 2}, {2, 1})},
                                               {b, Tensor::from_vector<double>({3, 4}, {2, 1})});
  EXPECT_EQ(u.level->keys(), (std::vector<int64_t>{0, 2, 3}));
  EXPECT_EQ(u.features.to_vector<double>(), (std::vector<double>{1, 0, 2, 3, 0, 4}));
}

TEST(SparseConv, ErrorsNameTheLayer) {
  const Level level = random_level(1, 4, 4, 4, 0.5, 40);
  const SparseTensor x{level, rnd({level->rows(), 3}, 41, DType::F32)};
  try {
    sfa::nn::submanifold_conv3d(x, Tensor::zeros({27, 4, 8}), Tensor(), 3, "SparseConv3d(enc.0)");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SparseConv3d(enc.0): weight must be [27, 3, out]"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sfa::nn::sparse_conv_transpose3d(x, level, Tensor::zeros({8, 3, 2}), Tensor()), std::invalid_argument);
}

TEST(SparseConv, ThreadCountBitIdentity) {
  const Level level = random_level(2, 24, 24, 24, 0.15, 50);
  const Tensor f0 = rnd({level->rows(), 16}, 51, DType::F32), w0 = rnd({27, 16, 16}, 52, DType::F32);
  const Tensor t0 = rnd({8, 16, 16}, 53, DType::F32);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Tensor f = f0.clone().detach().set_requires_grad(true), w = w0.clone().detach().set_requires_grad(true);
    Tensor t = t0.clone().detach().set_requires_grad(true);
    const SparseTensor h = sfa::nn::submanifold_conv3d({level, f}, w, Tensor(), 3);
    const SparseTensor c = sfa::nn::sparse_max_pool3d(h);
    const SparseTensor y = sfa::nn::sparse_conv_transpose3d(c, level, t, Tensor());
    sfa::sum(sfa::mul(y.features, y.features)).backward();
    return std::vector<std::vector<float>>{y.features.to_vector<float>(), f.grad().to_vector<float>(),
                                           w.grad().to_vector<float>(), t.grad().to_vector<float>()};
  };
  const int keep = omp_get_max_threads();
  const auto one = run(1), two = run(2);
  omp_set_num_threads(keep);
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], two[i]) << "output " << i;
}

}  // namespace
