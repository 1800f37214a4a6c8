// The differentiable point ops (nn/point_ops.h): against PyTorch golden fixtures (tests/data/nn_point_ops.txt,
// float32 within 1e-5 relative, float64 within 1e-9) and against central finite differences in float64 (1e-6).
#include <gtest/gtest.h>

#include <random>

#include "nn/point_ops.h"
#include "tensor/ops.h"
#include "tests/common/fixtures.h"
#include "tests/common/op_check.h"
#include "tests/nn_point/module_dtype.h"

using namespace sfa;
using namespace sfa::nn;
using sfa::testing::Fixtures;
using sfa::testing::max_rel_error;
using sfa::testing::test_data;
using sfa::testing::to_tensor;

namespace {

const Fixtures& ops_fixture() {
  static const Fixtures fx(test_data("nn_point_ops.txt"));
  return fx;
}

Offsets offsets_of(const Fixtures& fx, const std::string& name) {
  const auto& v = fx.get(name).values;
  return Offsets(v.begin(), v.end());
}

Tensor random_tensor(const Shape& shape, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  std::vector<double> v(numel_of(shape));
  for (auto& e : v) e = nd(rng);
  return Tensor::from_vector(v, shape);
}

Tensor random_cloud(int64_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(3 * n);
  for (auto& e : v) e = u(rng);
  return Tensor::from_vector(v, {n, 3});
}

}  // namespace

TEST(PointOps, KnnAndFpsMatchPyTorchPerCloud) {
  const auto& fx = ops_fixture();
  const Offsets o = offsets_of(fx, "offset");
  for (DType dt : {DType::F32, DType::F64}) {
    const Tensor p = to_tensor(fx.get("p"), dt);
    const Neighbourhood nb = knn(p, o, p, o, 8);
    EXPECT_EQ(nb.idx().to_vector<int64_t>(), to_tensor(fx.get("knn_idx"), DType::I64).to_vector<int64_t>());
    EXPECT_LE(max_rel_error(nb.dist(), to_tensor(fx.get("knn_dist"), DType::F64)), dt == DType::F32 ? 1e-6 : 1e-9);
    const Tensor fps = farthest_point_sample(p, o, offsets_of(fx, "fps_offset"));
    EXPECT_EQ(fps.to_vector<int64_t>(), to_tensor(fx.get("fps_idx"), DType::I64).to_vector<int64_t>());
  }
}

TEST(PointOps, GroupAndInterpolateMatchPyTorch) {
  const auto& fx = ops_fixture();
  const Offsets o = offsets_of(fx, "offset"), no = offsets_of(fx, "fps_offset");
  for (DType dt : {DType::F32, DType::F64}) {
    const double tol = dt == DType::F32 ? 1e-5 : 1e-9;
    const Tensor p = to_tensor(fx.get("p"), dt);
    Tensor feat = to_tensor(fx.get("feat"), dt).set_requires_grad(true);
    const Tensor grouped = group(feat, knn(p, o, p, o, 8));
    EXPECT_LE(max_rel_error(grouped, to_tensor(fx.get("group_out"), dt)), tol);
    sum(mul(grouped, to_tensor(fx.get("group_R"), dt))).backward();
    EXPECT_LE(max_rel_error(feat.grad(), to_tensor(fx.get("group_grad_feat"), dt)), tol);

    Tensor cf = to_tensor(fx.get("coarse_feat"), dt).set_requires_grad(true);
    const Tensor out = interpolate(to_tensor(fx.get("coarse_p"), dt), no, p, o, cf);
    EXPECT_LE(max_rel_error(out, to_tensor(fx.get("interp_out"), dt)), tol);
    sum(mul(out, to_tensor(fx.get("interp_R"), dt))).backward();
    EXPECT_LE(max_rel_error(cf.grad(), to_tensor(fx.get("interp_grad_feat"), dt)), tol);
  }
}

