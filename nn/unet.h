// The 3D U-Net building block of the aggregation and joint nets (SPEC §4), two levels:
//
//   x [N, in, D, H, W] ─ enc0 (ConvBlock in→c0) ─ skip ─────────────────────────┐
//                                       └ MaxPool3d(2) ─ enc1 (c0→c1) ─ up ─ concat [skip, up] ─ dec0 (2c0→c0) → y
//
// ConvBlock = (Conv3d 3x3x3 pad 1 without bias → BatchNorm3d → ReLU) × 2 (conv bias is redundant before BN);
// up = ConvTranspose3d(c1 → c0, kernel 2, stride 2) with bias. Output [N, c0, D, H, W]; D, H, W must be even.
// Parameter names (as the PyTorch twin in tests/fixtures/make_conv_fixtures.py): enc0.conv1.weight, enc0.bn1.*,
// enc0.conv2.weight, enc0.bn2.*, enc1.*, up.weight, up.bias, dec0.*.
#pragma once
#include <cstdint>
#include <memory>

#include "nn/conv.h"
#include "nn/init.h"
#include "nn/module.h"
#include "nn/norm.h"

namespace sfa::nn {

class ConvBlock3d : public Module {
 public:
  ConvBlock3d(int64_t in_channels, int64_t out_channels, Rng& rng);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<Conv3d> conv1, conv2;
  std::shared_ptr<BatchNorm3d> bn1, bn2;
};

struct UNet3dBlockConfig {
  int64_t in_channels = 0;
  int64_t width0 = 32;  // channels at full resolution (and of the output)
  int64_t width1 = 64;  // channels at half resolution
};

class UNet3dBlock : public Module {
 public:
  UNet3dBlock(const UNet3dBlockConfig& config, Rng& rng);
  Tensor forward(const Tensor& x) const;  // throws naming the block and the shape for odd or wrong-channel input
  UNet3dBlockConfig config;
  std::shared_ptr<ConvBlock3d> enc0, enc1, dec0;
  std::shared_ptr<ConvTranspose3d> up;
  MaxPool3d pool{2, 2};
};

}  // namespace sfa::nn
