// Activation modules (stateless wrappers of the tensor ops) for layer stacks that hold Modules.
#pragma once
#include "nn/module.h"
#include "tensor/ops.h"

namespace sfa::nn {

class ReLU : public Module {
 public:
  Tensor forward(const Tensor& x) const { return relu(x); }
};

class LeakyReLU : public Module {
 public:
  explicit LeakyReLU(double negative_slope = 0.01) : negative_slope(negative_slope) {}
  Tensor forward(const Tensor& x) const { return leaky_relu(x, negative_slope); }
  double negative_slope;
};

}  // namespace sfa::nn