TEST(PointOps, GradientsMatchFiniteDifferences) {
  const int64_t m = 13, n = 13, k = 4, C = 8, Cw = 2;
  const Tensor p = random_cloud(m, 1);
  const Offsets o = {6, 13};  // two clouds: neighbours never cross between them
  const Neighbourhood nb = knn(p, o, p, o, k);
  for (int64_t i = 0; i < 6; ++i)
    for (int64_t j = 0; j < k; ++j) EXPECT_LT(nb.idx().at({i, j}), 6) << "neighbour crosses into cloud 1";

  sfa::testing::check_finite_differences([&](const std::vector<Tensor>& x) { return group(x[0], nb); },
                                    {random_tensor({m, C}, 2)}, {}, {}, Tensor(), "group");
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& x) { return grouped_subtract(x[0], x[1], x[2], nb); },
      {random_tensor({m, C}, 3), random_tensor({n, C}, 4), random_tensor({n, k, C}, 5)}, {}, {}, Tensor(),
      "grouped_subtract");
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& x) { return attention_aggregate(x[0], x[1], x[2], nb); },
      {random_tensor({m, C}, 6), random_tensor({n, k, C}, 7), random_tensor({n, k, Cw}, 8)}, {}, {}, Tensor(),
      "attention_aggregate");
  sfa::testing::check_finite_differences([&](const std::vector<Tensor>& x) { return neighbour_max(x[0]); },
                                    {random_tensor({n, k, C}, 9)}, {}, {}, Tensor(), "neighbour_max");
  const Tensor coarse = random_cloud(5, 10);
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& x) { return interpolate(coarse, {2, 5}, p, o, x[0]); },
      {random_tensor({5, C}, 11)}, {}, {}, Tensor(), "interpolate");
}

TEST(PointOps, AttentionSharesEachWeightChannelAcrossGroups) {
  // One centre, two neighbours, C = 4 with Cw = 2: channels 0 and 2 use weight channel 0, 1 and 3 channel 1.
  const Tensor p = Tensor::from_vector<double>({0, 0, 0, 1, 0, 0}, {2, 3});
  const Neighbourhood nb = knn(p, {2}, narrow(p, 0, 0, 1), {1}, 2);  // idx = [[0, 1]]
  const Tensor value = Tensor::from_vector<double>({1, 2, 3, 4, 10, 20, 30, 40}, {2, 4});
  const Tensor pos = Tensor::zeros({1, 2, 4}, DType::F64);
  // weight channel 0: equal logits -> (1/2, 1/2); channel 1: logits (0, log 3) -> (1/4, 3/4).
  const Tensor logits = Tensor::from_vector<double>({0, 0, 0, std::log(3.0)}, {1, 2, 2});
  const Tensor out = attention_aggregate(value, pos, logits, nb);
  const std::vector<double> want = {5.5, 2 * 0.25 + 20 * 0.75, 16.5, 4 * 0.25 + 40 * 0.75};
  const auto got = out.to_vector<double>();
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], 1e-12) << c;
}

TEST(PointOps, FewerPointsThanKAndOffsets) {
  EXPECT_EQ(neighbour_count(16, {8}), 8);         // a level of 8 points: k' = 8
  EXPECT_EQ(neighbour_count(16, {40, 52}), 12);   // the smallest cloud decides
  EXPECT_EQ(neighbour_count(3, {2048}), 3);
  EXPECT_EQ(downsample_offsets({2048}, 4), (Offsets{512}));
  EXPECT_EQ(downsample_offsets({40, 72}, 4), (Offsets{10, 18}));
  EXPECT_EQ(downsample_offsets({3, 5}, 4), (Offsets{1, 2}));  // never an empty cloud
  const Tensor p = random_cloud(10, 12);
  EXPECT_THROW(knn(p, {10}, p, {10}, 11), std::invalid_argument);
  try {
    knn(p, {4, 9}, p, {4, 9}, 2);
    FAIL() << "offsets not ending at the row count must be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("offsets end at 9"), std::string::npos) << e.what();
  }
  EXPECT_THROW(knn(p, {5, 5, 10}, p, {5, 5, 10}, 2), std::invalid_argument);  // empty cloud
  Tensor bad = p.clone();
  bad.data<double>()[7] = std::nan("");
  EXPECT_THROW(knn(bad, {10}, bad, {10}, 2), std::invalid_argument);
  EXPECT_THROW(group(random_tensor({9, 4}, 13), knn(p, {10}, p, {10}, 2)), std::invalid_argument);
}

