// Normalisation layers (Modules) over the ops of nn/norm_ops.h, PyTorch semantics and parameter names:
// weight (gamma, init 1), bias (beta, init 0), buffers running_mean (0) / running_var (1). Training mode normalises
// with the batch statistics (biased variance) and updates the running ones with momentum (0.1) and the unbiased
// variance; eval mode normalises with the running statistics. eps = 1e-5.
#pragma once
#include <cstdint>
#include <string>

#include "nn/module.h"

namespace sfa::nn {

// Over x [N, C] or [N, C, L] (per channel C).
class BatchNorm1d : public Module {
 public:
  explicit BatchNorm1d(int64_t num_features, double eps = 1e-5, double momentum = 0.1);
  Tensor forward(const Tensor& x) const;
  int64_t num_features;
  double eps, momentum;
  Tensor weight, bias, running_mean, running_var;
};

// Over x [N, C, D, H, W].
class BatchNorm3d : public Module {
 public:
  explicit BatchNorm3d(int64_t num_features, double eps = 1e-5, double momentum = 0.1);
  Tensor forward(const Tensor& x) const;
  int64_t num_features;
  double eps, momentum;
  Tensor weight, bias, running_mean, running_var;
};

// Over the last dim of x [..., D].
class LayerNorm : public Module {
 public:
  explicit LayerNorm(int64_t normalized_size, double eps = 1e-5);
  Tensor forward(const Tensor& x) const;
  int64_t normalized_size;
  double eps;
  Tensor weight, bias;
};

// Over groups of C / groups channels of x [N, C, *].
class GroupNorm : public Module {
 public:
  GroupNorm(int64_t groups, int64_t num_channels, double eps = 1e-5);
  Tensor forward(const Tensor& x) const;
  int64_t groups, num_channels;
  double eps;
  Tensor weight, bias;
};

}  // namespace sfa::nn
