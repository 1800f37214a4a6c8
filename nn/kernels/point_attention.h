// The aggregation step of the Point Transformer's vector attention, softmax fused in:
//   A[i, j, b]   = softmax over j of logits[i, j, b]                       (logits [n, k, Cw])
//   out[i, c]    = sum_j (value[idx[i, j], c] + pos[i, j, c]) * A[i, j, c % Cw]   (value [m, C], pos [n, k, C])
// C = s * Cw: each weight channel b is shared by the s output channels b, b + Cw, b + 2 Cw, ... exactly as the
// reference's `(x_v + p_r).view(n, k, s, C / s) * w.unsqueeze(2)`.
#pragma once
#include <cstdint>

#include "nn/kernels/point_group.h"

namespace sfa::nn::kernels {

// Writes out [n, C] and the attention A [n, k, Cw] (kept for the backward).
template <typename T>
void attention_aggregate_forward(const T* value, const T* pos, const T* logits, const int64_t* idx, int64_t n,
                                 int64_t k, int64_t C, int64_t Cw, T* out, T* attention);

// From grad_out [n, C]: grad_pos [n, k, C] (= grad_out * A), grad_value [m, C] (grad_pos scattered through rev),
// grad_logits [n, k, Cw] (softmax backward). Any output pointer may be null when not needed, except that
// grad_value needs grad_pos (pass a scratch buffer).
template <typename T>
void attention_aggregate_backward(const T* grad_out, const T* value, const T* pos, const T* attention,
                                  const int64_t* idx, const ReverseIndex& rev, int64_t n, int64_t k, int64_t C,
                                  int64_t Cw, int64_t m, T* grad_value, T* grad_pos, T* grad_logits);

}  // namespace sfa::nn::kernels
