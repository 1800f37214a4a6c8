// 3D transposed convolution ("deconvolution") kernels on raw NCDHW buffers, weight [Cin, Cout, k, k, k] as in
// PyTorch's ConvTranspose3d. A transposed convolution is the adjoint of a convolution, so each pass is one of the
// convolution kernels with the roles of input and output swapped (see conv3d.h): forward = conv grad-input,
// grad input = conv forward, grad weight = conv grad-weight. Output size (in-1)*s - 2p + k + output_padding.
#pragma once
#include <cstdint>
#include <string>

#include "nn/kernels/conv3d.h"

namespace sfa::nn::kernels {

struct ConvTranspose3dGeometry {
  int64_t batch = 0, in_channels = 0, out_channels = 0;
  int64_t in_d = 0, in_h = 0, in_w = 0;
  int64_t kernel = 1, stride = 1, padding = 0, output_padding = 0;
  int64_t out_d = 0, out_h = 0, out_w = 0;

  // Validates (output_padding < stride, output size >= 1); throws std::invalid_argument starting with `who`.
  static ConvTranspose3dGeometry make(const std::string& who, int64_t batch, int64_t in_channels,
                                      int64_t out_channels, int64_t in_d, int64_t in_h, int64_t in_w, int64_t kernel,
                                      int64_t stride, int64_t padding, int64_t output_padding);
  // The convolution whose adjoint this is: it maps our output grid (out_channels) to our input grid (in_channels).
  Conv3dGeometry as_conv() const;
  int64_t in_spatial() const { return in_d * in_h * in_w; }
  int64_t out_spatial() const { return out_d * out_h * out_w; }
  int64_t weight_numel() const { return in_channels * out_channels * kernel * kernel * kernel; }
};

template <typename T>
void conv_transpose3d_forward(const ConvTranspose3dGeometry& g, const T* x, const T* w, const T* bias, T* y);
template <typename T>
void conv_transpose3d_backward_input(const ConvTranspose3dGeometry& g, const T* gy, const T* w, T* gx);
// Overwrites gw (and gb when not null).
template <typename T>
void conv_transpose3d_backward_weight(const ConvTranspose3dGeometry& g, const T* x, const T* gy, T* gw, T* gb);

}  // namespace sfa::nn::kernels
