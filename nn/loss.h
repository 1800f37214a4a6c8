// Training losses, differentiable, with PyTorch's semantics (torch.nn.functional, 1.13). Each returns a 0-d tensor.
// The elementwise parts that have kinks or 0/0 points under naive composition (BCE with logits, cosine
// similarity) and the big voxel-wise cross entropy are single ops with an analytic backward written beside the
// forward (nn/loss.cpp); the reductions are composed from tensor ops.
#pragma once
#include <cstdint>

#include "tensor/tensor.h"

namespace sfa::nn {

enum class Reduction { Mean, Sum };

// Masks (optional, any dtype, nonzero = counts) broadcast to the per-element loss, e.g. a voxel mask
// [N, 1, D, H, W] for a loss over [N, 3, D, H, W]: Sum adds the counted elements, Mean divides by their number
// (PyTorch: loss(x[m], y[m]) with m the expanded mask). With nothing counted the loss is 0 with zero gradient
// (PyTorch's mean over an empty selection would be NaN), so a batch without supervised elements is harmless.

// BCE with logits, PyTorch's stable form: (1 − y)·x + lw·(log1p(exp(−|x|)) + max(−x, 0)), lw = 1 + (pw − 1)·y.
// `target` has the shape of `logits` (values in [0, 1]); `pos_weight` (optional) broadcasts to it, e.g. [C] for
// logits [N, C]. Gradients flow to logits, target and pos_weight. Mean = over all (counted) elements.
Tensor bce_with_logits(const Tensor& logits, const Tensor& target, Reduction reduction = Reduction::Mean,
                       const Tensor& pos_weight = Tensor(), const Tensor& mask = Tensor());

// Mean squared error (x − y)², same shapes. Mean = over all (counted) elements.
Tensor mse_loss(const Tensor& input, const Tensor& target, Reduction reduction = Reduction::Mean,
                const Tensor& mask = Tensor());

// PyTorch's F.cosine_similarity: Σ a·b / (max(‖a‖, eps) · max(‖b‖, eps)) along `dim` (removed from the shape);
// a and b have the same shape. Where a norm is below eps its clamp is constant, so the gradient stays finite
// (zero vectors give cos = 0 and no NaN).
Tensor cosine_similarity(const Tensor& a, const Tensor& b, int dim = 1, double eps = 1e-8);

// Cosine loss 1 − cos(a, b) along `dim`. `mask` broadcasts to the rows (a's shape without `dim`, e.g. [N, D, H, W]
// for axes [N, 3, D, H, W] along dim 1) and selects the rows that count. Mean = over the counted rows.
Tensor cosine_loss(const Tensor& a, const Tensor& b, int dim = 1, const Tensor& mask = Tensor(),
                   Reduction reduction = Reduction::Mean, double eps = 1e-8);

struct CrossEntropyOptions {
  Tensor weight;               // [C] class weights (optional, float; no gradient flows into it)
  int64_t ignore_index = -100;  // targets equal to this do not count
  Tensor mask;                 // optional, shape of target, any dtype: zero = ignore this element
  Reduction reduction = Reduction::Mean;
};

// Cross entropy over the class dim 1: logits [N, C] or [N, C, d1, ...], target int64 [N] or [N, d1, ...] with
// values in [0, C) (or ignore_index). Mean = Σ w[t]·(−log p_t) / Σ w[t] over counted elements, as PyTorch; with
// no counted element the loss is 0 with zero gradient (PyTorch gives NaN). One fused op (one pass forward, one
// backward) because the [1, 7, 96³] voxel case is the hot one.
Tensor cross_entropy(const Tensor& logits, const Tensor& target, const CrossEntropyOptions& options = {});

}  // namespace sfa::nn
