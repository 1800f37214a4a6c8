#include "nn/dropout.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "tensor/ops.h"

namespace sfa::nn {

Dropout::Dropout(double p_, uint64_t seed) : p(p_), rng_(seed) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("Dropout: p = " + std::to_string(p) + " is not in [0, 1]");
}

Tensor Dropout::forward(const Tensor& x) {
  check_defined("Dropout", x);
  if (!is_training() || p == 0.0) return x;
  // mask ∈ {0, 1/(1 − p)}; p = 1 drops everything (PyTorch returns zeros too).
  const double keep_scale = p < 1.0 ? 1.0 / (1.0 - p) : 0.0;
  return dispatch_float(x.dtype(), "Dropout", [&](auto tag) {
    using T = decltype(tag);
    std::vector<T> mask(x.numel());
    for (T& m : mask) m = rng_.uniform() < p ? T(0) : T(keep_scale);
    return x * Tensor::from_vector(mask, x.shape());
  });
}

}  // namespace sfa::nn
