// The evaluation metrics of SPEC §6 / docs/eval.md, each on its own and all of them for one episode
// (score_episode). Joint errors go through the part matching (infer/part_matching.h): a GT part's joint is
// compared with the joint of the predicted part matched to it.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "infer/episode.h"

namespace sfa::infer {

// Angle between two axes in degrees, the minimum over ±axis, in [0, 90] (never NaN).
double axis_angle_error_deg(const Eigen::Vector3d& predicted, const Eigen::Vector3d& truth);
// Distance between the predicted and the GT axis line (skew lines: along the common normal; parallel: point to
// line), in the normalised unit of SPEC §2.
double axis_position_error(const Eigen::Vector3d& predicted_pivot, const Eigen::Vector3d& predicted_axis,
                           const Eigen::Vector3d& truth_pivot, const Eigen::Vector3d& truth_axis);
// |s·predicted_motion − truth_motion| with s = the sign that aligns the predicted axis with the GT axis (a signed
// motion means nothing without its axis's sign). Revolute: radians; prismatic: normalised units.
double joint_state_error(const Eigen::Vector3d& predicted_axis, double predicted_motion,
                         const Eigen::Vector3d& truth_axis, double truth_motion);

// Per step: optimal (SPEC §6) when it moved a movable joint not moved before; once every one of the object's
// `movable_joints` joints has moved, any step that moves something is optimal; a step that moves nothing never is.
std::vector<bool> optimal_actions(const std::vector<StepRecord>& steps, int movable_joints);
// optimal / all steps; 0 for an episode without steps.
double optimal_action_ratio(const std::vector<StepRecord>& steps, int movable_joints);

// Mean over `part_ids` of the matched IoU (match_parts) of each GT part; a part without a match counts 0.
double mean_part_iou(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth,
                     const std::vector<int>& part_ids);

// Everything scored for one GT part. NaN = not applicable / not available (see docs/eval.md).
struct PartScore {
  int truth_id = 1;              // 1 = base, 2.. movable
  int predicted_label = -1;      // matched predicted label, -1 none
  double iou = 0;
  double chamfer = 0;            // ×1000 squared-L2 Chamfer distance; NaN when either mesh is missing
  // Joint (movable GT parts): found = the matched predicted part has a joint.
  int truth_type = -1;
  int predicted_type = -1;
  bool joint_found = false;
  bool type_correct = false;
  double axis_angle_deg = 0;     // NaN when no joint was found
  double axis_position_error = 0;  // revolute GT joints with a found joint; NaN otherwise
  double state_error = 0;        // |PartJoint::motion vs GT motion|: revolute degrees, prismatic units; NaN: no joint
};

struct EpisodeScore {
  std::string object_id, category, method;
  uint64_t seed = 0;
  int steps = 0, optimal_steps = 0, movable_joints = 0;
  double optimal_action_ratio = 0;
  // Action diagnosis (StepRecord): fraction of steps pushing a part worth moving (StepRecord::push_on_target) / holding the base, and the
  // mean push direction error over the steps that pushed a movable part (NaN: none did).
  double push_on_target_ratio = 0, hold_on_base_ratio = 0;
  double push_direction_error_deg = std::numeric_limits<double>::quiet_NaN();
  double mean_part_iou = 0;              // mean IoU over all GT parts (base included)
  std::vector<double> iou_after_step;    // mean GT-part IoU of H_t, t = 1..T (mean_part_iou of the step volumes)
  std::vector<PartScore> parts;          // one per GT part, ascending id
  double seconds_total = 0;
};

// Scores one episode: the part matching on the final label volumes, Chamfer distance of every matched part's
// mesh (`chamfer_samples` per mesh, seeded from the episode seed), the joint errors and the action counts.
// Throws std::invalid_argument when the label volumes do not match in size.
EpisodeScore score_episode(const EpisodeResult& result, int chamfer_samples = 10000);

}  // namespace sfa::infer
