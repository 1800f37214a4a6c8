// What the dense UNet3d and the SparseUNet3d share: their config check, their name, and the order in which their
// levels are built (unet3d.h draws the layout). One order fixes both the RNG draws of the initialisation and the
// parameter names (enc.l, up.l, dec.l) that checkpoints store.
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/unet3d.h"
#include "nn/point_transformer.h"  // nn::ModuleGroup

namespace sfa::models {

// Throws "<kind>: in/out channels must be positive and widths non-empty".
inline void check_unet3d_config(const UNet3dConfig& c, const std::string& kind) {
  if (c.in_channels < 1 || c.out_channels < 1 || c.backbone.widths.empty())
    throw std::invalid_argument(kind + ": in/out channels must be positive and widths non-empty");
}

// "<kind>(21 -> 7, widths [16, 32, 64], batch)"
inline std::string unet3d_name(const std::string& kind, const UNet3dConfig& c) {
  std::string w;
  for (int64_t x : c.backbone.widths) w += (w.empty() ? "" : ", ") + std::to_string(x);
  return kind + "(" + std::to_string(c.in_channels) + " -> " + std::to_string(c.out_channels) + ", widths [" + w +
         "], " + norm_name(c.backbone.norm) + ")";
}

// Encoder blocks 0..L-1 (block(in, widths[l])), then per level l < L-1 the up-convolution
// up_conv(widths[l+1], widths[l]) and the decoder block block(2 widths[l], widths[l]), each added to its group.
template <class Block, class Up, class MakeBlock, class MakeUp>
void build_unet3d_levels(const UNet3dConfig& c, nn::ModuleGroup& enc_group, nn::ModuleGroup& up_group,
                         nn::ModuleGroup& dec_group, std::vector<std::shared_ptr<Block>>& enc,
                         std::vector<std::shared_ptr<Up>>& up, std::vector<std::shared_ptr<Block>>& dec,
                         MakeBlock block, MakeUp up_conv) {
  const std::vector<int64_t>& widths = c.backbone.widths;
  int64_t in = c.in_channels;
  for (size_t l = 0; l < widths.size(); ++l) {
    enc.push_back(enc_group.add(std::to_string(l), block(in, widths[l])));
    in = widths[l];
  }
  for (size_t l = 0; l + 1 < widths.size(); ++l) {
    up.push_back(up_group.add(std::to_string(l), up_conv(widths[l + 1], widths[l])));
    dec.push_back(dec_group.add(std::to_string(l), block(2 * widths[l], widths[l])));
  }
}

}  // namespace sfa::models
