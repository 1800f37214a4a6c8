// Differentiable 3D CNN ops on NCDHW Tensors (float32 or float64), each ONE autograd op over a kernel of
// nn/kernels/conv3d*.h or pool3d.h: the forward runs the kernel, the backward lambda beside it runs the backward
// kernels. Shape errors throw std::invalid_argument naming `layer` (the calling module's name) and both shapes.
#pragma once
#include <cstdint>
#include <string>

#include "nn/init.h"
#include "nn/module.h"
#include "tensor/tensor.h"

namespace sfa::nn {

// x [N, Cin, D, H, W], weight [Cout, Cin, k, k, k], bias [Cout] or undefined.
Tensor conv3d(const Tensor& x, const Tensor& weight, const Tensor& bias, int64_t stride = 1, int64_t padding = 0,
              const std::string& layer = "conv3d");

// x [N, Cin, D, H, W], weight [Cin, Cout, k, k, k] (PyTorch's ConvTranspose3d layout), bias [Cout] or undefined.
// Output size (in - 1) * stride - 2 * padding + k + output_padding.
Tensor conv_transpose3d(const Tensor& x, const Tensor& weight, const Tensor& bias, int64_t stride = 2,
                        int64_t padding = 0, int64_t output_padding = 0,
                        const std::string& layer = "conv_transpose3d");

// Max over kernel^3 windows every `stride` voxels (no padding, floor mode). Gradient to the first maximum.
Tensor max_pool3d(const Tensor& x, int64_t kernel = 2, int64_t stride = 2, const std::string& layer = "max_pool3d");

// ---- layers (Modules; parameter names weight / bias as PyTorch, PyTorch's default initialisation) ----

// weight [out, in, k, k, k] ~ kaiming_uniform(a = sqrt(5)), bias [out] ~ U(+-1/sqrt(in * k^3)).
class Conv3d : public Module {
 public:
  Conv3d(int64_t in_channels, int64_t out_channels, int64_t kernel, int64_t stride, int64_t padding, bool bias,
         Rng& rng);
  Tensor forward(const Tensor& x) const;  // [N, in, D, H, W] -> [N, out, OD, OH, OW]
  std::string name() const;               // "Conv3d(21->16, k3, s1, p1)", used in error messages
  int64_t in_channels, out_channels, kernel, stride, padding;
  Tensor weight, bias;  // bias undefined when built without
};

// weight [in, out, k, k, k] (fan_in = out * k^3, as PyTorch computes it for transposed convolutions).
class ConvTranspose3d : public Module {
 public:
  ConvTranspose3d(int64_t in_channels, int64_t out_channels, int64_t kernel, int64_t stride, int64_t padding,
                  int64_t output_padding, bool bias, Rng& rng);
  Tensor forward(const Tensor& x) const;
  std::string name() const;
  int64_t in_channels, out_channels, kernel, stride, padding, output_padding;
  Tensor weight, bias;
};

class MaxPool3d : public Module {
 public:
  explicit MaxPool3d(int64_t kernel = 2, int64_t stride = 2) : kernel(kernel), stride(stride) {}
  Tensor forward(const Tensor& x) const;
  int64_t kernel, stride;
};

}  // namespace sfa::nn
