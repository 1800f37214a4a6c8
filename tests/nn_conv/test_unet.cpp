// The two-level UNet3dBlock (with BatchNorm3d) against its PyTorch twin (tests/fixtures/make_conv_fixtures.py):
// same parameters and buffers loaded by name, one forward + backward in train mode (batch statistics, running
// statistics updated) and one in eval mode (running statistics). Float32 here vs float64 in PyTorch through
// 6 convolutions and 6 batch norms: tolerance |sfa - torch| <= 1e-4 * (1 + |torch|) on the output, the input
// gradient and every parameter gradient; 1e-5 on the running statistics.
#include <gtest/gtest.h>

#include <cstring>

#include "nn/unet.h"
#include "tests/common/op_check.h"

namespace {

using sfa::Tensor;
using sfa::testing::Fixtures;
using sfa::testing::max_rel_error;
using sfa::testing::to_tensor;

// Writes the fixture's "before.<name>" values into the module's existing tensors (never rebinds them).
void load_state(const sfa::nn::Module& m, const Fixtures& fx) {
  auto load = [&](const std::string& name, Tensor t) {
    const Tensor src = to_tensor(fx.get("before." + name), t.dtype());
    ASSERT_EQ(sfa::shape_str(src.shape()), sfa::shape_str(t.shape())) << name;
    std::memcpy(t.data<float>(), src.data<float>(), sizeof(float) * t.numel());
  };
  for (auto& [name, t] : m.named_parameters()) load(name, t);
  for (auto& [name, t] : m.named_buffers()) load(name, t);
}

void check_step(const std::string& file, bool training) {
  const Fixtures fx(sfa::testing::test_data(file));
  sfa::nn::Rng rng(0);
  sfa::nn::UNet3dBlock net({2, 3, 4}, rng);
  ASSERT_NO_FATAL_FAILURE(load_state(net, fx));
  EXPECT_EQ(fx.names_with_prefix("before.").size(), net.named_parameters().size() + net.named_buffers().size())
      << "the PyTorch twin and sfa disagree on the set of tensors";
  net.train(training);
  Tensor x = to_tensor(fx.get("x"), sfa::DType::F32).set_requires_grad(true);
  Tensor y = net.forward(x);
  EXPECT_LE(max_rel_error(y, to_tensor(fx.get("out"), sfa::DType::F32)), 1e-4) << "output";
  y.backward(to_tensor(fx.get("gout"), sfa::DType::F32));
  EXPECT_LE(max_rel_error(x.grad(), to_tensor(fx.get("grad.x"), sfa::DType::F32)), 1e-4) << "grad of x";
  for (auto& [name, p] : net.named_parameters())
    EXPECT_LE(max_rel_error(p.grad(), to_tensor(fx.get("grad." + name), sfa::DType::F32)), 1e-4) << "grad of " << name;
  for (auto& [name, b] : net.named_buffers())
    EXPECT_LE(max_rel_error(b, to_tensor(fx.get("after." + name), sfa::DType::F32)), 1e-5) << name << " after step";
}

TEST(UNet3dBlock, TrainStepMatchesTorch) { check_step("nn_conv_unet_train.txt", true); }
TEST(UNet3dBlock, EvalStepMatchesTorch) { check_step("nn_conv_unet_eval.txt", false); }

TEST(UNet3dBlock, ParameterNamesAndCount) {
  sfa::nn::Rng rng(1);
  sfa::nn::UNet3dBlock net({2, 3, 4}, rng);
  const auto params = net.named_parameters();
  ASSERT_FALSE(params.empty());
  EXPECT_EQ(params.front().first, "enc0.conv1.weight");
  // enc0: 3*2*27 + 3*3*27 + 2 BN * 2*3; enc1: 4*3*27 + 4*4*27 + 2*2*4; up: 4*3*8 + 3; dec0: 3*6*27 + 3*3*27 + 2*2*3.
  EXPECT_EQ(net.parameter_count(), (162 + 243 + 12) + (324 + 432 + 16) + (96 + 3) + (486 + 243 + 12));
}

TEST(UNet3dBlock, OddGridAndWrongChannelsNameTheBlockAndShape) {
  sfa::nn::Rng rng(2);
  sfa::nn::UNet3dBlock net({2, 3, 4}, rng);
  try {
    net.forward(Tensor::zeros({1, 2, 4, 5, 4}));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("UNet3dBlock(2, 3, 4)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[1, 2, 4, 5, 4]"), std::string::npos) << e.what();
  }
  try {
    net.forward(Tensor::zeros({1, 7, 4, 4, 4}));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[1, 7, 4, 4, 4]"), std::string::npos) << e.what();
  }
}

}  // namespace
