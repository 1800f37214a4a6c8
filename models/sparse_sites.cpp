#include "models/sparse_sites.h"

#include <algorithm>
#include <stdexcept>

namespace sfa::models {

namespace {

// In place, along one axis of a [N, D, H, W] mask of 0/1: m[p] = max over |q − p| ≤ r along that axis.
void grow_axis(std::vector<uint8_t>& m, int64_t outer, int64_t len, int64_t inner, int64_t r) {
  std::vector<uint8_t> line(static_cast<size_t>(len));
  for (int64_t o = 0; o < outer; ++o)
    for (int64_t i = 0; i < inner; ++i) {
      uint8_t* base = m.data() + o * len * inner + i;
      for (int64_t p = 0; p < len; ++p) line[p] = base[p * inner];
      for (int64_t p = 0; p < len; ++p) {
        uint8_t v = 0;
        for (int64_t q = std::max<int64_t>(0, p - r); q <= std::min(len - 1, p + r) && !v; ++q) v = line[q];
        base[p * inner] = v;
      }
    }
}

}  // namespace

std::shared_ptr<const nn::SparseLevel> active_sites(const Tensor& x, const SiteRule& rule) {
  if (!x.defined() || x.dim() != 5 || !x.is_floating())
    throw std::invalid_argument("active_sites: expected float [N, C, D, H, W], got " +
                                (x.defined() ? x.str() : std::string("undefined")));
  const int64_t N = x.size(0), C = x.size(1), D = x.size(2), H = x.size(3), W = x.size(4), S = D * H * W;
  for (int64_t c : rule.occupancy_channels)
    if (c < 0 || c >= C) throw std::invalid_argument("active_sites: occupancy channel out of range");
  if (rule.free_channel >= C) throw std::invalid_argument("active_sites: free-space channel out of range");
  std::vector<uint8_t> m(static_cast<size_t>(N * S), 0);
  dispatch_float(x.dtype(), "active_sites", [&](auto tag) {
    using T = decltype(tag);
    const T* p = x.data<T>();
    for (int64_t n = 0; n < N; ++n) {
      uint8_t* mn = m.data() + n * S;
      for (int64_t c : rule.occupancy_channels) {
        const T* ch = p + (n * C + c) * S;
        for (int64_t s = 0; s < S; ++s) mn[s] |= ch[s] > T(0.5);
      }
      if (rule.free_channel >= 0) {
        const T* ch = p + (n * C + rule.free_channel) * S;
        for (int64_t s = 0; s < S; ++s) mn[s] |= ch[s] < T(0.5);
      }
    }
  });
  if (rule.margin > 0) {
    grow_axis(m, N * D * H, W, 1, rule.margin);
    grow_axis(m, N * D, H, W, rule.margin);
    grow_axis(m, N, D, H * W, rule.margin);
  }
  std::vector<int64_t> keys;
  for (int64_t k = 0; k < N * S; ++k)
    if (m[k]) keys.push_back(k);
  return std::make_shared<const nn::SparseLevel>(nn::SiteGrid{N, D, H, W}, std::move(keys));
}

}  // namespace sfa::models
