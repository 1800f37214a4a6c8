// A general 3D U-Net (the backbone of the aggregation and joint nets, SPEC §4) with any number of levels:
//
//   x ─ enc.0 ─────────────────────────────────────────────── concat ─ dec.0 ─ head (1x1x1 conv) → y
//          └ pool ─ enc.1 ─────────────────────── concat ─ dec.1 ─ up.0 ┘
//                      └ pool ─ ... ─ enc.L-1 ─ up.L-2 ┘
//
// enc.l / dec.l = ConvNormBlock3d (twice: 3x3x3 conv pad 1 → norm → ReLU), enc.l outputs widths[l];
// pool = MaxPool3d(2); up.l = ConvTranspose3d(widths[l+1] → widths[l], kernel 2, stride 2, bias);
// dec.l takes [skip (widths[l]), up (widths[l])] → widths[l]; head = Conv3d(widths[0] → out, k1, bias).
// The grid must be divisible by 2^(L-1) on every axis. With one level it is two conv blocks and the head.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "models/model_config.h"
#include "nn/conv.h"
#include "nn/init.h"
#include "nn/module.h"
#include "nn/norm.h"

namespace sfa::models {

// (Conv3d 3x3x3 pad 1 → norm → ReLU) × 2. The convolutions carry a bias only without normalisation (a bias
// before a norm is cancelled by it). Children: conv1, norm1, conv2, norm2 (norm* absent for Norm::None).
class ConvNormBlock3d : public nn::Module {
 public:
  ConvNormBlock3d(int64_t in_channels, int64_t out_channels, Norm norm, int64_t groups, nn::Rng& rng);
  Tensor forward(const Tensor& x) const;

  Norm norm;
  std::shared_ptr<nn::Conv3d> conv1, conv2;
  std::shared_ptr<nn::BatchNorm3d> bn1, bn2;  // Norm::Batch
  std::shared_ptr<nn::GroupNorm> gn1, gn2;    // Norm::Group

 private:
  Tensor normalise(const Tensor& x, int which) const;
};

struct UNet3dConfig {
  int64_t in_channels = 1;
  int64_t out_channels = 1;
  UNetBackboneConfig backbone;
};

class UNet3d : public nn::Module {
 public:
  UNet3d(const UNet3dConfig& config, nn::Rng& rng);
  // x [N, in, D, H, W] → [N, out, D, H, W]; throws naming the net and the shape for a wrong channel count or a
  // grid not divisible by 2^(levels - 1).
  Tensor forward(const Tensor& x) const;
  std::string name() const;  // "UNet3d(21 -> 7, widths [16, 32, 64], batch)"

  UNet3dConfig config;
  std::vector<std::shared_ptr<ConvNormBlock3d>> enc, dec;  // dec[l] for l < levels - 1
  std::vector<std::shared_ptr<nn::ConvTranspose3d>> up;
  std::shared_ptr<nn::Conv3d> head;
  nn::MaxPool3d pool{2, 2};
};

}  // namespace sfa::models