// The fused BatchNorm -> ReLU against helper-4's BatchNorm1d followed by relu (itself checked against PyTorch):
// same outputs, gradients and running statistics, in train and eval mode; and finite differences in float64.
TEST(PointOps, FusedBatchNormReluMatchesBatchNorm1dThenRelu) {
  for (bool relu_on : {true, false})
    for (bool training : {true, false}) {
      SCOPED_TRACE(std::string(relu_on ? "relu" : "no relu") + (training ? " train" : " eval"));
      BatchNorm1d fused(5), plain(5);
      for (BatchNorm1d* bn : {&fused, &plain}) {
        sfa::testing::module_to_double(*bn);
        std::mt19937 rng(21);
        std::uniform_real_distribution<double> u(0.5, 1.5);
        for (Tensor t : {bn->weight, bn->bias, bn->running_mean, bn->running_var})
          for (int64_t c = 0; c < 5; ++c) t.data<double>()[c] = u(rng);
        bn->train(training);
      }
      const Tensor x0 = mul(random_tensor({700, 5}, 22), 3.0) + 1.0;  // > one 512-row block
      const Tensor R = random_tensor({700, 5}, 23);
      Tensor xa = x0.clone().detach().set_requires_grad(true), xb = x0.clone().detach().set_requires_grad(true);
      const Tensor ya = batch_norm_relu(xa, fused, relu_on);
      const Tensor pb = plain.forward(xb);
      const Tensor yb = relu_on ? relu(pb) : pb;
      EXPECT_LE(max_rel_error(ya, yb), 1e-12);
      sum(mul(ya, R)).backward();
      sum(mul(yb, R)).backward();
      EXPECT_LE(max_rel_error(xa.grad(), xb.grad()), 1e-12);
      EXPECT_LE(max_rel_error(fused.weight.grad(), plain.weight.grad()), 1e-12);
      EXPECT_LE(max_rel_error(fused.bias.grad(), plain.bias.grad()), 1e-12);
      EXPECT_LE(max_rel_error(fused.running_mean, plain.running_mean), 1e-15);
      EXPECT_LE(max_rel_error(fused.running_var, plain.running_var), 1e-15);
      BatchNorm1d probe(5);
      sfa::testing::module_to_double(probe);
      probe.train(training);
      sfa::testing::check_finite_differences(
          [&](const std::vector<Tensor>& x) { return batch_norm_relu(x[0], probe, relu_on); },
          {random_tensor({9, 5}, 24)}, {}, {}, Tensor(), "batch_norm_relu");
    }
  BatchNorm1d bn(3);
  EXPECT_THROW(batch_norm_relu(Tensor::zeros({1, 3}), bn), std::invalid_argument);  // one row in training
  EXPECT_THROW(batch_norm_relu(Tensor::zeros({4, 2}), bn), std::invalid_argument);  // wrong channel count
}

