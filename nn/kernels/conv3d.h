// 3D convolution kernels on raw NCDHW buffers: forward, grad input, grad weight (+ grad bias).
//
// Cubic kernels only (k×k×k, same stride and padding on every axis), weight layout [Cout, Cin, k, k, k] as in
// PyTorch. Stride 1 in float on AVX-512 runs Winograd (conv3d_winograd.h) for the 3x3x3 forward and the direct
// register-tiled kernels (conv3d_direct.h) for the rest; grad input is the forward of the flipped kernel. Everything
// else (double, stride 2, no AVX-512) runs implicit-GEMM views or tiled im2col + Eigen GEMM, parallel over tiles
// with OpenMP. No whole-grid column buffer is ever built; work splits depend only on the shapes, never on the
// thread count, so results are bit-identical for any OMP_NUM_THREADS. Templated on the scalar: float for the product, double for finite-difference tests.
#pragma once
#include <cstdint>
#include <string>

namespace sfa::nn::kernels {

struct Conv3dGeometry {
  int64_t batch = 0, in_channels = 0, out_channels = 0;
  int64_t in_d = 0, in_h = 0, in_w = 0;
  int64_t kernel = 1, stride = 1, padding = 0;
  int64_t out_d = 0, out_h = 0, out_w = 0;  // floor((in + 2p - k) / s) + 1, as PyTorch

  // Validates and fills the output size; throws std::invalid_argument starting with `who` on a bad geometry.
  static Conv3dGeometry make(const std::string& who, int64_t batch, int64_t in_channels, int64_t out_channels,
                             int64_t in_d, int64_t in_h, int64_t in_w, int64_t kernel, int64_t stride,
                             int64_t padding);
  int64_t in_spatial() const { return in_d * in_h * in_w; }
  int64_t out_spatial() const { return out_d * out_h * out_w; }
  int64_t kernel_volume() const { return kernel * kernel * kernel; }
  int64_t weight_numel() const { return out_channels * in_channels * kernel_volume(); }
};

// y[N, Cout, OD, OH, OW] = conv(x[N, Cin, D, H, W], w) + bias (bias may be null).
template <typename T>
void conv3d_forward(const Conv3dGeometry& g, const T* x, const T* w, const T* bias, T* y);

// gx[N, Cin, D, H, W] = d(loss)/dx given gy = d(loss)/dy. Overwrites gx. Written as a gather over gy (each tile
// of input positions collects from the outputs it fed), so tiles never write the same voxel.
template <typename T>
void conv3d_backward_input(const Conv3dGeometry& g, const T* gy, const T* w, T* gx);

// gw[Cout, Cin, k, k, k] = d(loss)/dw, gb[Cout] = d(loss)/dbias (gb may be null). Overwrites both. Partial sums
// are kept per fixed chunk of tiles and added in chunk order, so the sum order does not depend on threads.
template <typename T>
void conv3d_backward_weight(const Conv3dGeometry& g, const T* x, const T* gy, T* gw, T* gb);

// Number of positions per im2col tile for a column height of `rows` (exposed for the benchmark's report).
int64_t conv3d_tile_columns(int64_t rows);

}  // namespace sfa::nn::kernels
