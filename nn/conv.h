// Differentiable 3D CNN ops on NCDHW Tensors (float32 or float64), each ONE autograd op over a kernel of
// nn/kernels/conv3d*.h or pool3d.h: the forward runs the kernel, the backward lambda beside it runs the backward
// kernels. Shape errors throw std::invalid_argument naming `layer` (the calling module's name) and both shapes.
#pragma once
#include <cstdint>
#include <string>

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

}  // namespace sfa::nn
