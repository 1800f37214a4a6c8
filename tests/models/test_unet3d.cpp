// The general 3D U-Net: structure (names, parameter counts), a hand-computed forward, shape errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "models/unet3d.h"
#include "tensor/ops.h"

using namespace sfa;
using namespace sfa::models;

namespace {

UNet3dConfig config(std::vector<int64_t> widths, Norm norm, int64_t in = 21, int64_t out = 7) {
  UNet3dConfig c;
  c.in_channels = in;
  c.out_channels = out;
  c.backbone.widths = std::move(widths);
  c.backbone.norm = norm;
  c.backbone.groups = 4;
  return c;
}

}  // namespace

TEST(UNet3d, ParameterNamesAndCounts) {
  nn::Rng rng(0);
  const UNet3d two(config({8, 16}, Norm::Batch), rng);
  // enc.0: 21*8*27 + 8*8*27 + 2 BN (2*8 each); enc.1: 8*16*27 + 16*16*27 + 2*2*16; up.0: 16*8*8 + 8;
  // dec.0: 16*8*27 + 8*8*27 + 2*2*8; head: 8*7 + 7.
  EXPECT_EQ(two.parameter_count(), 6296 + 10432 + 1032 + 5216 + 63);
  std::vector<std::string> names;
  for (const auto& [name, p] : two.named_parameters()) names.push_back(name);
  EXPECT_EQ(names.front(), "enc.0.conv1.weight");
  EXPECT_EQ(names[1], "enc.0.norm1.weight");
  EXPECT_NE(std::find(names.begin(), names.end(), "up.0.bias"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "dec.0.conv2.weight"), names.end());
  EXPECT_EQ(names.back(), "head.bias");
  EXPECT_EQ(two.named_buffers().size(), 6u * 2u);  // running_mean, running_var of the 6 BatchNorms
}

TEST(UNet3d, OneLevelWithoutNormIsHandComputable) {
  nn::Rng rng(0);
  UNet3d net(config({1}, Norm::None, 1, 1), rng);
  // conv1 = conv2 = identity (centre tap 1, bias 0), head = 2x + 0.5: y = 2 relu(relu(x)) + 0.5.
  for (auto* conv : {net.enc[0]->conv1.get(), net.enc[0]->conv2.get()}) {
    float* w = conv->weight.data<float>();
    for (int i = 0; i < 27; ++i) w[i] = i == 13 ? 1.0f : 0.0f;
    conv->bias.data<float>()[0] = 0.0f;
  }
  net.head->weight.data<float>()[0] = 2.0f;
  net.head->bias.data<float>()[0] = 0.5f;
  std::vector<float> x(8);
  for (int i = 0; i < 8; ++i) x[i] = static_cast<float>(i) - 3.5f;
  const Tensor y = net.forward(Tensor::from_vector<float>(x, {1, 1, 2, 2, 2}));
  std::vector<float> want(8);
  for (int i = 0; i < 8; ++i) want[i] = 2.0f * std::max(x[i], 0.0f) + 0.5f;
  EXPECT_EQ(y.to_vector<float>(), want);
  EXPECT_TRUE(net.named_buffers().empty());
}

TEST(UNet3d, ThreeLevelsKeepTheGridAndGroupNorm) {
  nn::Rng rng(1);
  UNet3d net(config({4, 8, 8}, Norm::Group, 3, 2), rng);
  const Tensor y = net.forward(Tensor::ones({2, 3, 8, 4, 12}));
  EXPECT_EQ(y.shape(), (Shape{2, 2, 8, 4, 12}));
  EXPECT_EQ(net.up.size(), 2u);
  EXPECT_EQ(net.dec.size(), 2u);
  try {
    net.forward(Tensor::ones({1, 3, 8, 6, 8}));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "UNet3d(3 -> 2, widths [4, 8, 8], group): grid of input [1, 3, 8, 6, 8] must be "
                                     "a multiple of 4 on every axis (2 2x pooling levels)");
  }
  try {
    net.forward(Tensor::ones({1, 4, 8, 8, 8}));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "UNet3d(3 -> 2, widths [4, 8, 8], group): expected input [N, 3, D, H, W], got [1, 4, 8, 8, 8]");
  }
}
