// Differentiable ops and layers on sparse voxel tensors (nn/sparse_tensor.h). Weights are [taps, in, out] with the
// taps numbered as the dense kernels' (nn/kernel_map.h), so a dense Conv3d weight [out, in, k, k, k] permuted to
// [k³, in, out] gives the same convolution on the active sites (to_sparse_weight).
//  * submanifold_conv3d: odd kernel, stride 1, output sites = input sites (zero padding at inactive neighbours).
//  * sparse_strided_conv3d: kernel 2, stride 2, onto the coarser level (every coarse site has ≥ 1 child).
//  * sparse_conv_transpose3d: kernel 2, stride 2, from a coarse level back to the sites of the finer level it
//    was built from (as dense ConvTranspose3d k2 s2 read only at those sites).
//  * sparse_max_pool3d: 2×2×2 over the active children.
//  * sparse_batch_norm_relu: BatchNorm over the rows (statistics over active sites only), optional fused ReLU.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "nn/init.h"
#include "nn/module.h"
#include "nn/norm.h"
#include "nn/sparse_tensor.h"

namespace sfa::nn {

SparseTensor submanifold_conv3d(const SparseTensor& x, const Tensor& weight, const Tensor& bias, int64_t kernel,
                                const std::string& layer = "submanifold_conv3d");
SparseTensor sparse_strided_conv3d(const SparseTensor& x, const Tensor& weight, const Tensor& bias,
                                   const std::string& layer = "sparse_strided_conv3d");
SparseTensor sparse_conv_transpose3d(const SparseTensor& coarse, const std::shared_ptr<const SparseLevel>& fine,
                                     const Tensor& weight, const Tensor& bias,
                                     const std::string& layer = "sparse_conv_transpose3d");
SparseTensor sparse_max_pool3d(const SparseTensor& x);
SparseTensor sparse_batch_norm_relu(const SparseTensor& x, const BatchNorm1d& bn, bool relu = true);
SparseTensor sparse_relu(const SparseTensor& x);

// Dense Conv3d weight [out, in, k, k, k] → sparse [k³, in, out]; dense ConvTranspose3d weight [in, out, k, k, k]
// → [k³, in, out] (transposed = true). A copy (no graph).
Tensor to_sparse_weight(const Tensor& dense_weight, bool transposed);

class SparseConv3d : public Module {  // submanifold, stride 1
 public:
  SparseConv3d(int64_t in, int64_t out, int64_t kernel, bool bias, Rng& rng);
  SparseTensor forward(const SparseTensor& x) const;
  std::string name() const;
  int64_t in_channels, out_channels, kernel;
  Tensor weight, bias;
};

class SparseStridedConv3d : public Module {  // kernel 2, stride 2
 public:
  SparseStridedConv3d(int64_t in, int64_t out, bool bias, Rng& rng);
  SparseTensor forward(const SparseTensor& x) const;
  std::string name() const;
  int64_t in_channels, out_channels;
  Tensor weight, bias;
};

class SparseConvTranspose3d : public Module {  // kernel 2, stride 2, onto the fine level's sites
 public:
  SparseConvTranspose3d(int64_t in, int64_t out, bool bias, Rng& rng);
  SparseTensor forward(const SparseTensor& coarse, const std::shared_ptr<const SparseLevel>& fine) const;
  std::string name() const;
  int64_t in_channels, out_channels;
  Tensor weight, bias;
};

}  // namespace sfa::nn
