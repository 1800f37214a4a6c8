// The simulator-free interaction–perception loop (paper §III, SPEC §4-5): what a robot program drives with its own
// observations, and what the simulated driver (infer/episode.h) and `sfa infer --observations` use.
//
//   Pipeline p(nets, config, seed);
//   p.observe(frame_0);                    // P_0, V_0; H_0 = every occupied voxel is the base (label 1)
//   for t = 1..T:
//     Action a = p.next_action();          // hold + push from the learned nets (or choose your own)
//     ... execute a, observe ...
//     p.observe(frame_t);                  // H_t = aggregation; a joint estimate when a tracked part moved
//   ArticulatedModel m = p.model();         // parts, fused joints, meshes
//
// Frames come from rendered RGB-D views with camera poses (observe_views), recorded clouds (observe_cloud) or are
// built by the caller (infer/frame.h), all in the normalised world frame of SPEC §2.
#pragma once
#include <map>
#include <memory>
#include <vector>

#include "datagen/observe/observation.h"
#include "infer/action_policy.h"
#include "infer/articulated_model.h"
#include "infer/frame.h"
#include "infer/inference_nets.h"
#include "infer/joint_consensus.h"
#include "infer/learned_perception.h"
#include "infer/part_mesh.h"
#include "infer/perception.h"

namespace sfa::infer {

struct PipelineConfig {
  LearnedPolicyConfig policy;
  LearnedPerceptionConfig perception;
  datagen::ObservationConfig observation;  // views / recorded clouds → P_t (n points) and V_t
  PartMeshConfig mesh;
  // A new part that turns about a known part's hinge and touches it is that part moved again (infer/same_hinge.h;
  // this project's deviation, docs/infer.md); false = every new label stays a part.
  bool merge_same_hinge = true;
  // A part's final joint: the step reading that explains all its moves best (infer/joint_consensus.h; this
  // project's deviation, docs/infer.md); false = the component-wise median of the step readings (the paper).
  bool consensus_joint = true;
};

// `--same-hinge`: "merge" (merge_same_hinge) | "split"; throws std::invalid_argument otherwise.
bool parse_same_hinge(const std::string& name);
const char* same_hinge_name(bool merge);
// `--joint-fusion`: "consensus" (consensus_joint) | "median"; throws std::invalid_argument otherwise.
bool parse_joint_fusion(const std::string& name);
const char* joint_fusion_name(bool consensus);

class Pipeline {
 public:
  // perception: null = the learned one (AggregationNet + JointNet of `nets`).
  Pipeline(InferenceNets nets, const PipelineConfig& config, uint64_t seed,
           std::unique_ptr<Perception> perception = nullptr);

  const models::VoxelGrid& grid() const { return nets_.grid(); }
  const PipelineConfig& config() const { return config_; }
  int steps() const { return steps_; }               // observations after the first
  bool started() const { return frame_.points.defined(); }

  // The first call sets P_0, V_0 and H_0 and returns an empty step; every later one is the observation after an
  // action and returns what perception made of it.
  PerceptionStep observe(const Frame& frame);
  PerceptionStep observe_views(const std::vector<datagen::RenderedView>& views,
                               const std::vector<datagen::Camera>& cameras);
  PerceptionStep observe_cloud(const RecordedCloud& cloud, const char* what = "point cloud");

  // The learned action for the current observation and history (throws before the first observe()). When the
  // next observe() sees no motion, this action's push goes into the push memory (LearnedPolicyConfig).
  // `hold_index` >= 0: hold that row of frame().points (a hold chosen elsewhere, e.g. by the robot's grasp
  // planner) and choose only the push; throws std::out_of_range when it is not a row.
  Action next_action(int hold_index = -1);
  const std::vector<FailedPush>& failed_pushes() const { return failed_; }

  const Frame& frame() const { return frame_; }
  const Tensor& history() const { return history_; }           // H_t [7, v, v, v]
  std::vector<int32_t> history_labels() const;                 // argmax of H_t, [v^3]
  // Step estimates per part label (2..6), in step order.
  const std::map<int, std::vector<StepJoint>>& part_estimates() const { return estimates_; }

  // Parts with at least one joint estimate become model parts with their fused joint (infer/joint_consensus.h, or
  // the median of infer/joint_fusion.h);
  // label 1 is the base; every part's mesh comes from its history channel (infer/part_mesh.h).
  ArticulatedModel model(const std::string& object_id = "object") const;
  // A part's joint from its step estimates so far (consensus or median, as model() fuses them).
  PartJoint fused_joint(int label) const;

 private:
  InferenceNets nets_;
  PipelineConfig config_;
  std::unique_ptr<Perception> perception_;
  nn::Rng rng_;
  uint64_t seed_;
  int steps_ = 0;
  Frame frame_;
  Tensor history_;
  std::map<int, std::vector<StepJoint>> estimates_;
  std::map<int, int> last_moved_;  // per part label, the step its last estimate came from
  HeuristicPerception geometric_;                       // scores joints on a move's change (consensus_joint)
  std::map<int, std::vector<MoveEvidence>> evidence_;   // per part label, parallel to estimates_
  bool have_last_action_ = false;  // next_action() since the last observe()
  Action last_action_;
  std::vector<FailedPush> failed_;
};

}  // namespace sfa::infer
