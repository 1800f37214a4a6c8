#include "models/unet3d.h"

#include <stdexcept>

#include "models/unet3d_levels.h"
#include "tensor/ops.h"

namespace sfa::models {

ConvNormBlock3d::ConvNormBlock3d(int64_t cin, int64_t cout, Norm norm_, int64_t groups, nn::Rng& rng)
    : norm(norm_) {
  const bool bias = norm == Norm::None;
  conv1 = register_module("conv1", std::make_shared<nn::Conv3d>(cin, cout, 3, 1, 1, bias, rng));
  if (norm == Norm::Batch) bn1 = register_module("norm1", std::make_shared<nn::BatchNorm3d>(cout));
  if (norm == Norm::Group) gn1 = register_module("norm1", std::make_shared<nn::GroupNorm>(groups, cout));
  conv2 = register_module("conv2", std::make_shared<nn::Conv3d>(cout, cout, 3, 1, 1, bias, rng));
  if (norm == Norm::Batch) bn2 = register_module("norm2", std::make_shared<nn::BatchNorm3d>(cout));
  if (norm == Norm::Group) gn2 = register_module("norm2", std::make_shared<nn::GroupNorm>(groups, cout));
}

Tensor ConvNormBlock3d::normalise(const Tensor& x, int which) const {
  switch (norm) {
    case Norm::Batch: return (which == 1 ? bn1 : bn2)->forward(x);
    case Norm::Group: return (which == 1 ? gn1 : gn2)->forward(x);
    case Norm::None: return x;
  }
  return x;
}

Tensor ConvNormBlock3d::forward(const Tensor& x) const {
  const Tensor h = relu(normalise(conv1->forward(x), 1));
  return relu(normalise(conv2->forward(h), 2));
}

UNet3d::UNet3d(const UNet3dConfig& c, nn::Rng& rng) : config(c) {
  check_unet3d_config(c, "UNet3d");
  const auto& b = c.backbone;
  auto enc_group = register_module("enc", std::make_shared<nn::ModuleGroup>());
  auto up_group = register_module("up", std::make_shared<nn::ModuleGroup>());
  auto dec_group = register_module("dec", std::make_shared<nn::ModuleGroup>());
  build_unet3d_levels(
      c, *enc_group, *up_group, *dec_group, enc, up, dec,
      [&](int64_t in, int64_t out) { return std::make_shared<ConvNormBlock3d>(in, out, b.norm, b.groups, rng); },
      [&](int64_t in, int64_t out) { return std::make_shared<nn::ConvTranspose3d>(in, out, 2, 2, 0, 0, true, rng); });
  head = register_module("head", std::make_shared<nn::Conv3d>(b.widths[0], c.out_channels, 1, 1, 0, true, rng));
}

std::string UNet3d::name() const { return unet3d_name("UNet3d", config); }

Tensor UNet3d::forward(const Tensor& x) const {
  if (!x.defined() || x.dim() != 5 || x.size(1) != config.in_channels)
    throw std::invalid_argument(name() + ": expected input [N, " + std::to_string(config.in_channels) +
                                ", D, H, W], got " + (x.defined() ? shape_str(x.shape()) : std::string("undefined")));
  const size_t L = enc.size();
  const int64_t factor = int64_t{1} << (L - 1);
  if (x.size(2) % factor || x.size(3) % factor || x.size(4) % factor)
    throw std::invalid_argument(name() + ": grid of input " + shape_str(x.shape()) + " must be a multiple of " +
                                std::to_string(factor) + " on every axis (" + std::to_string(L - 1) +
                                " 2x pooling levels)");
  std::vector<Tensor> skips;
  Tensor h = x;
  for (size_t l = 0; l < L; ++l) {
    if (l > 0) h = pool.forward(h);
    h = enc[l]->forward(h);
    skips.push_back(h);
  }
  for (size_t l = L - 1; l-- > 0;) h = dec[l]->forward(concat({skips[l], up[l]->forward(h)}, 1));
  return head->forward(h);
}

}  // namespace sfa::models
