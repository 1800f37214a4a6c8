// Every loss against PyTorch through the shared harness (float32 forward + input gradients vs PyTorch 1.13,
// float64 gradients vs central differences; tolerance: |a − b| ≤ 1e-5·(1 + |b|) vs PyTorch, 1e-6 vs differences).
// Fixtures: tests/data/nn_core_losses.txt from tests/fixtures/make_nn_core_fixtures.py.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include "nn/init.h"
#include "nn/loss.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/op_check.h"

using namespace sfa;
using namespace sfa::nn;
using sfa::testing::check_finite_differences;
using sfa::testing::check_op;
using sfa::testing::Fixtures;
using sfa::testing::to_tensor;
using X = std::vector<Tensor>;

namespace {
const Fixtures& fx() {
  static Fixtures f(sfa::testing::test_data("nn_core_losses.txt"));
  return f;
}
// A constant stored next to a case, in the dtype the harness currently runs in (float32 or float64).
Tensor constant(const std::string& name, const Tensor& like) { return to_tensor(fx().get(name), like.dtype()); }
}  // namespace

TEST(Losses, BceWithLogits) {
  check_op(fx(), "bce_mean", [](const X& x) { return bce_with_logits(x[0], x[1]); });
  check_op(fx(), "bce_sum", [](const X& x) { return bce_with_logits(x[0], x[1], Reduction::Sum); });
  check_op(fx(), "bce_hard_mean", [](const X& x) { return bce_with_logits(x[0], x[1]); });
}

TEST(Losses, BceWithLogitsPosWeight) {
  check_op(fx(), "bce_posweight_mean", [](const X& x) {
    return bce_with_logits(x[0], x[1], Reduction::Mean, constant("bce_posweight_mean.pos_weight", x[0]));
  });
  check_op(fx(), "bce_posweight_sum", [](const X& x) {
    return bce_with_logits(x[0], x[1], Reduction::Sum, constant("bce_posweight_sum.pos_weight", x[0]));
  });
  // PyTorch has no pos_weight gradient; ours (y·softplus(−x), summed over the broadcast) is checked by differences.
  const auto& f = fx();
  X in{to_tensor(f.get("bce_posweight_mean.in0"), DType::F64), to_tensor(f.get("bce_posweight_mean.in1"), DType::F64),
       to_tensor(f.get("bce_posweight_mean.pos_weight"), DType::F64)};
  check_finite_differences([](const X& x) { return bce_with_logits(x[0], x[1], Reduction::Sum, x[2]); }, in, {},
                           {}, Tensor(), "bce pos_weight gradient");
}

TEST(Losses, BceIsStableForHugeLogits) {
  // log(1 + exp(1000)) overflows naively; the stable form gives exactly x·(1 − y) for x ≫ 0.
  Tensor x = Tensor::from_vector<float>({1000.f, -1000.f, 0.f}, {3}).set_requires_grad(true);
  Tensor y = Tensor::from_vector<float>({0.f, 1.f, 1.f}, {3});
  Tensor l = bce_with_logits(x, y, Reduction::Sum);
  EXPECT_NEAR(l.item(), 1000.0 + 1000.0 + std::log(2.0), 1e-3);
  l.backward();
  const auto g = x.grad().to_vector<float>();
  EXPECT_FLOAT_EQ(g[0], 1.f);   // σ(1000) − 0
  EXPECT_FLOAT_EQ(g[1], -1.f);  // σ(−1000) − 1
  EXPECT_FLOAT_EQ(g[2], -0.5f);  // σ(0) − 1: exact at the kink of |x|
}

TEST(Losses, Mse) {
  check_op(fx(), "mse_mean", [](const X& x) { return mse_loss(x[0], x[1]); });
  check_op(fx(), "mse_sum", [](const X& x) { return mse_loss(x[0], x[1], Reduction::Sum); });
}

