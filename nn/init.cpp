#include "nn/init.h"

#include <cmath>

namespace sfa::nn {

uint64_t Rng::next_u64() {  // splitmix64
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double Rng::uniform() { return (next_u64() >> 11) * (1.0 / 9007199254740992.0); }
double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
double Rng::normal() {
  const double u1 = 1.0 - uniform(), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
int64_t Rng::randint(int64_t n) { return n <= 0 ? 0 : (int64_t)(next_u64() % (uint64_t)n); }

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
