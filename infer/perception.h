// The perception side of the loop (paper §III-B/C): from the history H_{t-1} and the observations before and after
// an action, the new history H_t and, when something moved, the step's joint estimate for the part that moved.
// Two implementations: the learned one (AggregationNet + JointNet, infer/learned_perception.h) and the ICP
// baseline of the paper (infer/heuristic_perception.h). The Pipeline (infer/pipeline.h) owns one of them.
#pragma once
#include <Eigen/Core>
#include <memory>

#include "models/model_config.h"
#include "tensor/tensor.h"

namespace sfa::infer {

// One observation in the normalised world frame (SPEC §2-3).
struct Frame {
  Tensor points;  // [n, 9] float32: xyz, normal, rgb in [0, 1] (the point nets' input P_t)
  Tensor voxels;  // [7, v, v, v] float32: occupancy, mean normal, mean rgb (V_t)
};

// The joint of one step, for the part that moved in it.
struct StepJoint {
  int type = 0;                                      // kRevolute / kPrismatic (infer/articulated_model.h)
  double prismatic_probability = 0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // unit
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();   // on the axis (revolute); the part's centre (prismatic)
  double amount = 0;                                 // signed motion along/about `axis` in this step
};

struct PerceptionStep {
  Tensor history;            // H_t [7, v, v, v] float32 probabilities (sum 1 over the channels per voxel)
  bool moved = false;        // motion was perceived
  int part_label = -1;       // 2..6: the part the joint estimate belongs to; -1 when nothing (tracked) moved
  bool has_joint = false;
  StepJoint joint;
};

class Perception {
 public:
  virtual ~Perception() = default;
  virtual const char* name() const = 0;
  // history_prev: H_{t-1} [7, v, v, v]; prev / cur: the observations before and after the action.
  virtual PerceptionStep update(const Tensor& history_prev, const Frame& prev, const Frame& cur) = 0;
};

}  // namespace sfa::infer
