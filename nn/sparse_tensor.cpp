#include "nn/sparse_tensor.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tensor/parallel.h"

namespace sfa::nn {

namespace {

[[noreturn]] void fail(const std::string& op, const std::string& what) {
  throw std::invalid_argument(op + ": " + what);
}

std::string grid_str(const SiteGrid& g) {
  return "[" + std::to_string(g.batch) + ", " + std::to_string(g.d) + ", " + std::to_string(g.h) + ", " +
         std::to_string(g.w) + "]";
}

void check_features(const char* op, const SparseTensor& x) {
  if (!x.level) fail(op, "sparse tensor has no sites");
  if (!x.features.defined() || x.features.dim() != 2 || x.features.size(0) != x.level->rows() ||
      !x.features.is_floating())
    fail(op, "features must be float [" + std::to_string(x.level->rows()) + ", C], got " +
                 (x.features.defined() ? x.features.str() : std::string("undefined")));
}

// The row ↔ NCDHW voxel correspondence: rows[r][c] ↔ dense[b(r)][c][s(r)], copied one way or the other.
template <class T>
void copy_sites(bool to_rows, T* dense, const std::vector<int64_t>& keys, int64_t C, int64_t spatial, T* rows) {
  const int64_t m = static_cast<int64_t>(keys.size());
  parallel_for(m, kGrainSize / std::max<int64_t>(C, 1), [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      T* voxel = dense + (keys[r] / spatial) * C * spatial + keys[r] % spatial;
      for (int64_t c = 0; c < C; ++c) {
        if (to_rows)
          rows[r * C + c] = voxel[c * spatial];
        else
          voxel[c * spatial] = rows[r * C + c];
      }
    }
  });
}

Tensor dense_to_rows(const Tensor& dense, std::shared_ptr<const SparseLevel> level);

Tensor rows_to_dense(const Tensor& rows, std::shared_ptr<const SparseLevel> level) {
  const SiteGrid& g = level->grid();
  const int64_t C = rows.size(1), spatial = g.d * g.h * g.w;
  Tensor dense = Tensor::zeros({g.batch, C, g.d, g.h, g.w}, rows.dtype());
  dispatch_float(rows.dtype(), "to_dense", [&](auto tag) {
    using T = decltype(tag);
    copy_sites<T>(false, dense.data<T>(), level->keys(), C, spatial, const_cast<T*>(rows.data<T>()));
  });
  if (!needs_graph({&rows})) return dense;
  return record_op("to_dense", dense, {rows},
                   [level](const Tensor& g) { return std::vector<Tensor>{dense_to_rows(g, level)}; });
}

Tensor dense_to_rows(const Tensor& dense, std::shared_ptr<const SparseLevel> level) {
  const SiteGrid& g = level->grid();
  const int64_t C = dense.size(1), spatial = g.d * g.h * g.w;
  Tensor rows = Tensor::empty({level->rows(), C}, dense.dtype());
  dispatch_float(dense.dtype(), "to_sparse", [&](auto tag) {
    using T = decltype(tag);
    copy_sites<T>(true, const_cast<T*>(dense.data<T>()), level->keys(), C, spatial, rows.data<T>());
  });
  if (!needs_graph({&dense})) return rows;
  return record_op("to_sparse", rows, {dense},
                   [level](const Tensor& g) { return std::vector<Tensor>{rows_to_dense(g, level)}; });
}

// out[r] = src[index[r]] (a zero row where index is -1), C columns placed at column `col` of an out row of
// `width` columns; the adjoint reads them back.
template <class T>
void place_rows(const T* src, int64_t C, const std::vector<int64_t>& index, T* out, int64_t width, int64_t col) {
  const int64_t m = static_cast<int64_t>(index.size());
  parallel_for(m, kGrainSize / std::max<int64_t>(width, 1), [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r) {
      T* dst = out + r * width + col;
      if (index[r] < 0)
        std::fill(dst, dst + C, T(0));
      else
        std::memcpy(dst, src + index[r] * C, sizeof(T) * static_cast<size_t>(C));
    }
  });
}

}  // namespace

