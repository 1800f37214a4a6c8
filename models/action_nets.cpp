#include "models/action_nets.h"

#include <stdexcept>
#include <string>

#include "tensor/ops.h"

namespace sfa::models {

nn::PointTransformerConfig point_transformer_config(const ModelConfig& c, int64_t in_channels, int64_t out_channels) {
  nn::PointTransformerConfig pt;
  pt.in_channels = in_channels;
  pt.out_channels = out_channels;
  pt.planes = c.point.planes;
  pt.blocks = c.point.blocks;
  pt.strides = c.point.strides;
  pt.nsample = c.point.nsample;
  pt.share_planes = c.point.share_planes;
  return pt;
}

namespace {

void check_batch(const char* net, const PointBatch& b, int64_t channels) {
  if (b.channels() != channels || !b.p.defined() || b.p.dim() != 2)
    throw std::invalid_argument(std::string(net) + ": expected " + std::to_string(channels) +
                                " input channels (xyz + " + std::to_string(channels - 3) + " features), got " +
                                std::to_string(b.channels()));
}

}  // namespace

HoldNet::HoldNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Hold) {
  backbone = register_module("backbone", std::make_shared<nn::PointTransformerSeg>(
                                             point_transformer_config(config, kHoldInputChannels, 1), rng));
}

Tensor HoldNet::forward(const PointBatch& b) const {
  check_batch("HoldNet", b, kHoldInputChannels);
  return reshape(backbone->forward(b.p, b.x, b.offsets), {-1});
}

Tensor HoldNet::forward(const PointInput& cloud) const { return forward(batch_points({cloud})); }

PushNet::PushNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Push) {
  backbone = register_module("backbone", std::make_shared<nn::PointTransformerSeg>(
                                             point_transformer_config(config, kPushInputChannels, 3), rng));
}

Tensor PushNet::forward(const PointBatch& b) const {
  check_batch("PushNet", b, kPushInputChannels);
  return backbone->forward(b.p, b.x, b.offsets);
}

Tensor PushNet::forward(const PointInput& cloud) const { return forward(batch_points({cloud})); }

}  // namespace sfa::models