TEST(Losses, MaskedBceAndMse) {
  check_op(fx(), "bce_mask_mean", [](const X& x) { return bce_with_logits(x[0], x[1], Reduction::Mean, Tensor(), x[2]); },
           {2});
  check_op(fx(), "bce_mask_posweight_sum", [](const X& x) {
    return bce_with_logits(x[0], x[1], Reduction::Sum, constant("bce_mask_posweight_sum.pos_weight", x[0]), x[2]);
  }, {2});
  check_op(fx(), "mse_mask_mean", [](const X& x) { return mse_loss(x[0], x[1], Reduction::Mean, x[2]); }, {2});
  check_op(fx(), "mse_mask_sum", [](const X& x) { return mse_loss(x[0], x[1], Reduction::Sum, x[2]); }, {2});
  // a mask must broadcast to the loss without changing its shape
  EXPECT_THROW(mse_loss(Tensor::zeros({2, 3}), Tensor::zeros({2, 3}), Reduction::Mean, Tensor::ones({2})),
               std::invalid_argument);
  EXPECT_THROW(mse_loss(Tensor::zeros({3}), Tensor::zeros({3}), Reduction::Mean, Tensor::ones({2, 3})),
               std::invalid_argument);
  // nothing counted: 0, zero gradient
  Tensor a = Tensor::ones({2, 3}).set_requires_grad(true);
  Tensor l = mse_loss(a, Tensor::zeros({2, 3}), Reduction::Mean, Tensor::zeros({2, 1}));
  EXPECT_EQ(l.item(), 0.0);
  l.backward();
  for (float v : a.grad().to_vector<float>()) EXPECT_EQ(v, 0.f);
}

TEST(Losses, Cosine) {
  check_op(fx(), "cos_mean", [](const X& x) { return cosine_loss(x[0], x[1], 1); });
  check_op(fx(), "cos_dim1_sum", [](const X& x) { return cosine_loss(x[0], x[1], 1, Tensor(), Reduction::Sum); });
  check_op(fx(), "cos_last_mean", [](const X& x) { return cosine_loss(x[0], x[1], -1); });
}

TEST(Losses, CosineMasked) {
  check_op(fx(), "cos_mask_mean", [](const X& x) { return cosine_loss(x[0], x[1], 1, x[2]); }, {2});
  check_op(fx(), "cos_mask_sum", [](const X& x) { return cosine_loss(x[0], x[1], 1, x[2], Reduction::Sum); }, {2});
  check_op(fx(), "cos_voxel_mask_mean", [](const X& x) { return cosine_loss(x[0], x[1], 1, x[2]); }, {2});
}

TEST(Losses, CosineZeroVectorAndEmptyMask) {
  // A zero row: cos = 0 (the clamped norm is eps), loss 1, and finite gradients (no 0/0).
  Tensor a = Tensor::from_vector<float>({0, 0, 0, 1, 2, 2}, {2, 3}).set_requires_grad(true);
  Tensor b = Tensor::from_vector<float>({1, 0, 0, 2, 4, 4}, {2, 3}).set_requires_grad(true);
  Tensor l = cosine_loss(a, b, 1, Tensor(), Reduction::Sum);
  EXPECT_NEAR(l.item(), 1.0, 1e-6);  // row 0: 1 − 0, row 1: parallel, 1 − 1
  l.backward();
  for (float v : a.grad().to_vector<float>()) EXPECT_TRUE(std::isfinite(v));
  for (float v : b.grad().to_vector<float>()) EXPECT_TRUE(std::isfinite(v));
  // With no counted row the mean is 0 with zero gradient (PyTorch would give NaN).
  Tensor a2 = a.detach().clone().set_requires_grad(true);
  Tensor none = Tensor::zeros({2}, DType::I64);
  Tensor l2 = cosine_loss(a2, b.detach(), 1, none);
  EXPECT_EQ(l2.item(), 0.0);
  l2.backward();
  for (float v : a2.grad().to_vector<float>()) EXPECT_EQ(v, 0.f);
}

TEST(Losses, CrossEntropy) {
  check_op(fx(), "ce_mean", [](const X& x) { return cross_entropy(x[0], x[1]); }, {1});
  check_op(fx(), "ce_sum", [](const X& x) {
    CrossEntropyOptions o;
    o.reduction = Reduction::Sum;
    return cross_entropy(x[0], x[1], o);
  }, {1});
}

TEST(Losses, CrossEntropyVoxelsWeightsIgnore) {
  check_op(fx(), "ce_voxel_weighted_mean", [](const X& x) {
    CrossEntropyOptions o;
    o.weight = constant("ce_voxel_weighted_mean.weight", x[0]);
    return cross_entropy(x[0], x[1], o);
  }, {1});
  check_op(fx(), "ce_voxel_weighted_sum", [](const X& x) {
    CrossEntropyOptions o;
    o.weight = constant("ce_voxel_weighted_sum.weight", x[0]);
    o.reduction = Reduction::Sum;
    return cross_entropy(x[0], x[1], o);
  }, {1});
  check_op(fx(), "ce_ignore2_mean", [](const X& x) {
    CrossEntropyOptions o;
    o.ignore_index = 2;
    return cross_entropy(x[0], x[1], o);
  }, {1});
  check_op(fx(), "ce_mask_weighted_mean", [](const X& x) {
    CrossEntropyOptions o;
    o.weight = constant("ce_mask_weighted_mean.weight", x[0]);
    o.mask = x[2];
    return cross_entropy(x[0], x[1], o);
  }, {1, 2});
}

