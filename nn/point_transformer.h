// Point Transformer (Zhao et al. 2021) as in the reference implementation POSTECH-CVLab/point-transformer
// (model/pointtransformer/pointtransformer_seg.py): the vector-attention layer, the residual block, the
// transitions down (FPS + kNN + max pool) and up (3-NN interpolation), and the U-shaped segmentation network.
//
// Parameter names are the reference's state_dict names inside each layer (linear_q, linear_p.0, linear_w.3,
// bn1, transformer2, linear1.0, ...); the network's stages are enc.<i>.<j> / dec.<i>.<j> (dec.0 is the coarsest)
// where the reference has enc<i+1>.<j> / dec<5-i>.<j>, and the head is cls.0 / cls.1 / cls.3.
//
// A batch is a list of clouds concatenated row-wise with their Offsets (nn/point_ops.h). Where a level has fewer
// points than k, every kNN there uses k' = neighbour_count(k, offsets) = min(k, smallest cloud of the level).
#pragma once
#include <memory>
#include <vector>

#include "nn/init.h"
#include "nn/linear.h"
#include "nn/module.h"
#include "nn/norm.h"
#include "nn/point_ops.h"

namespace sfa::nn {

// Positions [N, 3], features [N, C] and the cloud offsets of one level of the network.
struct PointLevel {
  Tensor p, x;
  Offsets o;
};

// A module holding named children only (the reference's nn.Sequential of Linear/BN with ReLUs in between).
class ModuleGroup : public Module {
 public:
  template <class M>
  std::shared_ptr<M> add(const std::string& name, std::shared_ptr<M> m) {
    return register_module(name, std::move(m));
  }
};

// out_i = sum_j softmax_j(gamma(k_j - q_i + delta_ij)) * (v_j + delta_ij), delta_ij = theta(p_j - p_i),
// each of the planes / share_planes weight channels shared by share_planes output channels.
class PointTransformerLayer : public Module {
 public:
  PointTransformerLayer(int64_t planes, int64_t share_planes, int64_t nsample, Rng& rng);
  // nb: the kNN of the level (knn(p, o, p, o, neighbour_count(nsample, o))), shared by the blocks of a level.
  Tensor forward(const Tensor& p, const Tensor& x, const Neighbourhood& nb) const;
  Tensor forward(const Tensor& p, const Tensor& x, const Offsets& o) const;  // computes the kNN itself
  Neighbourhood neighbours(const Tensor& p, const Offsets& o) const;

  int64_t planes, share_planes, nsample;
  std::shared_ptr<Linear> linear_q, linear_k, linear_v;
  std::shared_ptr<Linear> linear_p0, linear_p3;  // linear_p = Linear(3,3) -> BN(3) -> ReLU -> Linear(3,C)
  std::shared_ptr<BatchNorm1d> linear_p1;
  std::shared_ptr<BatchNorm1d> linear_w0, linear_w3;  // linear_w = BN -> ReLU -> Linear -> BN -> ReLU -> Linear
  std::shared_ptr<Linear> linear_w2, linear_w5;
};

// relu(bn3(linear3(relu(bn2(layer(relu(bn1(linear1(x)))))))) + x), linear1/linear3 without bias.
class PointTransformerBlock : public Module {
 public:
  PointTransformerBlock(int64_t planes, int64_t share_planes, int64_t nsample, Rng& rng);
  Tensor forward(const Tensor& p, const Tensor& x, const Neighbourhood& nb) const;
  Tensor forward(const Tensor& p, const Tensor& x, const Offsets& o) const;

  std::shared_ptr<Linear> linear1, linear3;
  std::shared_ptr<BatchNorm1d> bn1, bn2, bn3;
  std::shared_ptr<PointTransformerLayer> transformer2;
};

// stride 1: relu(bn(linear(x))) on the same points. stride s > 1: FPS to count / s points per cloud, group the
// nsample nearest points of the full level around each (relative xyz ++ features), relu(bn(linear)), max over
// the neighbours.
class TransitionDown : public Module {
 public:
  TransitionDown(int64_t in_planes, int64_t out_planes, int64_t stride, int64_t nsample, Rng& rng);
  PointLevel forward(const PointLevel& in) const;

  int64_t stride, nsample;
  std::shared_ptr<Linear> linear;
  std::shared_ptr<BatchNorm1d> bn;
};

// Fine level: relu(bn(linear1(x_fine))) + interpolate(relu(bn(linear2(x_coarse)))).
// Head (coarsest level, out_planes = 0): relu(bn(linear1([x, relu(linear2(mean of x over its cloud))]))).
class TransitionUp : public Module {
 public:
  TransitionUp(int64_t in_planes, int64_t out_planes, Rng& rng);  // out_planes 0 = head
  Tensor forward(const PointLevel& fine, const PointLevel& coarse) const;
  Tensor forward_head(const PointLevel& level) const;

  bool head;
  std::shared_ptr<Linear> linear1_0, linear2_0;
  std::shared_ptr<BatchNorm1d> linear1_1, linear2_1;  // linear2_1 undefined for the head
};

struct PointTransformerConfig {
  int64_t in_channels = 6;  // counts xyz, as the reference's `c`: input = [p, x] (or p alone when 3)
  int64_t out_channels = 13;
  std::vector<int64_t> planes{32, 64, 128, 256, 512};
  std::vector<int64_t> blocks{1, 2, 3, 5, 2};  // PointTransformerBlocks after each TransitionDown
  std::vector<int64_t> strides{1, 4, 4, 4, 4};
  std::vector<int64_t> nsample{8, 16, 16, 16, 16};
  int64_t share_planes = 8;
  void validate() const;  // throws std::invalid_argument naming the bad field
};

// Encoder (TransitionDown + blocks per stage) - decoder (TransitionUp + one block per stage) - head
// Linear -> BN -> ReLU -> Linear: per-point logits [N, out_channels].
class PointTransformerSeg : public Module {
 public:
  PointTransformerSeg(const PointTransformerConfig& config, Rng& rng);
  // p [N, 3], x [N, in_channels - 3] (undefined when in_channels == 3), o the cloud offsets.
  Tensor forward(const Tensor& p, const Tensor& x, const Offsets& o) const;
  // A list of clouds: concatenated, run as one batch; the result is [sum N_b, out_channels] in the same order.
  Tensor forward(const std::vector<Tensor>& ps, const std::vector<Tensor>& xs) const;

  PointTransformerConfig config;
  struct EncoderStage {
    std::shared_ptr<TransitionDown> down;
    std::vector<std::shared_ptr<PointTransformerBlock>> blocks;
  };
  struct DecoderStage {
    std::shared_ptr<TransitionUp> up;
    std::shared_ptr<PointTransformerBlock> block;
  };
  std::vector<EncoderStage> enc;
  std::vector<DecoderStage> dec;  // dec[0] is the coarsest level
  std::shared_ptr<Linear> cls0, cls3;
  std::shared_ptr<BatchNorm1d> cls1;
};

}  // namespace sfa::nn
