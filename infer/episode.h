// One closed interaction–perception episode on a simulated object (paper §III, SPEC §4–5): the driver that owns
// the Bullet simulation and the camera rig, asks the policy for an action, executes it physically (hold =
// point-to-point constraint, push = force for a fixed time), renders the new observation and hands it to the
// simulator-free infer::Pipeline. It also records the ground truth that `sfa infer` and `sfa eval` score the
// result against. The Pipeline alone is what a robot program drives with its own observations.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "datagen/episodes/datagen_config.h"
#include "datagen/objects/articulated_object.h"
#include "datagen/sim/sim_config.h"
#include "infer/articulated_model.h"
#include "infer/pipeline.h"

namespace sfa::infer {

// What one interaction step did and what perception made of it.
struct StepRecord {
  int t = 0;                                        // 1..T
  Eigen::Vector3f hold_point = Eigen::Vector3f::Zero();
  Eigen::Vector3f push_point = Eigen::Vector3f::Zero();
  Eigen::Vector3f push_direction = Eigen::Vector3f::UnitX();   // unit
  // Ground truth of the simulator: which movable joints moved (|dq| above SPEC §3's thresholds) and by how much.
  std::vector<int> moved_joints;
  std::vector<double> moved_amounts;                // dq of each moved joint (rad or normalised units)
  bool optimal = false;                             // SPEC §6: moved a not-yet-discovered joint (or any, once all are)
  // The action against the ground truth before it ran (a diagnosis of the policy, docs/eval.md "Action diagnosis"):
  // the movable joint owning the push / hold point's link (-1: the base, or no point of P_t), whether the push
  // point lay on a part worth moving (SPEC §6: not moved before, or any movable one once all have), and the angle between the push direction and that part's motion at
  // the point (datagen::push_flow_move: towards the farther limit, either sign where both sides have room; NaN
  // when the push point is not on a movable part).
  int push_joint = -1, hold_joint = -1;
  bool push_on_target = false;
  double push_direction_error_deg = std::numeric_limits<double>::quiet_NaN();
  // Perception: did it see motion, which part label the step's joint estimate went to (-1: none).
  bool perceived_motion = false;
  int part_label = -1;
  int joint_type = -1;                              // kRevolute / kPrismatic of the step estimate, -1 none
  Eigen::Vector3d joint_axis = Eigen::Vector3d::Zero(), joint_pivot = Eigen::Vector3d::Zero();
  double joint_amount = 0;                          // estimated motion of the part in this step (rad / units)
  double part_iou_after = 0;                        // mean GT-part IoU of the history after this step
  double seconds_policy = 0, seconds_sim = 0, seconds_observe = 0, seconds_perception = 0;
};

// Ground truth of the object at the end of the episode, in the normalised frame.
struct GroundTruthPart {
  int part_id = 1;                 // 1 = base (root link and everything fixed to it), 2.. one per movable joint
  int joint = -1;                  // index into ArticulatedObject::joints (-1 for the base)
  int joint_type = -1;             // kRevolute / kPrismatic
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), pivot = Eigen::Vector3d::Zero();   // world, final state
  double motion = 0;               // q_final - q_initial of the joint (rad / units)
  TriangleMesh mesh;               // the part's visual surface at the final state (open, as modelled)
};

struct EpisodeResult {
  std::string object_id, category, policy;
  uint64_t seed = 0;
  ArticulatedModel model;                 // the product
  std::vector<StepRecord> steps;          // T entries
  std::vector<int32_t> predicted_labels;  // [v^3] argmax of the final history H_T (0 free, 1 base, 2.. parts)
  std::vector<int32_t> truth_labels;      // [v^3] GT part id of every voxel seen during the episode (0 free)
  int resolution = 0;                     // v
  std::vector<GroundTruthPart> truth_parts;  // [0] is the base
  // Per step t = 0..T (0 = before any action): argmax of H_t and the GT part ids of everything seen up to t,
  // for the "IoU w.r.t. steps" curve.
  std::vector<std::vector<int32_t>> step_predicted_labels, step_truth_labels;
  std::vector<std::vector<float>> step_points;  // P_t [n * 9] for t = 0..T (result.png)
  double seconds_model = 0;   // building the model: joint fusion + mesh extraction
  double seconds_total = 0;
};

enum class ActionPolicy { Learned, Oracle, Random };
const char* policy_name(ActionPolicy p);          // "learned", "gt", "random"
ActionPolicy parse_policy(const std::string& name);  // throws std::invalid_argument on an unknown name

struct EpisodeOptions {
  int steps = 5;                          // T (paper: 5)
  ActionPolicy policy = ActionPolicy::Learned;
  // Learned policy only: hold a uniformly drawn visible point of the base (the GT-Hold diagnostic, eval method
  // `gt-hold`) and push with the learned net given that hold — separates the hold net's share of failed actions.
  bool oracle_hold = false;
  bool random_initial_state = false;      // closed (rest state), or uniform inside the limits (seeded)
  PipelineConfig pipeline;                // policy / perception / observation / mesh settings
  datagen::CameraRigConfig cameras;       // the K RGB-D cameras, fixed for the episode (jitter seeded)
  datagen::RasterConfig raster;
  datagen::DepthNoiseConfig depth_noise;
  float history_leaf = 0.02f;             // ground-truth surface history (datagen's H_t^gt bookkeeping)
  datagen::SimConfig sim;                 // push force / duration, hold, damping, "moved" thresholds
  uint64_t seed = 0;
  bool quiet = true;                      // false: one progress line per step on stderr
};

// The camera / observation settings of a datagen config (the nets were trained on observations made so).
void apply_datagen_config(const datagen::DatagenConfig& config, EpisodeOptions& options);

// Runs one episode: the object is loaded into Bullet at its initial state and observed (P_0, V_0, H_0); each step
// asks the policy for an action, executes it physically (hold constraint at the hold point, push force at the
// push point), observes, and updates the Pipeline; at the end the model is built and the ground truth recorded.
// `perception` null = the learned one. Throws on an object the simulator cannot take, an empty observation, or
// an observation grid that differs from the nets'.
EpisodeResult run_episode(const datagen::ArticulatedObject& object, const InferenceNets& nets,
                          const EpisodeOptions& options, std::unique_ptr<Perception> perception = nullptr);

}  // namespace sfa::infer
