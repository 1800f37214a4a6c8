#include "nn/init.h"

#include <cmath>

namespace sfa::nn {

void uniform_(Tensor& t, double lo, double hi, Rng& rng) {
  dispatch_float(t.dtype(), "uniform_", [&](auto tag) {
    using T = decltype(tag);
    T* p = t.data<T>();
    for (int64_t i = 0; i < t.numel(); ++i) p[i] = (T)rng.uniform(lo, hi);
  });
}

void normal_(Tensor& t, double mean, double std, Rng& rng) {
  dispatch_float(t.dtype(), "normal_", [&](auto tag) {
    using T = decltype(tag);
    T* p = t.data<T>();
    for (int64_t i = 0; i < t.numel(); ++i) p[i] = (T)(mean + std * rng.normal());
  });
}

void kaiming_uniform_(Tensor& t, int64_t fan_in, double a, Rng& rng) {
  const double gain = std::sqrt(2.0 / (1 + a * a));
  const double bound = gain * std::sqrt(3.0 / (double)std::max<int64_t>(fan_in, 1));
  uniform_(t, -bound, bound, rng);
}

void xavier_uniform_(Tensor& t, int64_t fan_in, int64_t fan_out, Rng& rng) {
  const double bound = std::sqrt(6.0 / (double)std::max<int64_t>(fan_in + fan_out, 1));
  uniform_(t, -bound, bound, rng);
}

}  // namespace sfa::nn
