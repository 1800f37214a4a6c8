#include "nn/kernel_map.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "tensor/parallel.h"

namespace sfa::nn {

SiteLookup::SiteLookup(const std::vector<int64_t>& keys, const SiteGrid& grid) : keys_(keys) {
  if (keys.size() > size_t(INT32_MAX)) throw std::invalid_argument("sparse tensor: more than 2^31 sites");
  if (grid.cells() > kDenseLookupCells) return;
  dense_.assign(static_cast<size_t>(grid.cells()), -1);
  for (size_t r = 0; r < keys.size(); ++r) dense_[static_cast<size_t>(keys[r])] = static_cast<int32_t>(r);
}

int64_t SiteLookup::find(int64_t key) const {
  if (!dense_.empty()) return dense_[static_cast<size_t>(key)];
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
  return it != keys_.end() && *it == key ? it - keys_.begin() : -1;
}

namespace {

struct Site {
  int64_t b, i, j, k;
};
Site unpack(int64_t key, const SiteGrid& g) {
  Site s;
  s.k = key % g.w;
  key /= g.w;
  s.j = key % g.h;
  key /= g.h;
  s.i = key % g.d;
  s.b = key / g.d;
  return s;
}
int64_t pack(const Site& s, const SiteGrid& g) { return ((s.b * g.d + s.i) * g.h + s.j) * g.w + s.k; }

// Concatenates per-tap pair lists in tap order.
void assemble(KernelMap& m, std::vector<std::vector<int32_t>>& ins, std::vector<std::vector<int32_t>>& outs) {
  m.begin.assign(static_cast<size_t>(m.taps) + 1, 0);
  for (int64_t t = 0; t < m.taps; ++t) m.begin[t + 1] = m.begin[t] + static_cast<int64_t>(ins[t].size());
  m.in.resize(static_cast<size_t>(m.begin.back()));
  m.out.resize(m.in.size());
  for (int64_t t = 0; t < m.taps; ++t) {
    std::copy(ins[t].begin(), ins[t].end(), m.in.begin() + m.begin[t]);
    std::copy(outs[t].begin(), outs[t].end(), m.out.begin() + m.begin[t]);
  }
}

}  // namespace

KernelMap submanifold_map(const std::vector<int64_t>& keys, const SiteGrid& grid, int64_t kernel) {
  if (kernel < 1 || kernel % 2 == 0)
    throw std::invalid_argument("submanifold conv: kernel must be odd, got " + std::to_string(kernel));
  KernelMap m;
  m.taps = kernel * kernel * kernel;
  m.in_rows = m.out_rows = static_cast<int64_t>(keys.size());
  const int64_t r = kernel / 2;
  m.identity_tap = m.taps / 2;
  const SiteLookup lookup(keys, grid);
  std::vector<Site> sites(keys.size());
  for (size_t n = 0; n < keys.size(); ++n) sites[n] = unpack(keys[n], grid);
  std::vector<std::vector<int32_t>> ins(static_cast<size_t>(m.taps)), outs(ins.size());
  // One tap per task; each list is filled in row order, so the map does not depend on the thread count.
  parallel_for(m.taps, 2, [&](int64_t t0, int64_t t1) {
    for (int64_t t = t0; t < t1; ++t) {
      const int64_t dd = t / (kernel * kernel) - r, dh = (t / kernel) % kernel - r, dw = t % kernel - r;
      auto& in = ins[t];
      auto& out = outs[t];
      for (size_t o = 0; o < sites.size(); ++o) {
        Site s = sites[o];
        s.i += dd, s.j += dh, s.k += dw;
        if (s.i < 0 || s.i >= grid.d || s.j < 0 || s.j >= grid.h || s.k < 0 || s.k >= grid.w) continue;
        const int64_t n = lookup.find(pack(s, grid));
        if (n < 0) continue;
        in.push_back(static_cast<int32_t>(n));
        out.push_back(static_cast<int32_t>(o));
      }
    }
  });
  assemble(m, ins, outs);
  return m;
}

DownsampledLevel downsample_level(const std::vector<int64_t>& fine_keys, const SiteGrid& fine_grid) {
  DownsampledLevel c;
  c.grid = {fine_grid.batch, (fine_grid.d + 1) / 2, (fine_grid.h + 1) / 2, (fine_grid.w + 1) / 2};
  std::vector<int64_t> parent(fine_keys.size());
  for (size_t n = 0; n < fine_keys.size(); ++n) {
    const Site f = unpack(fine_keys[n], fine_grid);
    parent[n] = pack({f.b, f.i / 2, f.j / 2, f.k / 2}, c.grid);
  }
  c.keys = parent;
  std::sort(c.keys.begin(), c.keys.end());
  c.keys.erase(std::unique(c.keys.begin(), c.keys.end()), c.keys.end());
  c.map = parent_map(fine_keys, fine_grid, c.keys, c.grid);
  return c;
}

KernelMap parent_map(const std::vector<int64_t>& fine_keys, const SiteGrid& fine_grid,
                     const std::vector<int64_t>& coarse_keys, const SiteGrid& coarse_grid) {
  KernelMap m;
  m.taps = 8;
  m.in_rows = static_cast<int64_t>(fine_keys.size());
  m.out_rows = static_cast<int64_t>(coarse_keys.size());
  const SiteLookup lookup(coarse_keys, coarse_grid);
  std::vector<std::vector<int32_t>> ins(8), outs(8);
  for (size_t n = 0; n < fine_keys.size(); ++n) {
    const Site f = unpack(fine_keys[n], fine_grid);
    const int64_t row = lookup.find(pack({f.b, f.i / 2, f.j / 2, f.k / 2}, coarse_grid));
    if (row < 0) throw std::invalid_argument("sparse level: a site's parent is not a site of the coarse level");
    const int64_t t = ((f.i % 2) * 2 + f.j % 2) * 2 + f.k % 2;
    ins[t].push_back(static_cast<int32_t>(n));
    outs[t].push_back(static_cast<int32_t>(row));
  }
  assemble(m, ins, outs);
  return m;
}

}  // namespace sfa::nn
