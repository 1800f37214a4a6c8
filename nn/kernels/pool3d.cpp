#include "nn/kernels/pool3d.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sfa::nn::kernels {

MaxPool3dGeometry MaxPool3dGeometry::make(const std::string& who, int64_t batch, int64_t channels, int64_t in_d,
                                          int64_t in_h, int64_t in_w, int64_t kernel, int64_t stride) {
  if (batch < 1 || channels < 1) throw std::invalid_argument(who + ": batch and channels must be positive");
  if (kernel < 1 || stride < 1) throw std::invalid_argument(who + ": kernel and stride must be >= 1");
  if (in_d < kernel || in_h < kernel || in_w < kernel)
    throw std::invalid_argument(who + ": input " + std::to_string(in_d) + "x" + std::to_string(in_h) + "x" +
                                std::to_string(in_w) + " is smaller than the window " + std::to_string(kernel));
  MaxPool3dGeometry g;
  g.batch = batch;
  g.channels = channels;
  g.in_d = in_d;
  g.in_h = in_h;
  g.in_w = in_w;
  g.kernel = kernel;
  g.stride = stride;
  g.out_d = (in_d - kernel) / stride + 1;
  g.out_h = (in_h - kernel) / stride + 1;
  g.out_w = (in_w - kernel) / stride + 1;
  return g;
}

template <typename T>
void max_pool3d_forward(const MaxPool3dGeometry& g, const T* x, T* y, int64_t* argmax) {
  const int64_t IS = g.in_spatial(), OS = g.out_spatial(), HW = g.in_h * g.in_w, k = g.kernel, s = g.stride;
#pragma omp parallel for schedule(static) if (g.batch * g.channels * IS > (1 << 16))
  for (int64_t plane = 0; plane < g.batch * g.channels; ++plane) {
    const T* src = x + plane * IS;
    T* dst = y + plane * OS;
    int64_t* arg = argmax + plane * OS;
    for (int64_t od = 0; od < g.out_d; ++od)
      for (int64_t oh = 0; oh < g.out_h; ++oh)
        for (int64_t ow = 0; ow < g.out_w; ++ow) {
          int64_t best = (od * s) * HW + (oh * s) * g.in_w + ow * s;
          T best_value = src[best];
          for (int64_t kd = 0; kd < k; ++kd)
            for (int64_t kh = 0; kh < k; ++kh)
              for (int64_t kw = 0; kw < k; ++kw) {
                const int64_t i = (od * s + kd) * HW + (oh * s + kh) * g.in_w + ow * s + kw;
                // NaN wins and stays, as in PyTorch.
                if (src[i] > best_value || (std::isnan(src[i]) && !std::isnan(best_value))) {
                  best_value = src[i];
                  best = i;
                }
              }
          const int64_t o = (od * g.out_h + oh) * g.out_w + ow;
          dst[o] = best_value;
          arg[o] = best;
        }
  }
}

template <typename T>
void max_pool3d_backward(const MaxPool3dGeometry& g, const T* gy, const int64_t* argmax, T* gx) {
  const int64_t IS = g.in_spatial(), OS = g.out_spatial();
#pragma omp parallel for schedule(static) if (g.batch * g.channels * IS > (1 << 16))
  for (int64_t plane = 0; plane < g.batch * g.channels; ++plane) {
    T* dst = gx + plane * IS;
    std::fill(dst, dst + IS, T(0));
    const T* src = gy + plane * OS;
    const int64_t* arg = argmax + plane * OS;
    for (int64_t o = 0; o < OS; ++o) dst[arg[o]] += src[o];
  }
}

template void max_pool3d_forward<float>(const MaxPool3dGeometry&, const float*, float*, int64_t*);
template void max_pool3d_forward<double>(const MaxPool3dGeometry&, const double*, double*, int64_t*);
template void max_pool3d_backward<float>(const MaxPool3dGeometry&, const float*, const int64_t*, float*);
template void max_pool3d_backward<double>(const MaxPool3dGeometry&, const double*, const int64_t*, double*);

}  // namespace sfa::nn::kernels
