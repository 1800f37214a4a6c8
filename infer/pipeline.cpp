#include "infer/pipeline.h"

#include <stdexcept>
#include <string>

#include "infer/joint_consensus.h"
#include "infer/joint_fusion.h"
#include "infer/same_hinge.h"
#include "models/voxel_volume.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"

namespace sfa::infer {

namespace {
const InferenceNets& checked(const InferenceNets& nets) {
  if (!nets.hold || !nets.push || !nets.aggregation || !nets.joint)
    throw std::invalid_argument("Pipeline: all four nets are needed (hold, push, aggregation, joint)");
  return nets;
}
}  // namespace

Pipeline::Pipeline(InferenceNets nets, const PipelineConfig& config, uint64_t seed,
                   std::unique_ptr<Perception> perception)
    : nets_(checked(nets)),
      config_(config),
      perception_(std::move(perception)),
      rng_(seed),
      seed_(seed),
      geometric_(nets_.grid()) {
  if (!perception_) perception_ = std::make_unique<LearnedPerception>(nets_.aggregation, nets_.joint, config_.perception);
}

bool parse_same_hinge(const std::string& name) {
  if (name == "merge") return true;
  if (name == "split") return false;
  throw std::invalid_argument("unknown same-hinge rule '" + name + "' (merge or split)");
}

const char* same_hinge_name(bool merge) { return merge ? "merge" : "split"; }

bool parse_joint_fusion(const std::string& name) {
  if (name == "consensus") return true;
  if (name == "median") return false;
  throw std::invalid_argument("unknown joint fusion '" + name + "' (consensus or median)");
}

const char* joint_fusion_name(bool consensus) { return consensus ? "consensus" : "median"; }

PerceptionStep Pipeline::observe(const Frame& frame) {
  const int64_t v = grid().resolution;
  if (!frame.points.defined() || frame.points.dim() != 2 || frame.points.size(1) != 9 || frame.points.size(0) < 2)
    throw std::invalid_argument("observation: expected points [n >= 2, 9], got " +
                                (frame.points.defined() ? frame.points.str() : std::string("none")));
  if (!frame.voxels.defined() || frame.voxels.shape() != Shape{7, v, v, v})
    throw std::invalid_argument("observation: expected voxels [7, " + std::to_string(v) + ", " + std::to_string(v) +
                                ", " + std::to_string(v) + "] (the nets' grid), got " +
                                (frame.voxels.defined() ? frame.voxels.str() : std::string("none")));
  if (!started()) {
    frame_ = frame;
    history_ = models::initial_history(frame.voxels);
    return PerceptionStep{history_, false, -1, false, {}};
  }
  const Frame prev = frame_;
  PerceptionStep step = perception_->update(history_, frame_, frame);
  ++steps_;
  history_ = step.history;
  frame_ = frame;
  if (config_.merge_same_hinge && step.has_joint && step.part_label >= 2 && !estimates_.count(step.part_label)) {
    const int known = same_hinge_part(history_, step.part_label, step.joint, estimates_, grid());
    if (known >= 0) {
      merge_part_channel(history_, step.part_label, known);
      step.history = history_;
      step.part_label = known;
    }
  }
  if (step.has_joint && step.part_label >= 2) {
    estimates_[step.part_label].push_back(step.joint);
    last_moved_[step.part_label] = steps_;
    if (config_.consensus_joint)
      evidence_[step.part_label].push_back(
          move_evidence(geometric_, prev, frame, history_labels(), step.part_label, grid()));
  }
  if (have_last_action_ && !step.moved)
    failed_.push_back({last_action_.push_point, last_action_.push_direction, last_action_.push_normal,
                       last_action_.push_label, steps_});
  have_last_action_ = false;
  return step;
}

PerceptionStep Pipeline::observe_views(const std::vector<datagen::RenderedView>& views,
                                       const std::vector<datagen::Camera>& cameras) {
  const datagen::Observation obs =
      datagen::make_observation(views, cameras, config_.observation, static_cast<uint32_t>(seed_ + 7919u * steps_));
  return observe(frame_from_observation(obs, grid()));
}

PerceptionStep Pipeline::observe_cloud(const RecordedCloud& cloud, const char* what) {
  return observe(frame_from_cloud(cloud, config_.observation, grid(), static_cast<uint32_t>(seed_ + 7919u * steps_), what));
}

PartJoint Pipeline::fused_joint(int label) const {
  const std::vector<StepJoint>& steps = estimates_.at(label);
  return config_.consensus_joint ? consensus_joint(geometric_, steps, evidence_.at(label), grid())
                                 : fuse_step_joints(steps);
}

Action Pipeline::next_action(int hold_index) {
  if (!started()) throw std::logic_error("Pipeline::next_action: observe() the object first");
  std::vector<KnownPart> known;
  if (config_.policy.known_part_push == KnownPartPush::Joint)
    for (const auto& [label, steps] : estimates_) known.push_back({label, fused_joint(label), last_moved_.at(label)});
  last_action_ = learned_action(*nets_.hold, *nets_.push, frame_, history_, config_.policy, rng_, failed_, hold_index,
                                known);
  have_last_action_ = true;
  return last_action_;
}

std::vector<int32_t> Pipeline::history_labels() const {
  if (!started()) return {};
  const std::vector<int64_t> l = argmax(history_, 0).to_vector<int64_t>();
  return std::vector<int32_t>(l.begin(), l.end());
}

ArticulatedModel Pipeline::model(const std::string& object_id) const {
  if (!started()) throw std::logic_error("Pipeline::model: nothing observed yet");
  ArticulatedModel m;
  m.object_id = object_id;
  const int64_t vol = history_.numel() / models::kHistoryChannels;
  const float* h = history_.data<float>();
  ModelPart base;
  base.label = 1;
  base.name = "base";
  base.mesh = extract_part_mesh(h + vol, grid(), config_.mesh);
  m.parts.push_back(std::move(base));
  for (const auto& [label, steps] : estimates_) {
    ModelPart part;
    part.label = label;
    part.name = "part_" + std::to_string(label);
    part.mesh = extract_part_mesh(h + label * vol, grid(), config_.mesh);
    part.has_joint = true;
    part.joint = fused_joint(label);
    m.parts.push_back(std::move(part));
  }
  return m;
}

}  // namespace sfa::infer
