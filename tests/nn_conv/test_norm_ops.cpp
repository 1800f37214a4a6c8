// BatchNorm (1d on [N, C] and [N, C, L], 3d; train and eval), LayerNorm and GroupNorm against PyTorch golden
// fixtures and finite differences in double (tests/common/op_check.h). Tolerance as the harness: 1e-5 relative
// (1 + |torch|) in float32, 1e-6 in double against finite differences. Running statistics after one training
// step must match PyTorch's (momentum 0.1, unbiased variance) to 1e-6.
#include <gtest/gtest.h>

#include <cmath>

#include "nn/norm_ops.h"
#include "tensor/ops.h"
#include "tests/common/op_check.h"

namespace {

using sfa::Tensor;
using sfa::testing::check_op;
using sfa::testing::Fixtures;
using sfa::testing::max_rel_error;
using sfa::testing::to_tensor;

const Fixtures& fx() {
  static const Fixtures f(sfa::testing::test_data("nn_conv_norm.txt"));
  return f;
}

class BatchNormCase : public ::testing::TestWithParam<const char*> {};

TEST_P(BatchNormCase, TrainModeMatchesTorchAndUpdatesRunningStats) {
  const std::string name = std::string(GetParam()) + "_train";
  // The op function gets fresh running stats of the input's dtype on every call (the harness also calls it in
  // double for finite differences); the float32 call's final state is checked below.
  Tensor rm, rv;
  check_op(fx(), name, [&](const std::vector<Tensor>& in) {
    rm = to_tensor(fx().get(name + ".running_mean_before"), in[0].dtype());
    rv = to_tensor(fx().get(name + ".running_var_before"), in[0].dtype());
    return sfa::nn::batch_norm(in[0], in[1], in[2], rm, rv, true, 0.1, 1e-5, "BatchNorm");
  });
  EXPECT_LE(max_rel_error(rm, to_tensor(fx().get(name + ".running_mean_after"), rm.dtype())), 1e-6);
  EXPECT_LE(max_rel_error(rv, to_tensor(fx().get(name + ".running_var_after"), rv.dtype())), 1e-6);
}

TEST_P(BatchNormCase, EvalModeUsesRunningStats) {
  const std::string name = std::string(GetParam()) + "_eval";
  check_op(fx(), name, [&](const std::vector<Tensor>& in) {
    Tensor rm = to_tensor(fx().get(name + ".running_mean"), in[0].dtype());
    Tensor rv = to_tensor(fx().get(name + ".running_var"), in[0].dtype());
    Tensor y = sfa::nn::batch_norm(in[0], in[1], in[2], rm, rv, false, 0.1, 1e-5, "BatchNorm");
    EXPECT_EQ(rm.to(sfa::DType::F64).to_vector<double>(),
              to_tensor(fx().get(name + ".running_mean"), rm.dtype()).to(sfa::DType::F64).to_vector<double>())
        << "eval mode must not touch the running mean";
    return y;
  });
}

INSTANTIATE_TEST_SUITE_P(Shapes, BatchNormCase, ::testing::Values("bn3d", "bn1d", "bn1d_ncl"));

TEST(LayerNorm, MatchesTorch) {
  check_op(fx(), "layernorm", [](const std::vector<Tensor>& in) {
    return sfa::nn::layer_norm(in[0], in[1], in[2], 1e-5, "LayerNorm");
  });
}

TEST(GroupNorm, MatchesTorch) {
  check_op(fx(), "groupnorm", [](const std::vector<Tensor>& in) {
    return sfa::nn::group_norm(in[0], 3, in[1], in[2], 1e-5, "GroupNorm");
  });
}

TEST(BatchNorm, HandComputedTwoValues) {
  // Channel values {1, 3}: mean 2, biased var 1 -> y = {-1, 1} / sqrt(1 + eps); running var gets unbiased 2.
  Tensor x = Tensor::from_vector(std::vector<float>{1, 3}, {2, 1});
  Tensor rm = Tensor::zeros({1}), rv = Tensor::ones({1});
  Tensor y = sfa::nn::batch_norm(x, Tensor(), Tensor(), rm, rv, true, 0.1, 1e-5);
  const auto v = y.to_vector<float>();
  EXPECT_NEAR(v[0], -1 / std::sqrt(1 + 1e-5), 1e-6);
  EXPECT_NEAR(v[1], 1 / std::sqrt(1 + 1e-5), 1e-6);
  EXPECT_NEAR(rm.item(), 0.1 * 2, 1e-7);
  EXPECT_NEAR(rv.item(), 0.9 * 1 + 0.1 * 2, 1e-7);
}

TEST(BatchNorm, ErrorsNameLayerAndShapes) {
  Tensor x = Tensor::zeros({4, 6});
  try {
    sfa::nn::batch_norm(x, Tensor::ones({5}), Tensor(), Tensor(), Tensor(), true, 0.1, 1e-5, "BatchNorm1d(enc.bn)");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("BatchNorm1d(enc.bn)"), std::string::npos) << m;
    EXPECT_NE(m.find("[5]"), std::string::npos) << m;
    EXPECT_NE(m.find("[4, 6]"), std::string::npos) << m;
  }
  // One value per channel cannot give a batch variance (PyTorch raises too).
  EXPECT_THROW(sfa::nn::batch_norm(Tensor::zeros({1, 3}), Tensor(), Tensor(), Tensor(), Tensor(), true),
               std::invalid_argument);
  EXPECT_THROW(sfa::nn::group_norm(Tensor::zeros({1, 6, 2}), 4, Tensor(), Tensor()), std::invalid_argument);
}

}  // namespace
