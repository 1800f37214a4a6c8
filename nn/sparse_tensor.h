// A sparse voxel tensor: the active sites of a batch of D×H×W grids (nn/kernel_map.h: packed keys, sorted) and
// their features [m, C] as an ordinary Tensor (autograd as everywhere). Sites live in a shared, immutable
// `SparseLevel`, which caches what every layer at that level reuses: the submanifold kernel maps (per kernel size)
// and the next coarser level with its 2×2×2 downsampling map. Layers that keep the sites (submanifold conv, BN,
// ReLU, channel concat) return tensors on the same level object, so a U-Net builds each map once per forward.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "nn/kernel_map.h"
#include "tensor/tensor.h"

namespace sfa::nn {

class SparseLevel {
 public:
  // `keys` must be sorted, unique and inside `grid` (checked).
  SparseLevel(SiteGrid grid, std::vector<int64_t> keys, int64_t stride = 1);
  // The active sites of a dense [N, D, H, W] (or [N, 1, D, H, W]) mask: nonzero = active.
  static std::shared_ptr<const SparseLevel> from_mask(const Tensor& mask);
  // A level created under `coarse` (nn/sparse_generative.h): `keys` on `grid`, which halves (rounding up) to
  // coarse's grid; every site's parent must be a coarse site (coarse sites without a child are allowed). Its
  // coarser() is `coarse` itself and down_map() pairs each site with its parent's row there, so
  // sparse_conv_transpose3d(coarse features, this level) gives features at sites coarse never had children at.
  static std::shared_ptr<const SparseLevel> refine(const std::shared_ptr<const SparseLevel>& coarse, SiteGrid grid,
                                                   std::vector<int64_t> keys);

  const SiteGrid& grid() const { return grid_; }
  const std::vector<int64_t>& keys() const { return keys_; }
  int64_t rows() const { return static_cast<int64_t>(keys_.size()); }
  int64_t stride() const { return stride_; }  // voxel size in units of the finest level
  Tensor coords() const;                       // int64 [m, 4]: (b, i, j, k) per row

  const KernelMap& submanifold(int64_t kernel) const;  // built on first use, then cached
  const std::shared_ptr<const SparseLevel>& coarser() const;  // kernel 2, stride 2
  const KernelMap& down_map() const;                          // this level → coarser()

 private:
  void build_coarser() const;
  SiteGrid grid_;
  std::vector<int64_t> keys_;
  int64_t stride_;
  mutable std::mutex mutex_;
  mutable std::map<int64_t, std::unique_ptr<KernelMap>> submanifold_;
  mutable std::shared_ptr<const SparseLevel> coarser_;
  mutable std::unique_ptr<KernelMap> down_;
};

struct SparseTensor {
  std::shared_ptr<const SparseLevel> level;
  Tensor features;  // [level->rows(), C]
  int64_t channels() const { return features.size(1); }
  SparseTensor with(Tensor f) const { return {level, std::move(f)}; }
};

// Dense [N, C, D, H, W] ↔ sparse on `level` (same N, D, H, W). Both differentiable: to_sparse gathers the active
// voxels (its backward scatters into zeros), to_dense scatters them into a zero grid (its backward gathers).
SparseTensor to_sparse(const Tensor& dense, const std::shared_ptr<const SparseLevel>& level);
Tensor to_dense(const SparseTensor& x);

// Channel concat of tensors on the same level (the U-Net's [skip, up]); throws for different levels.
SparseTensor concat_channels(const SparseTensor& a, const SparseTensor& b);

// Union of two tensors on the same grid: sites of a ∪ b, features [a's channels, b's channels] with zeros where a
// tensor has no site. Differentiable w.r.t. both feature tensors.
SparseTensor sparse_union(const SparseTensor& a, const SparseTensor& b);

}  // namespace sfa::nn
