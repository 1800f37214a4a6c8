#include "models/volume_nets.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "tensor/ops.h"

namespace sfa::models {

namespace {

UNet3dConfig unet_config(const ModelConfig& c, int64_t in, int64_t out) {
  UNet3dConfig u;
  u.in_channels = in;
  u.out_channels = out;
  u.backbone = c.unet;
  return u;
}

void check_grid_input(const char* net, const Tensor& x, int64_t channels, int64_t v) {
  if (!x.defined() || x.dim() != 5 || x.size(1) != channels || x.size(2) != v || x.size(3) != v || x.size(4) != v)
    throw std::invalid_argument(std::string(net) + ": expected input [N, " + std::to_string(channels) + ", " +
                                std::to_string(v) + ", " + std::to_string(v) + ", " + std::to_string(v) +
                                "] (the config's grid), got " +
                                (x.defined() ? shape_str(x.shape()) : std::string("undefined")));
}

}  // namespace

AggregationNet::AggregationNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Aggregation) {
  unet = register_module("unet", std::make_shared<UNet3d>(
                                     unet_config(config, kAggregationInputChannels, kHistoryChannels), rng));
}

Tensor AggregationNet::forward(const Tensor& x) const {
  check_grid_input("AggregationNet", x, kAggregationInputChannels, config().grid.resolution);
  return unet->forward(x);
}

JointNet::JointNet(const ModelConfig& config, nn::Rng& rng) : Net(config, NetKind::Joint) {
  unet = register_module("unet", std::make_shared<UNet3d>(
                                     unet_config(config, kJointInputChannels, kJointOutputChannels), rng));
}

Tensor JointNet::forward(const Tensor& x) const {
  check_grid_input("JointNet", x, kJointInputChannels, config().grid.resolution);
  return unet->forward(x);
}

Tensor unit_vectors(const Tensor& v, int dim, double eps) {
  const Tensor sq = sum(v * v, {dim}, true);
  return v / sqrt(clamp(sq, eps * eps, std::numeric_limits<double>::infinity()));
}

JointPrediction split_joint_output(const Tensor& out) {
  if (!out.defined() || out.dim() < 2 || (out.dim() != 4 && out.dim() != 5))
    throw std::invalid_argument("split_joint_output: expected [N, 5, v, v, v] or [5, v, v, v], got " +
                                (out.defined() ? out.str() : std::string("undefined")));
  const int cdim = out.dim() == 5 ? 1 : 0;
  if (out.size(cdim) != kJointOutputChannels)
    throw std::invalid_argument("split_joint_output: expected " + std::to_string(kJointOutputChannels) +
                                " channels, got " + shape_str(out.shape()));
  JointPrediction p;
  p.type_logit = narrow(out, cdim, 0, 1);
  p.axis = unit_vectors(narrow(out, cdim, 1, 3), cdim);
  p.pivot_distance = narrow(out, cdim, 4, 1);
  return p;
}

}  // namespace sfa::models
