// Differentiable point-cloud ops on Tensors, each one autograd op over a kernel of nn/kernels/point_*.h.
//
// A batch is several clouds concatenated row-wise, as in the reference `pointops`: positions [N, 3] and
// `Offsets` = the cumulative end row of each cloud ({N} for one cloud). Neighbour searches stay inside a cloud.
// Index outputs are int64 tensors holding global row numbers. Positions are data: no op differentiates with
// respect to coordinates; gradients flow to features (and through relative positions into the layers using them).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "nn/kernels/point_group.h"
#include "nn/linear.h"
#include "nn/norm.h"
#include "tensor/tensor.h"

namespace sfa::nn {

using Offsets = std::vector<int64_t>;

// Checks that offsets increase strictly (no empty cloud) and end at `rows`; throws std::invalid_argument naming `op`.
void check_offsets(const char* op, const Offsets& offsets, int64_t rows);
// The offsets after keeping every `stride`-th point of each cloud (count / stride, as the reference; at least 1).
Offsets downsample_offsets(const Offsets& offsets, int64_t stride);
// k' = min(k, size of the smallest cloud): the neighbourhood size used when a level has fewer than k points.
int64_t neighbour_count(int64_t k, const Offsets& offsets);

// An int64 neighbour index [n, k] into a source of `source_rows` rows, with its reverse (CSR) index built once on
// first use and shared by every op (and backward) that uses this neighbourhood.
class Neighbourhood {
 public:
  Neighbourhood() = default;
  Neighbourhood(Tensor idx, Tensor dist, int64_t source_rows);
  const Tensor& idx() const { return idx_; }    // int64 [n, k]
  const Tensor& dist() const { return dist_; }  // Euclidean distances [n, k], dtype of the positions
  int64_t rows() const { return idx_.size(0); }
  int64_t k() const { return idx_.size(1); }
  int64_t source_rows() const { return source_rows_; }
  const kernels::ReverseIndex& reverse() const;

 private:
  Tensor idx_, dist_;
  int64_t source_rows_ = 0;
  std::shared_ptr<kernels::ReverseIndex> reverse_ = std::make_shared<kernels::ReverseIndex>();
};

// The k nearest points of `ref` for every point of `query` (both [*, 3] float), cloud by cloud, sorted by distance,
// ties by index; a point queried against its own cloud finds itself first. Throws when k exceeds a cloud
// (callers pass neighbour_count(k, ref_offsets)) or a coordinate is not finite.
Neighbourhood knn(const Tensor& ref, const Offsets& ref_offsets, const Tensor& query, const Offsets& query_offsets,
                  int64_t k);

// Farthest point sampling inside each cloud, from its first point, down to `new_offsets` sizes: int64 [M] rows.
Tensor farthest_point_sample(const Tensor& xyz, const Offsets& offsets, const Offsets& new_offsets);

// feat[idx] : [n, k, C] from feat [m, C]. Differentiable w.r.t. feat.
Tensor group(const Tensor& feat, const Neighbourhood& nb);
// xyz[idx] - centre[i] : [n, k, 3] (no gradient: positions are data).
Tensor relative_xyz(const Tensor& xyz, const Tensor& centre, const Neighbourhood& nb);
// key[idx] - query[i] + pos : [n, k, C] (key [m, C], query [n, C], pos [n, k, C]). Differentiable in all three.
Tensor grouped_subtract(const Tensor& key, const Tensor& query, const Tensor& pos, const Neighbourhood& nb);
// The vector-attention aggregation with the softmax over the k neighbours fused in (see point_attention.h):
// out [n, C] = sum_j (value[idx] + pos) * softmax_j(logits)[.., c % Cw]; logits [n, k, Cw], C a multiple of Cw.
Tensor attention_aggregate(const Tensor& value, const Tensor& pos, const Tensor& logits, const Neighbourhood& nb);
// Max over the neighbour axis: [n, k, C] -> [n, C]; the gradient goes to the first maximal neighbour.
Tensor neighbour_max(const Tensor& x);

// bn(x) followed by ReLU (when relu) over the rows of x [N, C], as ONE op with BatchNorm1d's parameters and
// semantics (PyTorch's): in training mode the batch statistics normalise and bn's running statistics are updated
// in place (momentum, unbiased variance); in eval mode the running statistics normalise. Differentiable w.r.t.
// x, bn.weight and bn.bias. Throws on training with a single row (as PyTorch).
Tensor batch_norm_relu(const Tensor& x, const BatchNorm1d& bn, bool relu = true);

// lin(relu(bn(x))) over the rows of x [N, C] as ONE op (the weight encoding's BN -> ReLU -> Linear(C, C/s) on
// the n * k relation rows) that never stores the [N, C] rectified rows; bn semantics as batch_norm_relu.
// Differentiable w.r.t. x, bn.weight, bn.bias, lin.weight and lin.bias.
Tensor batch_norm_relu_linear(const Tensor& x, const BatchNorm1d& bn, const Linear& lin);

// lin(x) for a Linear with few inputs (in_features <= 8, e.g. the position encoding's Linear(3, C) over n * k rows)
// as one direct op instead of a K = 3 GEMM plus a bias pass. x [N, in] -> [N, out]; differentiable w.r.t. x,
// lin.weight and lin.bias.
Tensor narrow_linear(const Tensor& x, const Linear& lin);

// Inverse-distance interpolation of coarse features onto fine points with the k = 3 nearest coarse points of the
// same cloud (k' = neighbour_count(3, coarse_offsets)); weights (1/(d + 1e-8)) normalised, as pointops.
// feat [m, C] on coarse [m, 3] -> [n, C] on fine [n, 3]. Differentiable w.r.t. feat.
Tensor interpolate(const Tensor& coarse, const Offsets& coarse_offsets, const Tensor& fine,
                   const Offsets& fine_offsets, const Tensor& feat, int64_t k = 3);

}  // namespace sfa::nn
