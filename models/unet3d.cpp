#include "models/unet3d.h"

#include <stdexcept>

#include "nn/point_transformer.h"  // nn::ModuleGroup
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
  const auto& b = c.backbone;
  if (c.in_channels < 1 || c.out_channels < 1 || b.widths.empty())
    throw std::invalid_argument("UNet3d: in/out channels must be positive and widths non-empty");
  const size_t L = b.widths.size();
  auto enc_group = register_module("enc", std::make_shared<nn::ModuleGroup>());
  auto up_group = register_module("up", std::make_shared<nn::ModuleGroup>());
  auto dec_group = register_module("dec", std::make_shared<nn::ModuleGroup>());
  int64_t in = c.in_channels;
  for (size_t l = 0; l < L; ++l) {
    enc.push_back(enc_group->add(std::to_string(l),
                                 std::make_shared<ConvNormBlock3d>(in, b.widths[l], b.norm, b.groups, rng)));
    in = b.widths[l];
  }
  for (size_t l = 0; l + 1 < L; ++l) {
    up.push_back(up_group->add(std::to_string(l), std::make_shared<nn::ConvTranspose3d>(
                                                      b.widths[l + 1], b.widths[l], 2, 2, 0, 0, true, rng)));
    dec.push_back(dec_group->add(
        std::to_string(l), std::make_shared<ConvNormBlock3d>(2 * b.widths[l], b.widths[l], b.norm, b.groups, rng)));
  }
  head = register_module("head", std::make_shared<nn::Conv3d>(b.widths[0], c.out_channels, 1, 1, 0, true, rng));
}

std::string UNet3d::name() const {
  std::string w;
  for (int64_t x : config.backbone.widths) w += (w.empty() ? "" : ", ") + std::to_string(x);
  return "UNet3d(" + std::to_string(config.in_channels) + " -> " + std::to_string(config.out_channels) +
         ", widths [" + w + "], " + norm_name(config.backbone.norm) + ")";
}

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
