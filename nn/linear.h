// Linear (y = x Wᵀ + b over the last dim, PyTorch layout W [out, in]) and the MLP helper.
#pragma once
#include <memory>
#include <vector>

#include "nn/init.h"
#include "nn/module.h"

namespace sfa::nn {

class Linear : public Module {
 public:
  Linear(int64_t in, int64_t out, bool bias, Rng& rng);
  Tensor forward(const Tensor& x) const;  // x [..., in] → [..., out]
  int64_t in_features, out_features;
  Tensor weight, bias;  // bias undefined when built without
};

// Linear → ReLU → ... → Linear (no activation after the last layer). widths = {in, h1, ..., out}.
class MLP : public Module {
 public:
  MLP(const std::vector<int64_t>& widths, Rng& rng);
  Tensor forward(const Tensor& x) const;
  std::vector<std::shared_ptr<Linear>> layers;
};

}  // namespace sfa::nn
