// The action inference nets of paper §III-A / SPEC §4: two Point Transformer encoder–decoders
// (nn::PointTransformerSeg, child "backbone") over the per-point inputs of models/point_input.h.
//  * HoldNet: 16 channels (P_t ⊕ H_t at the point) → one hold logit per point (sigmoid = hold score).
//  * PushNet: 17 channels (+ distance to the chosen hold point) → a 3D flow vector per point; its direction is the
//    push direction, its magnitude the push score (head `flow`, the paper). With head `score_flow` a movability
//    logit comes first ([n, 4]: logit, flow): push score = sigmoid(logit) · |flow| (push_scores).
#pragma once
#include <memory>
#include <vector>

#include "models/net.h"
#include "models/point_input.h"
#include "nn/init.h"
#include "nn/point_transformer.h"

namespace sfa::models {

// The backbone's nn config for a hold/push ModelConfig with the given channel counts (in counts xyz).
nn::PointTransformerConfig point_transformer_config(const ModelConfig& config, int64_t in_channels,
                                                    int64_t out_channels);

class HoldNet : public Net {
 public:
  HoldNet(const ModelConfig& config, nn::Rng& rng);
  Tensor forward(const PointBatch& batch) const;  // [N] logits over the batch's rows
  Tensor forward(const PointInput& cloud) const;  // [n]
  std::shared_ptr<nn::PointTransformerSeg> backbone;
};

class PushNet : public Net {
 public:
  PushNet(const ModelConfig& config, nn::Rng& rng);
  Tensor forward(const PointBatch& batch) const;  // [N, 3] flow, or [N, 4] logit + flow (head score_flow)
  Tensor forward(const PointInput& cloud) const;  // [n, 3] / [n, 4]
  std::shared_ptr<nn::PointTransformerSeg> backbone;
};

int64_t push_output_channels(PushHead head);  // 3 | 4
// The two parts of a PushNet output (views; `logit` undefined for head flow).
struct PushOutput {
  Tensor logit;  // [N, 1]
  Tensor flow;   // [N, 3]
};
PushOutput split_push_output(const Tensor& output, PushHead head);
// Push score of each point: |flow| (head flow) or sigmoid(logit) · |flow| (head score_flow).
std::vector<double> push_scores(const Tensor& output, PushHead head);

}  // namespace sfa::models
