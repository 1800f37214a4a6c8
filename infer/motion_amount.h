// How far a part moved in one step, given its joint (axis, pivot, type): a 1-DOF search for the motion that
// takes the part's points at t back onto surfaces occupied at t-1. Only points that appeared at t (their voxel was
// free at t-1) are used, so the zero motion scores nothing and the still base cannot pull the answer to 0.
// Revolute: angles in [-pi, pi] (1° grid, refined to 0.05°); prismatic: distances in [-extent, extent] (one voxel
// grid, refined to a tenth). Score = fraction of points whose back-moved position lies in an occupied voxel of
// V_{t-1}; the answer is the middle of the plateau of best motions nearest to zero (occupancy is a step function,
// so the motion is known to about a voxel).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "models/model_config.h"
#include "tensor/tensor.h"

namespace sfa::infer {

struct MotionAmount {
  double amount = 0;  // rad about `axis` (right hand) or units along `axis`
  double score = 0;   // fraction of points explained, 0..1
};

// The xyz of the rows of `points` ([n, 9]: xyz first) whose voxel of `grid` is inside it and `keep`s: the moved
// surface a motion amount is estimated from (the part's points in voxels newly occupied at t).
std::vector<Eigen::Vector3f> points_in_voxels(const Tensor& points, const models::VoxelGrid& grid,
                                              const std::function<bool(int64_t voxel)>& keep);

// points: world positions at t; occupied_prev [v^3] (nonzero = occupied at t-1).
MotionAmount estimate_motion_amount(const std::vector<Eigen::Vector3f>& points, const std::vector<uint8_t>& occupied_prev,
                                    const models::VoxelGrid& grid, int type, const Eigen::Vector3d& axis,
                                    const Eigen::Vector3d& pivot);

}  // namespace sfa::infer
