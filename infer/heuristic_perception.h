// The paper's heuristic baseline (§IV "Heuristic", SPEC §6) as a Perception: no learned module at all.
//  1. moved region = voxels whose occupancy changed between V_{t-1} and V_t;
//  2. changed points = the points of P_{t-1} in voxels vacated at t and of P_t in voxels newly occupied at t;
//     point-to-point PCL ICP between them from 37 starts gives candidate rigid motions (R, t) (one start stops in
//     a local minimum for rotations of tens of degrees);
//  3. each of the best candidates is refined by point-to-plane ICP (the points' normals) between the points within
//     3 voxels of the changed ones — the moving part, also where it slid along itself — and scored by the
//     fraction of that region it puts onto P_t; the coarse candidates that rotate by more than
//     `revolute_min_angle` compete unrefined too (the refinement can spin a round lid about its own normal); of
//     the candidates within 3 % of the best score the one with the smallest rotation wins (a box is symmetric: a
//     flip fits as well as the true translation); a last
//     point-to-plane ICP on the moved points (displaced by more than a voxel onto P_t) gives the motion;
//  4. screw axis of (R, t): rotation angle θ above `revolute_min_angle` → revolute about the screw axis (pivot =
//     its point nearest the moved part's centre), otherwise prismatic along t;
//  5. parts: the moved points' voxels at t, largest 26-connected cluster; the step's label is the known part
//     (history label >= 2) most of the moved points of P_{t-1} carried, or a new label when they carried none.
// The history it returns is one-hot: the previous argmax labels with the moved part's voxels carried along by
// (R, t) and every newly occupied voxel as base/undiscovered (label 1).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "infer/perception.h"
#include "models/model_config.h"

namespace sfa::infer {

struct HeuristicConfig {
  double revolute_min_angle_deg = 5.0;  // below: prismatic
  int min_moved_points = 20;            // fewer moved points on either side: no motion perceived
  double min_motion = 0.03;             // a rigid motion displacing the moved points less (mean): no motion
  int icp_iterations = 60;
};

// A rigid motion x -> rotation x + translation.
struct RigidMotion {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

// A point with its unit normal (zero when unknown).
struct OrientedPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero(), normal = Eigen::Vector3f::Zero();
};

// PCL ICP of `source` onto `target` from `guess`: point-to-plane (target normals) when `use_normals`, else
// point-to-point; correspondences farther than `max_distance` are ignored. Throws std::invalid_argument on an
// empty set.
RigidMotion icp_rigid_motion(const std::vector<OrientedPoint>& source, const std::vector<OrientedPoint>& target,
                             const RigidMotion& guess, double max_distance, int iterations, bool use_normals);

// The fraction of `source` points that `motion` puts within `distance` of a `target` point.
double inlier_fraction(const std::vector<OrientedPoint>& source, const std::vector<OrientedPoint>& target,
                       const RigidMotion& motion, double distance);

// The joint of a rigid motion (screw decomposition): revolute when the rotation angle exceeds the threshold,
// with the screw axis, pivot = the axis point nearest `centre` and amount = the angle; prismatic otherwise, along
// the translation (amount = its length, pivot = `centre`).
StepJoint joint_from_rigid_motion(const RigidMotion& motion, const Eigen::Vector3d& centre,
                                  double revolute_min_angle_deg);

// A step's change: the points of P_{t-1} in voxels vacated at t and of P_t in voxels newly occupied at t, and the
// points of each within 3 voxels of those (the region the registrations are scored on; empty when either side is).
struct ChangeRegion {
  std::vector<OrientedPoint> vacated, arrived, region_prev, region_cur;
};

// A translation-only registration of a step's change and its score (HeuristicPerception::surface_explained_fraction).
struct Translation {
  Eigen::Vector3d translation;
  double score = 0;
};

class HeuristicPerception final : public Perception {
 public:
  explicit HeuristicPerception(const models::VoxelGrid& grid, HeuristicConfig config = {});
  const char* name() const override { return "heuristic"; }
  PerceptionStep update(const Tensor& history_prev, const Frame& prev, const Frame& cur) override;

  // The step's change: steps 2 and 3 above, as update() finds them.
  ChangeRegion change_region(const Frame& prev, const Frame& cur) const;

  // The translation alone that best carries the changed surface onto P_t (a drawer, a sliding lid):
  // translation-only ICP both ways (vacated onto arrived, and arrived back onto vacated, negated: a drawer pushed
  // in leaves much and shows little) from the centroid shift and from steps of ±0.15, ±0.3, ±0.5 along each grid
  // axis, refined on the region and scored by surface_explained_fraction (the identity scores 0). nullopt when
  // fewer than `min_moved_points` changed on both sides, fewer than 4 on one (a drawer pulled out vacates only a
  // few voxels: its sides fill those of its old front), or no candidate moves any point onto P_t.
  std::optional<Translation> translation_of_change(const ChangeRegion& change) const;

  // Too few points on one side of the change for update()'s registration (fewer than `min_moved_points` vacated
  // or arrived), with enough on the other: what a drawer pulled out from under a table top, or pushed back, shows.
  bool one_sided(const ChangeRegion& change) const;

  // The larger of: the share of change.vacated that `motion` displaces by more than a voxel onto change.region_cur,
  // and the share of change.arrived that its inverse displaces so onto change.region_prev. Only the changed surface
  // counts, not the static points around it (a drawer front rotated onto the drawer's floor also lands the table's
  // front around it on surface; a slide does not), and the side that stays in view counts (pulled out: the old
  // front; pushed in: the new front).
  double surface_explained_fraction(const ChangeRegion& change, const RigidMotion& motion) const;

 private:
  models::VoxelGrid grid_;
  HeuristicConfig config_;
};

}  // namespace sfa::infer