SparseLevel::SparseLevel(SiteGrid grid, std::vector<int64_t> keys, int64_t stride)
    : grid_(grid), keys_(std::move(keys)), stride_(stride) {
  if (grid_.batch < 1 || grid_.d < 1 || grid_.h < 1 || grid_.w < 1)
    fail("SparseLevel", "grid " + grid_str(grid_) + " must be positive");
  for (size_t r = 0; r < keys_.size(); ++r) {
    if (keys_[r] < 0 || keys_[r] >= grid_.cells()) fail("SparseLevel", "site key outside grid " + grid_str(grid_));
    if (r > 0 && keys_[r] <= keys_[r - 1]) fail("SparseLevel", "site keys must be sorted and unique");
  }
}

std::shared_ptr<const SparseLevel> SparseLevel::from_mask(const Tensor& mask) {
  if (!mask.defined() || !(mask.dim() == 4 || (mask.dim() == 5 && mask.size(1) == 1)))
    fail("SparseLevel::from_mask", "expected a mask [N, D, H, W] or [N, 1, D, H, W], got " +
                                       (mask.defined() ? shape_str(mask.shape()) : std::string("undefined")));
  const int o = mask.dim() - 3;
  const SiteGrid g{mask.size(0), mask.size(o), mask.size(o + 1), mask.size(o + 2)};
  std::vector<int64_t> keys;
  dispatch_all(mask.dtype(), [&](auto tag) {
    using T = decltype(tag);
    const T* m = mask.data<T>();
    for (int64_t n = 0; n < g.cells(); ++n)
      if (m[n] != T(0)) keys.push_back(n);
  });
  return std::make_shared<const SparseLevel>(g, std::move(keys));
}

std::shared_ptr<const SparseLevel> SparseLevel::refine(const std::shared_ptr<const SparseLevel>& coarse,
                                                       SiteGrid grid, std::vector<int64_t> keys) {
  if (!coarse) fail("SparseLevel::refine", "no coarse level");
  const SiteGrid& cg = coarse->grid();
  if (!(SiteGrid{grid.batch, (grid.d + 1) / 2, (grid.h + 1) / 2, (grid.w + 1) / 2} == cg))
    fail("SparseLevel::refine", "grid " + grid_str(grid) + " does not halve to the coarse grid " + grid_str(cg));
  auto fine = std::make_shared<SparseLevel>(grid, std::move(keys), std::max<int64_t>(1, coarse->stride() / 2));
  fine->down_ = std::make_unique<KernelMap>(parent_map(fine->keys_, grid, coarse->keys(), cg));
  fine->coarser_ = coarse;
  return fine;
}

Tensor SparseLevel::coords() const {
  Tensor c = Tensor::empty({rows(), 4}, DType::I64);
  int64_t* p = c.data<int64_t>();
  for (size_t r = 0; r < keys_.size(); ++r) {
    int64_t key = keys_[r];
    p[4 * r + 3] = key % grid_.w, key /= grid_.w;
    p[4 * r + 2] = key % grid_.h, key /= grid_.h;
    p[4 * r + 1] = key % grid_.d;
    p[4 * r + 0] = key / grid_.d;
  }
  return c;
}

const KernelMap& SparseLevel::submanifold(int64_t kernel) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = submanifold_[kernel];
  if (!slot) slot = std::make_unique<KernelMap>(submanifold_map(keys_, grid_, kernel));
  return *slot;
}

void SparseLevel::build_coarser() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (coarser_) return;
  DownsampledLevel c = downsample_level(keys_, grid_);
  down_ = std::make_unique<KernelMap>(std::move(c.map));
  coarser_ = std::make_shared<const SparseLevel>(c.grid, std::move(c.keys), stride_ * 2);
}

const std::shared_ptr<const SparseLevel>& SparseLevel::coarser() const {
  build_coarser();
  return coarser_;
}

const KernelMap& SparseLevel::down_map() const {
  build_coarser();
  return *down_;
}

