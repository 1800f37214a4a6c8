#include "nn/sparse_generative.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sfa::nn {

namespace {

SiteGrid coarser_grid(const SiteGrid& g) { return {g.batch, (g.d + 1) / 2, (g.h + 1) / 2, (g.w + 1) / 2}; }

void check_grids(const char* op, const SiteGrid& coarse, const SiteGrid& fine) {
  if (!(coarser_grid(fine) == coarse))
    throw std::invalid_argument(std::string(op) + ": the fine grid does not halve to the coarse level's grid");
}

// Parent key of `key` on `fine` (grid `coarse` = coarser_grid(fine)), and the child octant it is.
int64_t parent_of(int64_t key, const SiteGrid& fine, const SiteGrid& coarse, int64_t* octant = nullptr) {
  const int64_t k = key % fine.w, j = key / fine.w % fine.h, i = key / (fine.w * fine.h) % fine.d,
                b = key / (fine.w * fine.h * fine.d);
  if (octant) *octant = ((i % 2) * 2 + j % 2) * 2 + k % 2;
  return ((b * coarse.d + i / 2) * coarse.h + j / 2) * coarse.w + k / 2;
}

int64_t child_of(int64_t parent, int64_t octant, const SiteGrid& coarse, const SiteGrid& fine, bool* inside) {
  const int64_t k = parent % coarse.w, j = parent / coarse.w % coarse.h, i = parent / (coarse.w * coarse.h) % coarse.d,
                b = parent / (coarse.w * coarse.h * coarse.d);
  const int64_t ci = 2 * i + octant / 4, cj = 2 * j + octant / 2 % 2, ck = 2 * k + octant % 2;
  *inside = ci < fine.d && cj < fine.h && ck < fine.w;
  return ((b * fine.d + ci) * fine.h + cj) * fine.w + ck;
}

}  // namespace

std::vector<int64_t> parent_keys(const std::vector<int64_t>& keys, const SiteGrid& grid) {
  const SiteGrid c = coarser_grid(grid);
  std::vector<int64_t> p(keys.size());
  for (size_t n = 0; n < keys.size(); ++n) p[n] = parent_of(keys[n], grid, c);
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  return p;
}

std::shared_ptr<const SparseLevel> grow_sites(const std::shared_ptr<const SparseLevel>& coarse,
                                              const Tensor& child_logits, const SparseLevel& keep,
                                              const std::vector<int64_t>* guide) {
  if (!coarse) throw std::invalid_argument("grow_sites: no coarse level");
  const SiteGrid& cg = coarse->grid();
  const SiteGrid& fg = keep.grid();
  check_grids("grow_sites", cg, fg);
  const int64_t m = coarse->rows();
  if (!child_logits.defined() || child_logits.dim() != 2 || child_logits.size(0) != m || child_logits.size(1) != 8 ||
      !child_logits.is_floating())
    throw std::invalid_argument("grow_sites: child logits must be float [" + std::to_string(m) + ", 8], got " +
                                (child_logits.defined() ? child_logits.str() : std::string("undefined")));
  std::vector<int64_t> keys(keep.keys());
  const std::vector<int64_t>& ck = coarse->keys();
  dispatch_float(child_logits.dtype(), "grow_sites", [&](auto tag) {
    using T = decltype(tag);
    const T* z = child_logits.data<T>();
    for (int64_t r = 0; r < m; ++r)
      for (int64_t o = 0; o < 8; ++o) {
        bool inside = false;
        const int64_t key = child_of(ck[static_cast<size_t>(r)], o, cg, fg, &inside);
        if (z[r * 8 + o] > T(0) && inside) keys.push_back(key);
      }
  });
  const auto has_parent = [&](int64_t key) {
    return std::binary_search(ck.begin(), ck.end(), parent_of(key, fg, cg));
  };
  if (guide)
    for (int64_t key : *guide)
      if (has_parent(key)) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return SparseLevel::refine(coarse, fg, std::move(keys));  // throws if a kept site has no coarse parent
}

Tensor child_occupancy(const SparseLevel& coarse, const SiteGrid& fine_grid, const std::vector<int64_t>& occupied,
                       DType dtype) {
  check_grids("child_occupancy", coarse.grid(), fine_grid);
  Tensor t = Tensor::zeros({coarse.rows(), 8}, DType::F64);
  double* p = t.data<double>();
  const std::vector<int64_t>& ck = coarse.keys();
  for (int64_t key : occupied) {
    int64_t octant = 0;
    const int64_t parent = parent_of(key, fine_grid, coarse.grid(), &octant);
    const auto it = std::lower_bound(ck.begin(), ck.end(), parent);
    if (it != ck.end() && *it == parent) p[(it - ck.begin()) * 8 + octant] = 1.0;
  }
  return t.to(dtype);
}

Tensor creatable_children(const SparseLevel& coarse, const SparseLevel& keep, DType dtype) {
  const SiteGrid& cg = coarse.grid();
  const SiteGrid& fg = keep.grid();
  check_grids("creatable_children", cg, fg);
  Tensor t = Tensor::zeros({coarse.rows(), 8}, DType::F64);
  double* p = t.data<double>();
  const std::vector<int64_t>& ck = coarse.keys();
  const std::vector<int64_t>& kk = keep.keys();
  for (int64_t r = 0; r < coarse.rows(); ++r)
    for (int64_t o = 0; o < 8; ++o) {
      bool inside = false;
      const int64_t key = child_of(ck[static_cast<size_t>(r)], o, cg, fg, &inside);
      p[r * 8 + o] = inside && !std::binary_search(kk.begin(), kk.end(), key) ? 1.0 : 0.0;
    }
  return t.to(dtype);
}

}  // namespace sfa::nn
