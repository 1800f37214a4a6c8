#include "infer/metrics.h"

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "infer/chamfer_distance.h"
#include "infer/part_matching.h"
#include "models/joint_geometry.h"

namespace sfa::infer {

namespace {

models::Vec3 vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const ModelPart* find_part(const ArticulatedModel& model, int label) {
  for (const ModelPart& p : model.parts)
    if (p.label == label) return &p;
  return nullptr;
}

}  // namespace

double axis_angle_error_deg(const Eigen::Vector3d& predicted, const Eigen::Vector3d& truth) {
  return models::axis_angle_deg(vec3(predicted), vec3(truth));
}

double axis_position_error(const Eigen::Vector3d& predicted_pivot, const Eigen::Vector3d& predicted_axis,
                           const Eigen::Vector3d& truth_pivot, const Eigen::Vector3d& truth_axis) {
  return models::line_distance(vec3(predicted_pivot), vec3(predicted_axis), vec3(truth_pivot), vec3(truth_axis));
}

double joint_state_error(const Eigen::Vector3d& predicted_axis, double predicted_motion,
                         const Eigen::Vector3d& truth_axis, double truth_motion) {
  const double s = predicted_axis.dot(truth_axis) < 0 ? -1.0 : 1.0;
  return std::abs(s * predicted_motion - truth_motion);
}

std::vector<bool> optimal_actions(const std::vector<StepRecord>& steps, int movable_joints) {
  std::set<int> discovered;
  std::vector<bool> out;
  out.reserve(steps.size());
  for (const StepRecord& step : steps) {
    const bool all_known = static_cast<int>(discovered.size()) >= movable_joints;
    bool optimal = false;
    for (int j : step.moved_joints) {
      if (all_known || !discovered.count(j)) optimal = true;
    }
    for (int j : step.moved_joints) discovered.insert(j);
    out.push_back(optimal);
  }
  return out;
}

double optimal_action_ratio(const std::vector<StepRecord>& steps, int movable_joints) {
  if (steps.empty()) return 0;
  int optimal = 0;
  for (bool o : optimal_actions(steps, movable_joints)) optimal += o;
  return static_cast<double>(optimal) / static_cast<double>(steps.size());
}

double mean_part_iou(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth,
                     const std::vector<int>& part_ids) {
  if (part_ids.empty()) return 0;
  std::map<int, double> iou;
  for (const PartMatch& m : match_parts(predicted, truth)) iou[m.truth_id] = m.iou;
  double sum = 0;
  for (int id : part_ids) sum += iou.count(id) ? iou[id] : 0.0;
  return sum / static_cast<double>(part_ids.size());
}

EpisodeScore score_episode(const EpisodeResult& result, int chamfer_samples) {
  EpisodeScore score;
  score.object_id = result.object_id;
  score.category = result.category;
  score.method = result.policy;
  score.seed = result.seed;
  score.seconds_total = result.seconds_total;
  score.steps = static_cast<int>(result.steps.size());
  for (const GroundTruthPart& gt : result.truth_parts) score.movable_joints += gt.joint >= 0;
  for (bool o : optimal_actions(result.steps, score.movable_joints)) score.optimal_steps += o;
  score.optimal_action_ratio = optimal_action_ratio(result.steps, score.movable_joints);
  int on_undiscovered = 0, on_base = 0, with_direction = 0;
  double direction_sum = 0;
  for (const StepRecord& r : result.steps) {
    on_undiscovered += r.push_on_target;
    on_base += r.hold_joint < 0;
    if (std::isfinite(r.push_direction_error_deg)) direction_sum += r.push_direction_error_deg, ++with_direction;
  }
  if (score.steps > 0) {
    score.push_on_target_ratio = static_cast<double>(on_undiscovered) / score.steps;
    score.hold_on_base_ratio = static_cast<double>(on_base) / score.steps;
  }
  if (with_direction > 0) score.push_direction_error_deg = direction_sum / with_direction;
  std::vector<int> part_ids;
  for (const GroundTruthPart& gt : result.truth_parts) part_ids.push_back(gt.part_id);
  // The curve from the per-step label volumes (t = 1..T) when the episode kept them, else the loop's own figure.
  const bool have_step_labels = result.step_predicted_labels.size() == result.steps.size() + 1 &&
                                result.step_truth_labels.size() == result.steps.size() + 1;
  for (size_t t = 0; t < result.steps.size(); ++t)
    score.iou_after_step.push_back(have_step_labels ? mean_part_iou(result.step_predicted_labels[t + 1],
                                                                    result.step_truth_labels[t + 1], part_ids)
                                                    : result.steps[t].part_iou_after);

  std::map<int, PartMatch> matches;
  for (const PartMatch& m : match_parts(result.predicted_labels, result.truth_labels)) matches[m.truth_id] = m;

  for (const GroundTruthPart& gt : result.truth_parts) {
    PartScore ps;
    ps.truth_id = gt.part_id;
    ps.truth_type = gt.joint >= 0 ? gt.joint_type : -1;
    if (auto it = matches.find(gt.part_id); it != matches.end()) {
      ps.predicted_label = it->second.predicted_label;
      ps.iou = it->second.iou;
    }
    const ModelPart* pred = ps.predicted_label >= 1 ? find_part(result.model, ps.predicted_label) : nullptr;
    ps.chamfer = kNaN;
    if (pred) {
      const uint64_t seed = result.seed * 1000003ull + static_cast<uint64_t>(gt.part_id) * 2;
      const auto a = sample_surface(pred->mesh, chamfer_samples, seed);
      const auto b = sample_surface(gt.mesh, chamfer_samples, seed + 1);
      if (!a.empty() && !b.empty()) ps.chamfer = chamfer_distance(a, b);
    }
    ps.axis_angle_deg = ps.axis_position_error = ps.state_error = kNaN;
    if (gt.joint >= 0 && pred && pred->has_joint) {
      const PartJoint& j = pred->joint;
      ps.joint_found = true;
      ps.predicted_type = j.type;
      ps.type_correct = j.type == gt.joint_type;
      ps.axis_angle_deg = axis_angle_error_deg(j.axis, gt.axis);
      if (gt.joint_type == kRevolute) ps.axis_position_error = axis_position_error(j.pivot, j.axis, gt.pivot, gt.axis);
      const double err = joint_state_error(j.axis, j.motion, gt.axis, gt.motion);
      ps.state_error = gt.joint_type == kRevolute ? err * 180.0 / M_PI : err;
    }
    score.parts.push_back(ps);
  }
  double sum = 0;
  for (const PartScore& ps : score.parts) sum += ps.iou;
  score.mean_part_iou = score.parts.empty() ? 0 : sum / static_cast<double>(score.parts.size());
  return score;
}

}  // namespace sfa::infer