// The direct few-input Linear against nn::Linear::forward (matmul + bias): same outputs and gradients; FD in double.
TEST(PointOps, NarrowLinearMatchesLinear) {
  for (bool bias : {true, false}) {
    Rng rng(31);
    Linear lin(3, 20, bias, rng);
    sfa::testing::module_to_double(lin);
    const Tensor x0 = random_tensor({1100, 3}, 32), R = random_tensor({1100, 20}, 33);
    Tensor xa = x0.clone().detach().set_requires_grad(true), xb = x0.clone().detach().set_requires_grad(true);
    const Tensor ya = narrow_linear(xa, lin);
    sum(mul(ya, R)).backward();
    const Tensor gw = lin.weight.grad(), gb = bias ? lin.bias.grad() : Tensor();
    lin.zero_grad();
    const Tensor yb = lin.forward(xb);
    sum(mul(yb, R)).backward();
    EXPECT_LE(max_rel_error(ya, yb), 1e-12);
    EXPECT_LE(max_rel_error(xa.grad(), xb.grad()), 1e-12);
    EXPECT_LE(max_rel_error(gw, lin.weight.grad()), 1e-12);
    if (bias) {
      EXPECT_LE(max_rel_error(gb, lin.bias.grad()), 1e-12);
    }
    sfa::testing::check_finite_differences([&](const std::vector<Tensor>& x) { return narrow_linear(x[0], lin); },
                                           {random_tensor({7, 3}, 34)}, {}, {}, Tensor(), "narrow_linear");
  }
  Rng rng(35);
  Linear wide(9, 4, true, rng);
  EXPECT_THROW(narrow_linear(Tensor::zeros({2, 9}), wide), std::invalid_argument);
}

// BN -> ReLU -> Linear as one op against the composition batch_norm_relu then Linear::forward (double, 1e-12):
// outputs, all five gradients and the running statistics, train and eval; and finite differences.
TEST(PointOps, FusedBatchNormReluLinearMatchesComposition) {
  for (bool training : {true, false}) {
    SCOPED_TRACE(training ? "train" : "eval");
    Rng rng(41);
    BatchNorm1d bn_a(24), bn_b(24);
    Linear lin_a(24, 3, true, rng);
    Rng rng2(41);
    Linear lin_b(24, 3, true, rng2);
    for (Module* m : std::vector<Module*>{&bn_a, &bn_b, &lin_a, &lin_b}) sfa::testing::module_to_double(*m);
    for (BatchNorm1d* bn : {&bn_a, &bn_b}) {
      std::mt19937 r(42);
      std::uniform_real_distribution<double> u(0.5, 1.5);
      for (Tensor t : {bn->weight, bn->bias, bn->running_mean, bn->running_var})
        for (int64_t c = 0; c < 24; ++c) t.data<double>()[c] = u(r) - (t.shares_storage_with(bn->bias) ? 1.0 : 0.0);
      bn->train(training);
    }
    const Tensor x0 = random_tensor({1300, 24}, 43), R = random_tensor({1300, 3}, 44);
    Tensor xa = x0.clone().detach().set_requires_grad(true), xb = x0.clone().detach().set_requires_grad(true);
    const Tensor ya = batch_norm_relu_linear(xa, bn_a, lin_a);
    const Tensor yb = lin_b.forward(batch_norm_relu(xb, bn_b));
    EXPECT_LE(max_rel_error(ya, yb), 1e-12);
    sum(mul(ya, R)).backward();
    sum(mul(yb, R)).backward();
    EXPECT_LE(max_rel_error(xa.grad(), xb.grad()), 1e-12);
    EXPECT_LE(max_rel_error(bn_a.weight.grad(), bn_b.weight.grad()), 1e-12);
    EXPECT_LE(max_rel_error(bn_a.bias.grad(), bn_b.bias.grad()), 1e-12);
    EXPECT_LE(max_rel_error(lin_a.weight.grad(), lin_b.weight.grad()), 1e-12);
    EXPECT_LE(max_rel_error(lin_a.bias.grad(), lin_b.bias.grad()), 1e-12);
    EXPECT_LE(max_rel_error(bn_a.running_var, bn_b.running_var), 1e-15);
    sfa::testing::check_finite_differences(
        [&](const std::vector<Tensor>& x) { return batch_norm_relu_linear(x[0], bn_a, lin_a); },
        {random_tensor({11, 24}, 45)}, {}, {}, Tensor(), "batch_norm_relu_linear");
  }
}
