#include "nn/norm.h"

#include <stdexcept>

#include "nn/norm_ops.h"

namespace sfa::nn {

namespace {

struct BatchNormState {
  Tensor weight, bias, running_mean, running_var;
};

BatchNormState make_batch_norm_state(int64_t c, const char* layer) {
  if (c < 1) throw std::invalid_argument(std::string(layer) + ": num_features must be positive");
  return {Tensor::ones({c}), Tensor::zeros({c}), Tensor::zeros({c}), Tensor::ones({c})};
}

std::string layer_name(const char* kind, int64_t c) { return std::string(kind) + "(" + std::to_string(c) + ")"; }

}  // namespace

BatchNorm1d::BatchNorm1d(int64_t c, double eps_, double momentum_) : num_features(c), eps(eps_), momentum(momentum_) {
  auto s = make_batch_norm_state(c, "BatchNorm1d");
  weight = register_parameter("weight", s.weight);
  bias = register_parameter("bias", s.bias);
  running_mean = register_buffer("running_mean", s.running_mean);
  running_var = register_buffer("running_var", s.running_var);
}

Tensor BatchNorm1d::forward(const Tensor& x) const {
  const std::string layer = layer_name("BatchNorm1d", num_features);
  if (!x.defined() || (x.dim() != 2 && x.dim() != 3))
    throw std::invalid_argument(layer + ": expected input [N, " + std::to_string(num_features) + "] or [N, " +
                                std::to_string(num_features) + ", L], got " +
                                (x.defined() ? shape_str(x.shape()) : std::string("undefined")));
  return batch_norm(x, weight, bias, running_mean, running_var, is_training(), momentum, eps, layer);
}

BatchNorm3d::BatchNorm3d(int64_t c, double eps_, double momentum_) : num_features(c), eps(eps_), momentum(momentum_) {
  auto s = make_batch_norm_state(c, "BatchNorm3d");
  weight = register_parameter("weight", s.weight);
  bias = register_parameter("bias", s.bias);
  running_mean = register_buffer("running_mean", s.running_mean);
  running_var = register_buffer("running_var", s.running_var);
}

Tensor BatchNorm3d::forward(const Tensor& x) const {
  const std::string layer = layer_name("BatchNorm3d", num_features);
  if (!x.defined() || x.dim() != 5)
    throw std::invalid_argument(layer + ": expected input [N, " + std::to_string(num_features) +
                                ", D, H, W], got " + (x.defined() ? shape_str(x.shape()) : std::string("undefined")));
  return batch_norm(x, weight, bias, running_mean, running_var, is_training(), momentum, eps, layer);
}

LayerNorm::LayerNorm(int64_t d, double eps_) : normalized_size(d), eps(eps_) {
  if (d < 1) throw std::invalid_argument("LayerNorm: normalized size must be positive");
  weight = register_parameter("weight", Tensor::ones({d}));
  bias = register_parameter("bias", Tensor::zeros({d}));
}

Tensor LayerNorm::forward(const Tensor& x) const {
  return layer_norm(x, weight, bias, eps, layer_name("LayerNorm", normalized_size));
}

GroupNorm::GroupNorm(int64_t g, int64_t c, double eps_) : groups(g), num_channels(c), eps(eps_) {
  if (g < 1 || c < 1 || c % g != 0)
    throw std::invalid_argument("GroupNorm: " + std::to_string(g) + " groups must divide " + std::to_string(c) +
                                " channels");
  weight = register_parameter("weight", Tensor::ones({c}));
  bias = register_parameter("bias", Tensor::zeros({c}));
}

Tensor GroupNorm::forward(const Tensor& x) const {
  return group_norm(x, groups, weight, bias, eps,
                    "GroupNorm(" + std::to_string(groups) + ", " + std::to_string(num_channels) + ")");
}

}  // namespace sfa::nn
