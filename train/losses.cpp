#include "train/losses.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "models/volume_nets.h"
#include "nn/loss.h"
#include "tensor/ops.h"

namespace sfa::train {

Tensor hold_loss(const Tensor& logits, const Tensor& hold_target, double pos_weight) {
  return nn::bce_with_logits(logits, hold_target, nn::Reduction::Mean, Tensor::scalar(pos_weight));
}

Tensor push_loss(const Tensor& flow, const Tensor& flow_target, const Tensor& moving, double moving_weight) {
  if (moving_weight == 1.0) return nn::mse_loss(flow, flow_target);
  // Sum over all points plus (w - 1) times the sum over the moving ones, over the total weight.
  const Tensor all = nn::mse_loss(flow, flow_target, nn::Reduction::Sum);
  const Tensor on_moving = nn::mse_loss(flow, flow_target, nn::Reduction::Sum, moving);
  double moving_points = 0;
  const float* m = moving.data<float>();
  for (int64_t i = 0; i < moving.numel(); ++i) moving_points += m[i] != 0;
  const double weight = 3.0 * (static_cast<double>(flow.size(0)) + (moving_weight - 1.0) * moving_points);
  return (all + on_moving * (moving_weight - 1.0)) * (1.0 / weight);
}

Tensor push_direction_loss(const Tensor& flow, const Tensor& flow_target, const Tensor& moving) {
  const float* m = moving.data<float>();
  bool any = false;
  for (int64_t i = 0; i < moving.numel() && !any; ++i) any = m[i] != 0;
  if (!any) return Tensor::scalar(0.0);
  return nn::cosine_loss(flow, flow_target, 1, reshape(moving, {-1}));
}

Tensor movable_loss(const Tensor& logit, const Tensor& moving) { return nn::bce_with_logits(logit, moving); }

Tensor signed_push_target(const Tensor& flow, const Tensor& flow_target, const Tensor& reversible) {
  const int64_t N = flow_target.size(0);
  if (flow.size(0) != N || reversible.numel() != N)
    throw std::invalid_argument("signed_push_target: " + std::to_string(flow.size(0)) + " predictions, " +
                                std::to_string(N) + " targets, " + std::to_string(reversible.numel()) + " flags");
  const float* fp = flow.data<float>();
  const float* r = reversible.data<float>();
  const float* t = flow_target.data<float>();
  std::vector<float> g(t, t + 3 * N);
  for (int64_t i = 0; i < N; ++i) {
    if (r[i] == 0) continue;
    double dot = 0;
    for (int a = 0; a < 3; ++a) dot += static_cast<double>(fp[3 * i + a]) * g[3 * i + a];
    if (dot < 0)
      for (int a = 0; a < 3; ++a) g[3 * i + a] = -g[3 * i + a];
  }
  return Tensor::from_vector(g, {N, 3});
}

Tensor aggregation_loss(const Tensor& logits, const Tensor& target, const std::array<double, 7>& class_weights) {
  nn::CrossEntropyOptions o;
  o.weight = Tensor::from_vector(std::vector<float>(class_weights.begin(), class_weights.end()),
                                 {static_cast<int64_t>(class_weights.size())});
  return nn::cross_entropy(logits, target, o);
}

Tensor occupancy_loss(const models::SparseDecoderAux& aux) {
  if (aux.child_logits.size() != aux.child_targets.size() || aux.child_logits.size() != aux.child_masks.size())
    throw std::invalid_argument("occupancy_loss: " + std::to_string(aux.child_logits.size()) + " levels of logits, " +
                                std::to_string(aux.child_targets.size()) + " of targets, " +
                                std::to_string(aux.child_masks.size()) + " of masks");
  Tensor total = Tensor::scalar(0.0);
  for (size_t l = 0; l < aux.child_logits.size(); ++l) {
    const Tensor bce = nn::bce_with_logits(aux.child_logits[l], aux.child_targets[l], nn::Reduction::Mean,
                                           Tensor::scalar(kOccupancyPosWeight), aux.child_masks[l]);
    total = l == 0 ? bce : total + bce;
  }
  return aux.child_logits.empty() ? total : total / static_cast<double>(aux.child_logits.size());
}

JointLoss joint_loss(const Tensor& output, const JointTargets& t, const JointLossConfig& w) {
  const models::JointPrediction p = models::split_joint_output(output);
  JointLoss l;
  const Tensor pos_weight = w.type_pos_weight == 1.0 ? Tensor() : Tensor::scalar(w.type_pos_weight);
  l.type = nn::bce_with_logits(p.type_logit, t.type, nn::Reduction::Mean, pos_weight, t.part_mask);
  l.axis = nn::cosine_loss(p.axis, t.axis, 1, squeeze(t.part_mask, 1));
  l.pivot = nn::mse_loss(p.pivot_distance, t.distance, nn::Reduction::Mean, t.pivot_mask);
  l.total = l.type * w.type_weight + l.axis * w.axis_weight + l.pivot * w.pivot_weight;
  return l;
}

}  // namespace sfa::train