TEST(Losses, CrossEntropyFusedMatchesComposition) {
  // The fused op against log_softmax → gather → weighted mean built from tensor ops, on a voxel grid.
  Rng rng(3);
  const int64_t C = 7, S = 6 * 5 * 4;
  Tensor x = Tensor::empty({1, C, 6, 5, 4});
  normal_(x, 0, 2, rng);
  std::vector<int64_t> t(S);
  for (auto& v : t) v = rng.randint(C);
  t[5] = -100;
  Tensor target = Tensor::from_vector(t, {1, 6, 5, 4});
  Tensor w = Tensor::from_vector<float>({0.2f, 1, 2, 3, 1, 1, 0.5f}, {C});
  CrossEntropyOptions o;
  o.weight = w;
  Tensor xa = x.clone().set_requires_grad(true), xb = x.clone().set_requires_grad(true);
  Tensor fused = cross_entropy(xa, target, o);
  fused.backward();
  // composed reference
  std::vector<int64_t> safe = t;
  std::vector<float> wt(S);
  for (int64_t i = 0; i < S; ++i) {
    if (t[i] < 0) safe[i] = 0;
    wt[i] = t[i] < 0 ? 0.f : w.data<float>()[t[i]];
  }
  Tensor idx = Tensor::from_vector(safe, {1, 1, 6, 5, 4});
  Tensor wv = Tensor::from_vector(wt, {1, 1, 6, 5, 4});
  Tensor nll = -gather(log_softmax(xb, 1), 1, idx);
  double wsum = 0;
  for (float v : wt) wsum += v;
  Tensor composed = sum(nll * wv) / wsum;
  composed.backward();
  EXPECT_NEAR(fused.item(), composed.item(), 1e-5 * (1 + std::abs(composed.item())));
  EXPECT_LE(sfa::testing::max_rel_error(xa.grad(), xb.grad()), 1e-6);
}

TEST(Losses, CrossEntropyEdgeCasesAndErrors) {
  Tensor x = Tensor::zeros({2, 3}).set_requires_grad(true);
  Tensor all_ignored = Tensor::from_vector<int64_t>({-100, -100}, {2});
  Tensor l = cross_entropy(x, all_ignored);
  EXPECT_EQ(l.item(), 0.0);
  l.backward();
  for (float v : x.grad().to_vector<float>()) EXPECT_EQ(v, 0.f);
  // uniform logits: −log(1/3) per element
  EXPECT_NEAR(cross_entropy(x.detach(), Tensor::from_vector<int64_t>({0, 2}, {2})).item(), std::log(3.0), 1e-6);

  EXPECT_THROW(cross_entropy(x, Tensor::from_vector<int64_t>({0, 3}, {2})), std::out_of_range);
  EXPECT_THROW(cross_entropy(x, Tensor::from_vector<int64_t>({0, 1, 2}, {3})), std::invalid_argument);
  EXPECT_THROW(cross_entropy(x, Tensor::zeros({2})), std::invalid_argument);  // float target
  CrossEntropyOptions o;
  o.weight = Tensor::ones({4});
  EXPECT_THROW(cross_entropy(x, Tensor::from_vector<int64_t>({0, 1}, {2}), o), std::invalid_argument);
  EXPECT_THROW(bce_with_logits(Tensor::zeros({2, 3}), Tensor::zeros({3, 2})), std::invalid_argument);
  EXPECT_THROW(mse_loss(Tensor::zeros({2}), Tensor::zeros({3})), std::invalid_argument);
  EXPECT_THROW(cosine_loss(Tensor::zeros({2, 3}), Tensor::zeros({2, 3}), 1, Tensor::zeros({3})), std::invalid_argument);
}

TEST(Losses, CrossEntropyIsThreadCountIndependent) {
  Rng rng(5);
  const int64_t C = 7, S = 20 * 20 * 20;
  Tensor x = Tensor::empty({1, C, 20, 20, 20});
  normal_(x, 0, 3, rng);
  std::vector<int64_t> t(S);
  for (auto& v : t) v = rng.randint(C);
  Tensor target = Tensor::from_vector(t, {1, 20, 20, 20});
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    Tensor xl = x.detach().clone().set_requires_grad(true);
    Tensor l = cross_entropy(xl, target);
    l.backward();
    return std::make_pair(l.item(), xl.grad().to_vector<float>());
  };
  const int before = omp_get_max_threads();
  const auto one = run(1), two = run(2);
  omp_set_num_threads(before);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
}
