// models::UNet3d (what the aggregation and joint nets run) against its PyTorch twin
// (tests/fixtures/make_unet3d_fixtures.py): the same parameters and buffers loaded by name, one forward + backward
// with batch norm in train mode (batch statistics; running statistics updated) and in eval mode (running
// statistics), and with group norm. Float32 here vs float64 in PyTorch through up to 10 convolutions and norms:
// |sfa - torch| <= 1e-4 * (1 + |torch|) on the output, the input gradient and every parameter gradient; 1e-5 on
// the running statistics.
#include <gtest/gtest.h>

#include <cstring>

#include "models/unet3d.h"
#include "tests/common/op_check.h"

namespace {

using sfa::Tensor;
using sfa::models::Norm;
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

void check_step(const std::string& file, std::vector<int64_t> widths, Norm norm, bool training) {
  const Fixtures fx(sfa::testing::test_data(file));
  sfa::models::UNet3dConfig config;
  config.in_channels = 2;
  config.out_channels = 2;
  config.backbone.widths = std::move(widths);
  config.backbone.norm = norm;
  config.backbone.groups = 2;
  sfa::nn::Rng rng(0);
  sfa::models::UNet3d net(config, rng);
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

TEST(UNet3dTorch, BatchNormTrainStepMatchesTorch) {
  check_step("models_unet3d_batch_train.txt", {3, 4, 6}, Norm::Batch, true);
}
TEST(UNet3dTorch, BatchNormEvalStepMatchesTorch) {
  check_step("models_unet3d_batch_eval.txt", {3, 4, 6}, Norm::Batch, false);
}
TEST(UNet3dTorch, GroupNormStepMatchesTorch) { check_step("models_unet3d_group.txt", {4, 6}, Norm::Group, true); }

}  // namespace
