// The final joint of a part from its step estimates (paper §III-C: "the final joint parameters are the median of
// the step estimates"): type by majority (a tie goes to the mean prismatic probability), axis = the normalised
// component-wise median of the step axes after aligning their signs with the principal direction of the set
// (an axis's sign is meaningless, SPEC §2), pivot = the component-wise median of each step pivot's foot point
// on the fused axis direction (the point of its line nearest the origin), so pivots that slide along the axis
// agree. Each step's amount is re-signed with its axis; the observed range relative to the final state follows.
#pragma once
#include <vector>

#include "infer/articulated_model.h"
#include "infer/perception.h"

namespace sfa::infer {

// Throws std::invalid_argument on an empty list.
PartJoint fuse_step_joints(const std::vector<StepJoint>& steps);

}  // namespace sfa::infer
