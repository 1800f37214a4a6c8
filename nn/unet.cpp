#include "nn/unet.h"

#include <stdexcept>
#include <string>

#include "tensor/ops.h"

namespace sfa::nn {

ConvBlock3d::ConvBlock3d(int64_t cin, int64_t cout, Rng& rng) {
  conv1 = register_module("conv1", std::make_shared<Conv3d>(cin, cout, 3, 1, 1, false, rng));
  bn1 = register_module("bn1", std::make_shared<BatchNorm3d>(cout));
  conv2 = register_module("conv2", std::make_shared<Conv3d>(cout, cout, 3, 1, 1, false, rng));
  bn2 = register_module("bn2", std::make_shared<BatchNorm3d>(cout));
}

Tensor ConvBlock3d::forward(const Tensor& x) const {
  Tensor h = relu(bn1->forward(conv1->forward(x)));
  return relu(bn2->forward(conv2->forward(h)));
}

UNet3dBlock::UNet3dBlock(const UNet3dBlockConfig& c, Rng& rng) : config(c) {
  if (c.in_channels < 1 || c.width0 < 1 || c.width1 < 1)
    throw std::invalid_argument("UNet3dBlock: in_channels and widths must be positive");
  enc0 = register_module("enc0", std::make_shared<ConvBlock3d>(c.in_channels, c.width0, rng));
  enc1 = register_module("enc1", std::make_shared<ConvBlock3d>(c.width0, c.width1, rng));
  up = register_module("up", std::make_shared<ConvTranspose3d>(c.width1, c.width0, 2, 2, 0, 0, true, rng));
  dec0 = register_module("dec0", std::make_shared<ConvBlock3d>(2 * c.width0, c.width0, rng));
}

Tensor UNet3dBlock::forward(const Tensor& x) const {
  const std::string who = "UNet3dBlock(" + std::to_string(config.in_channels) + ", " +
                          std::to_string(config.width0) + ", " + std::to_string(config.width1) + ")";
  if (!x.defined() || x.dim() != 5 || x.size(1) != config.in_channels)
    throw std::invalid_argument(who + ": expected input [N, " + std::to_string(config.in_channels) +
                                ", D, H, W], got " + (x.defined() ? shape_str(x.shape()) : std::string("undefined")));
  if (x.size(2) % 2 || x.size(3) % 2 || x.size(4) % 2)
    throw std::invalid_argument(who + ": grid of input " + shape_str(x.shape()) +
                                " must be even on every axis (one 2x pooling level)");
  Tensor skip = enc0->forward(x);
  Tensor coarse = enc1->forward(pool.forward(skip));
  return dec0->forward(concat({skip, up->forward(coarse)}, 1));
}

}  // namespace sfa::nn
