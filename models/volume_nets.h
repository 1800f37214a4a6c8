// The volumetric nets of paper §III-B/C / SPEC §4: 3D U-Nets (models/unet3d.h, child "unet") on the model's grid.
//  * AggregationNet: H_{t-1} ⊕ V_{t-1} ⊕ V_t [N, 21, v, v, v] → H_t logits [N, 7, v, v, v] (softmax over dim 1
//    gives the history probabilities).
//  * JointNet: V_{t-1} ⊕ V_t [N, 14, v, v, v] → [N, 5, v, v, v]: joint-type logit (sigmoid = P(prismatic), SPEC §2
//    type 1), axis (3, unnormalised; split_joint_output normalises it), revolute pivot distance (1).
// Both check that the input grid is the config's v^3.
#pragma once
#include <memory>

#include "models/net.h"
#include "models/unet3d.h"
#include "nn/init.h"

namespace sfa::models {

class AggregationNet : public Net {
 public:
  AggregationNet(const ModelConfig& config, nn::Rng& rng);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<UNet3d> unet;
};

class JointNet : public Net {
 public:
  JointNet(const ModelConfig& config, nn::Rng& rng);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<UNet3d> unet;
};

// The joint net's output [N, 5, ...] (or [5, ...]) split by meaning, each keeping the channel axis.
struct JointPrediction {
  Tensor type_logit;      // [N, 1, ...]
  Tensor axis;            // [N, 3, ...], unit length (see unit_vectors)
  Tensor pivot_distance;  // [N, 1, ...]
};
JointPrediction split_joint_output(const Tensor& output);

// v / max(|v|, eps) along `dim`; differentiable (a zero vector stays zero, with a finite gradient).
Tensor unit_vectors(const Tensor& v, int dim, double eps = 1e-12);

}  // namespace sfa::models
