// Task metrics of the per-epoch validation (train/README.md "Metrics"), on one sample at a time:
//  * hold: precision of the top-k hold scores (fraction of the k best-scored points that are ground-truth hold
//    points, k = min(top_k, n));
//  * push: the best push is the point with the largest predicted flow; its angle (degrees) to the ground-truth
//    flow there, 90 when that point does not move (a push on a still point moves nothing), and whether it moves;
//    against the canonical target (push_flow) either sign counts where the part can move both ways;
//  * aggregation: voxel IoU per part label 1..6 present in the ground truth (argmax of the logits vs H_t^gt);
//  * joint: over the moved part's voxels, the type from the mean type probability, the axis from the mean
//    predicted unit axis (angle in degrees, min over ±), the pivot read back from the predicted distances
//    (models/joint_geometry.h) and its error = distance between the predicted and true axis lines (revolute).
// MetricTable averages named values over samples (each metric over the samples that define it).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "models/model_config.h"
#include "models/joint_geometry.h"

namespace sfa::train {

// The joint geometry lives in models/ (inference reads joints back with it too).
using models::Vec3;
using models::JointEstimate;
using models::estimate_joint;
using models::canonical_axis;
using models::distance_to_line;
using models::line_distance;
using models::axis_angle_deg;
using models::pivot_from_distances;

double topk_hold_precision(const float* scores, const float* hold_labels, int64_t n, int64_t k);

struct PushOutcome {
  double angle_deg = 90;
  bool on_moving_point = false;
};
// flow [n, 3] predicted / ground truth; a ground-truth flow below `still` counts as no motion. Where
// `reversible` [n] (optional) is non-zero at the chosen point, either sign of the ground truth is right: the
// angle is min(a, 180 - a).
// `scores` [n] (optional) picks the push point instead of |flow| (models::push_scores).
PushOutcome best_push(const float* flow, const float* flow_gt, int64_t n, double still,
                      const float* reversible = nullptr, const double* scores = nullptr);

// IoU per label 1..6 that the ground truth holds (absent labels are not in the map).
std::map<int, double> part_ious(const int64_t* predicted, const int64_t* truth, int64_t voxels);

class MetricTable {
 public:
  void add(const std::string& name, double value);
  // Mean per name; names in first-added order.
  std::vector<std::pair<std::string, double>> means() const;

 private:
  std::vector<std::string> order_;
  std::map<std::string, std::pair<double, int64_t>> sums_;
};

}  // namespace sfa::train
