// A push after which perception saw no motion: what the push memory (infer/action_policy.h) and the known-part
// push (infer/known_part_push.h) remember.
#pragma once
#include <Eigen/Core>

namespace sfa::infer {

struct FailedPush {
  Eigen::Vector3f point = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = Eigen::Vector3f::UnitX();  // unit
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();      // at the point; zero = unknown (no face memory)
  int label = -1;  // argmax H_t at the point when it was chosen (-1 = not known)
  int step = 0;    // the step it was made at (1-based; 0 = not known)
};

}  // namespace sfa::infer
