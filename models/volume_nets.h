// The volumetric nets of paper §III-B/C / SPEC §4: 3D U-Nets (models/unet3d.h, child "unet") on the model's grid.
//  * AggregationNet: H_{t-1} ⊕ V_{t-1} ⊕ V_t [N, 21, v, v, v] → H_t logits [N, 7, v, v, v] (softmax over dim 1
//    gives the history probabilities).
//  * JointNet: V_{t-1} ⊕ V_t [N, 14, v, v, v] → [N, 5, v, v, v]: joint-type logit (sigmoid = P(prismatic), SPEC §2
//    type 1), axis (3, unnormalised; split_joint_output normalises it), revolute pivot distance (1).
// Both check that the input grid is the config's v^3. With `unet.backend: sparse` the U-Net is a SparseUNet3d
// (models/sparse_unet3d.h) run on the active sites (models/sparse_sites.h) and the same dense interface is kept:
// the input is gathered at the sites and the output scattered back; the joint net outputs 0 off its sites
// (V_{t-1} ∪ V_t), the aggregation net free-space logits (kInactiveFreeLogit for class 0, 0 for the others)
// off its sites (H_{t-1} not free ∪ V_{t-1} ∪ V_t, grown by unet.site_margin).
#pragma once
#include <memory>

#include "models/net.h"
#include "models/sparse_unet3d.h"
#include "models/unet3d.h"
#include "nn/init.h"

namespace sfa::models {

inline constexpr double kInactiveFreeLogit = 10.0;  // softmax → P(free) = 0.9997 off the sparse sites

class AggregationNet : public Net {
 public:
  AggregationNet(const ModelConfig& config, nn::Rng& rng);
  Tensor forward(const Tensor& x) const;
  // The same logits; with `target` (H_t labels [N, v, v, v], int64) and the generative decoder, `aux` gets its
  // child-occupancy logits and targets (the target's non-free voxels), and in training mode those voxels' sites
  // are created too (teacher forcing). `sites` (backend sparse): the sites the output was computed on.
  Tensor forward(const Tensor& x, const Tensor& target, SparseDecoderAux* aux,
                 std::shared_ptr<const nn::SparseLevel>* sites = nullptr) const;
  bool generative() const { return sparse_unet && sparse_unet->generative(); }
  std::shared_ptr<UNet3d> unet;                // backend dense
  std::shared_ptr<SparseUNet3d> sparse_unet;   // backend sparse (registered as "unet" too)
};

class JointNet : public Net {
 public:
  JointNet(const ModelConfig& config, nn::Rng& rng);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<UNet3d> unet;                // backend dense
  std::shared_ptr<SparseUNet3d> sparse_unet;   // backend sparse (registered as "unet" too)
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
