// Differentiable normalisation ops (functional form; the layers in nn/norm.h hold parameters and running stats).
// Each is ONE autograd op over a kernel of nn/kernels/norm.h. PyTorch semantics: biased batch variance for
// normalising, unbiased for the running variance; eps inside the square root.
#pragma once
#include <string>

#include "tensor/tensor.h"

namespace sfa::nn {

// x [N, C, *] (2 to 6 dims). training: normalise with the batch statistics over N and * and, when running_mean /
// running_var are defined, update them in place with `momentum`. Eval (training = false) with defined running
// stats: normalise with them (gradient flows through as a fixed affine map). gamma, beta [C] or undefined.
Tensor batch_norm(const Tensor& x, const Tensor& gamma, const Tensor& beta, Tensor running_mean, Tensor running_var,
                  bool training, double momentum = 0.1, double eps = 1e-5, const std::string& layer = "batch_norm");

// Normalise over the last dim of x [..., D]; gamma, beta [D] or undefined.
Tensor layer_norm(const Tensor& x, const Tensor& gamma, const Tensor& beta, double eps = 1e-5,
                  const std::string& layer = "layer_norm");

// x [N, C, *], `groups` dividing C; gamma, beta [C] or undefined.
Tensor group_norm(const Tensor& x, int64_t groups, const Tensor& gamma, const Tensor& beta, double eps = 1e-5,
                  const std::string& layer = "group_norm");

}  // namespace sfa::nn