SparseTensor to_sparse(const Tensor& dense, const std::shared_ptr<const SparseLevel>& level) {
  if (!level) fail("to_sparse", "no sites");
  const SiteGrid& g = level->grid();
  if (!dense.defined() || dense.dim() != 5 || !dense.is_floating() || dense.size(0) != g.batch ||
      dense.size(2) != g.d || dense.size(3) != g.h || dense.size(4) != g.w)
    fail("to_sparse", "dense input " + (dense.defined() ? dense.str() : std::string("undefined")) +
                          " does not match the sites' grid " + grid_str(g) + " (expected float [N, C, D, H, W])");
  return {level, dense_to_rows(dense, level)};
}

Tensor to_dense(const SparseTensor& x) {
  check_features("to_dense", x);
  return rows_to_dense(x.features, x.level);
}

SparseTensor concat_channels(const SparseTensor& a, const SparseTensor& b) {
  check_features("concat_channels", a);
  check_features("concat_channels", b);
  if (a.level != b.level) fail("concat_channels", "tensors are on different sites (use sparse_union)");
  return {a.level, concat({a.features, b.features}, 1)};
}

SparseTensor sparse_union(const SparseTensor& a, const SparseTensor& b) {
  check_features("sparse_union", a);
  check_features("sparse_union", b);
  check_same_dtype("sparse_union", a.features, b.features);
  if (!(a.level->grid() == b.level->grid()))
    fail("sparse_union", "grids " + grid_str(a.level->grid()) + " and " + grid_str(b.level->grid()) + " differ");
  const auto& ka = a.level->keys();
  const auto& kb = b.level->keys();
  std::vector<int64_t> keys;
  std::vector<int64_t> ia, ib;  // union row → row of a / b, or -1
  std::vector<int64_t> ua(ka.size()), ub(kb.size());  // row of a / b → union row
  size_t p = 0, q = 0;
  while (p < ka.size() || q < kb.size()) {
    const bool take_a = p < ka.size() && (q >= kb.size() || ka[p] <= kb[q]);
    const bool take_b = q < kb.size() && (p >= ka.size() || kb[q] <= ka[p]);
    const int64_t r = static_cast<int64_t>(keys.size());
    keys.push_back(take_a ? ka[p] : kb[q]);
    ia.push_back(take_a ? static_cast<int64_t>(p) : -1);
    ib.push_back(take_b ? static_cast<int64_t>(q) : -1);
    if (take_a) ua[p++] = r;
    if (take_b) ub[q++] = r;
  }
  auto level = std::make_shared<const SparseLevel>(a.level->grid(), std::move(keys), a.level->stride());
  const int64_t Ca = a.channels(), Cb = b.channels(), W = Ca + Cb, m = level->rows();
  Tensor out = Tensor::empty({m, W}, a.features.dtype());
  dispatch_float(out.dtype(), "sparse_union", [&](auto tag) {
    using T = decltype(tag);
    place_rows<T>(a.features.data<T>(), Ca, ia, out.data<T>(), W, 0);
    place_rows<T>(b.features.data<T>(), Cb, ib, out.data<T>(), W, Ca);
  });
  if (!needs_graph({&a.features, &b.features})) return {level, out};
  const DType dt = out.dtype();
  Tensor f = record_op("sparse_union", out, {a.features, b.features}, [=](const Tensor& g) {
    Tensor ga = Tensor::empty({static_cast<int64_t>(ua.size()), Ca}, dt);
    Tensor gb = Tensor::empty({static_cast<int64_t>(ub.size()), Cb}, dt);
    dispatch_float(dt, "sparse_union backward", [&](auto tag) {
      using T = decltype(tag);
      const T* gp = g.data<T>();
      T* pa = ga.data<T>();
      T* pb = gb.data<T>();
      for (size_t r = 0; r < ua.size(); ++r)
        std::memcpy(pa + r * Ca, gp + ua[r] * W, sizeof(T) * static_cast<size_t>(Ca));
      for (size_t r = 0; r < ub.size(); ++r)
        std::memcpy(pb + r * Cb, gp + ub[r] * W + Ca, sizeof(T) * static_cast<size_t>(Cb));
    });
    return std::vector<Tensor>{ga, gb};
  });
  return {level, f};
}

}  // namespace sfa::nn
