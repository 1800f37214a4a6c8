// The supervision of paper §III (SPEC §4), as differentiable 0-d losses over a batch:
//  * hold: BCE with logits vs the hold labels (1 = no flow), positive weight configurable;
//  * push: MSE vs the target flow, the target's moving points weighted by `moving_weight` (1 = the paper's plain
//    MSE): sum_i w_i |f_i - g_i|^2 / (3 sum_i w_i), w_i = moving_weight on moving points, 1 elsewhere;
//    with push_target canonical, a point whose part can move both ways counts with the sign of the target
//    nearer the prediction (min over ±g: either push direction is right there; signed_push_target);
//  * aggregation: voxel-wise cross entropy vs H_t^gt with per-label weights (free space is most voxels); with the
//    generative decoder also the child-occupancy BCE of its site creation (occupancy_loss);
//  * joint: BCE on the type logit (target 1 = prismatic, pos_weight type_pos_weight: most moves are revolute),
//    cosine loss on the axis, MSE on the pivot distance —
//    type and axis only on the moved part's voxels, the pivot distance only there and only for revolute joints.
#pragma once
#include <array>

#include "models/sparse_unet3d.h"
#include "tensor/tensor.h"
#include "train/train_config.h"

namespace sfa::train {

Tensor hold_loss(const Tensor& logits, const Tensor& hold_target, double pos_weight);  // [N], [N]
// flow, flow_target [N, 3]; moving [N, 1] (1 = the target moves there).
Tensor push_loss(const Tensor& flow, const Tensor& flow_target, const Tensor& moving, double moving_weight);
// 1 - cos(flow, flow_target) averaged over the rows where moving [N, 1] is 1 (0 when there are none).
Tensor push_direction_loss(const Tensor& flow, const Tensor& flow_target, const Tensor& moving);
// Head score_flow's movability logit [N, 1] vs moving [N, 1] (1 = the target moves there): BCE with logits.
Tensor movable_loss(const Tensor& logit, const Tensor& moving);
// flow_target with its sign turned on the rows where `reversible` [N] is 1 and the prediction points away from it
// (f . g < 0, i.e. |f + g| < |f - g|): the MSE against the result is min over ±g there. A constant (no gradient).
Tensor signed_push_target(const Tensor& flow, const Tensor& flow_target, const Tensor& reversible);
// logits [B, 7, v, v, v], target int64 [B, v, v, v]
Tensor aggregation_loss(const Tensor& logits, const Tensor& target, const std::array<double, 7>& class_weights);
// The generative decoder's site creation: BCE with logits of the child-occupancy logits vs their targets over the
// creatable children (child_masks: not encoder sites, which are kept anyway — counting them taught the heads to
// call every child of a surface occupied), positives weighted kOccupancyPosWeight (1–2 % of the creatable
// children are occupied: unweighted, the heads learned to create nothing within 20 epochs), the mean over each
// created level, averaged over the levels (0 with none). models/README.md "Backends" has the measurements.
inline constexpr double kOccupancyPosWeight = 10.0;
Tensor occupancy_loss(const models::SparseDecoderAux& aux);

// Dense per-voxel targets of a joint batch, all [B, c, v, v, v].
struct JointTargets {
  Tensor type;        // c = 1: joint type of the moved part (0 revolute, 1 prismatic)
  Tensor axis;        // c = 3: canonical unit axis (train/joint_geometry.h)
  Tensor distance;    // c = 1: perpendicular distance of the voxel centre to the axis line
  Tensor part_mask;   // c = 1: 1 on voxels of the moved part (H_t^gt label = the move's label)
  Tensor pivot_mask;  // c = 1: part_mask and the joint is revolute
};

struct JointLoss {
  Tensor type, axis, pivot, total;  // total = weighted sum (JointLossConfig)
};
// output: the JointNet output [B, 5, v, v, v] (type logit, axis, pivot distance).
JointLoss joint_loss(const Tensor& output, const JointTargets& targets, const JointLossConfig& weights);

}  // namespace sfa::train
