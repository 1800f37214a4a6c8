#include "nn/kernels/conv3d_transpose.h"

#include <stdexcept>

namespace sfa::nn::kernels {

ConvTranspose3dGeometry ConvTranspose3dGeometry::make(const std::string& who, int64_t batch, int64_t in_channels,
                                                      int64_t out_channels, int64_t in_d, int64_t in_h,
                                                      int64_t in_w, int64_t kernel, int64_t stride,
                                                      int64_t padding, int64_t output_padding) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(who + ": " + what); };
  if (batch < 1 || in_channels < 1 || out_channels < 1) fail("batch and channel counts must be positive");
  if (kernel < 1 || stride < 1 || padding < 0) fail("kernel and stride must be >= 1 and padding >= 0");
  if (output_padding < 0 || output_padding >= stride) fail("output_padding must be in [0, stride)");
  if (in_d < 1 || in_h < 1 || in_w < 1) fail("input grid must be non-empty");
  ConvTranspose3dGeometry g;
  g.batch = batch;
  g.in_channels = in_channels;
  g.out_channels = out_channels;
  g.in_d = in_d;
  g.in_h = in_h;
  g.in_w = in_w;
  g.kernel = kernel;
  g.stride = stride;
  g.padding = padding;
  g.output_padding = output_padding;
  auto out = [&](int64_t n) { return (n - 1) * stride - 2 * padding + kernel + output_padding; };
  g.out_d = out(in_d);
  g.out_h = out(in_h);
  g.out_w = out(in_w);
  if (g.out_d < 1 || g.out_h < 1 || g.out_w < 1) fail("padding leaves an empty output grid");
  return g;
}

Conv3dGeometry ConvTranspose3dGeometry::as_conv() const {
  // The adjoint convolution maps (out_channels, out grid) -> (in_channels, in grid); with output_padding < stride
  // its output size floor((out + 2p - k)/s) + 1 equals our input size exactly.
  Conv3dGeometry c = Conv3dGeometry::make("ConvTranspose3d", batch, out_channels, in_channels, out_d, out_h, out_w,
                                          kernel, stride, padding);
  if (c.out_d != in_d || c.out_h != in_h || c.out_w != in_w)
    throw std::logic_error("ConvTranspose3d: adjoint convolution grid mismatch");
  return c;
}

template <typename T>
void conv_transpose3d_forward(const ConvTranspose3dGeometry& g, const T* x, const T* w, const T* bias, T* y) {
  // w [Cin_t, Cout_t, k^3] is exactly a conv weight [Cout_conv = Cin_t, Cin_conv = Cout_t, k^3].
  conv3d_backward_input(g.as_conv(), x, w, y);
  if (bias) {
    const int64_t S = g.out_spatial();
#pragma omp parallel for schedule(static) if (g.batch * g.out_channels * S > (1 << 16))
    for (int64_t nc = 0; nc < g.batch * g.out_channels; ++nc) {
      const T b = bias[nc % g.out_channels];
      T* dst = y + nc * S;
      for (int64_t p = 0; p < S; ++p) dst[p] += b;
    }
  }
}

template <typename T>
void conv_transpose3d_backward_input(const ConvTranspose3dGeometry& g, const T* gy, const T* w, T* gx) {
  conv3d_forward<T>(g.as_conv(), gy, w, nullptr, gx);
}

template <typename T>
void conv_transpose3d_backward_weight(const ConvTranspose3dGeometry& g, const T* x, const T* gy, T* gw, T* gb) {
  // Conv weight grad with conv input = gy (our output grid) and conv output grad = x; no conv bias.
  conv3d_backward_weight<T>(g.as_conv(), gy, x, gw, nullptr);
  if (gb) {
    const int64_t S = g.out_spatial();
#pragma omp parallel for schedule(static) if (g.batch * g.out_channels * S > (1 << 16))
    for (int64_t co = 0; co < g.out_channels; ++co) {
      double sum = 0;
      for (int64_t n = 0; n < g.batch; ++n) {
        const T* src = gy + (n * g.out_channels + co) * S;
        for (int64_t p = 0; p < S; ++p) sum += src[p];
      }
      gb[co] = static_cast<T>(sum);
    }
  }
}

#define SFA_CONVT3D_INSTANTIATE(T)                                                                              \
  template void conv_transpose3d_forward<T>(const ConvTranspose3dGeometry&, const T*, const T*, const T*, T*); \
  template void conv_transpose3d_backward_input<T>(const ConvTranspose3dGeometry&, const T*, const T*, T*);    \
  template void conv_transpose3d_backward_weight<T>(const ConvTranspose3dGeometry&, const T*, const T*, T*, T*);
SFA_CONVT3D_INSTANTIATE(float)
SFA_CONVT3D_INSTANTIATE(double)
#undef SFA_CONVT3D_INSTANTIATE

}  // namespace sfa::nn::kernels
