#include "models/action_nets.h"

#include <cmath>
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

int64_t push_output_channels(PushHead head) { return head == PushHead::Flow ? 3 : 4; }

namespace {

int64_t check_push_output(const Tensor& output, PushHead head) {
  const int64_t c = push_output_channels(head);
  if (output.dim() != 2 || output.size(1) != c)
    throw std::invalid_argument("push output: expected [N, " + std::to_string(c) + "] for head " +
                                push_head_name(head) + ", got " + output.str());
  return c;
}

}  // namespace

PushNet::PushNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Push) {
  backbone = register_module("backbone", std::make_shared<nn::PointTransformerSeg>(
                                             point_transformer_config(config, kPushInputChannels,
                                                                      push_output_channels(config.push_head)),
                                             rng));
}

PushOutput split_push_output(const Tensor& output, PushHead head) {
  check_push_output(output, head);
  if (head == PushHead::Flow) return {Tensor(), output};
  return {narrow(output, 1, 0, 1), narrow(output, 1, 1, 3)};
}

std::vector<double> push_scores(const Tensor& output, PushHead head) {
  const int64_t c = check_push_output(output, head);
  const float* o = output.data<float>();
  std::vector<double> s(static_cast<size_t>(output.size(0)));
  for (size_t i = 0; i < s.size(); ++i) {
    const float* f = o + c * i + (c - 3);
    const double m = std::sqrt(double(f[0]) * f[0] + double(f[1]) * f[1] + double(f[2]) * f[2]);
    s[i] = head == PushHead::Flow ? m : m / (1.0 + std::exp(-static_cast<double>(o[c * i])));
  }
  return s;
}

Tensor PushNet::forward(const PointBatch& b) const {
  check_batch("PushNet", b, kPushInputChannels);
  return backbone->forward(b.p, b.x, b.offsets);
}

Tensor PushNet::forward(const PointInput& cloud) const { return forward(batch_points({cloud})); }

}  // namespace sfa::models
