// Geometry of the joint net's targets and of reading joint parameters back from its per-voxel output
// (train/README.md "Joint targets"; inference reads the joint back with the same code):
//  * axis target: the unit axis with a canonical sign (dot(axis, g) >= 0, g = (1, 2, 8)/|.|, so vertical axes
//    point up), because an axis's sign is meaningless (SPEC §2) and a per-voxel regression needs one answer;
//  * pivot distance target (revolute only): the perpendicular distance from the voxel centre c to the axis line
//    through pivot p with direction a, d(c) = |(c - p) - ((c - p)·a) a| (paper §III-C: "the distance between each
//    voxel and its corresponding joint axis position");
//  * reading a pivot back: with the axis a known, the line's foot point p in the plane through the origin
//    perpendicular to a solves |q_i - p|^2 = d_i^2 for the voxels' projections q_i onto that plane; subtracting
//    the mean equation makes it linear, 2 (q_i - q̄)·p = |q_i|^2 - mean|q|^2 - (d_i^2 - mean d^2), solved by least
//    squares in the plane (a tiny ridge towards q̄ settles the direction a flat part does not determine, which
//    puts the axis in the part's plane, where a door's hinge is).
#pragma once
#include <array>
#include <optional>
#include <vector>

#include "models/model_config.h"

namespace sfa::models {

using Vec3 = std::array<double, 3>;

Vec3 canonical_axis(const Vec3& axis);  // unit, canonical sign; throws on a zero vector
double distance_to_line(const Vec3& point, const Vec3& pivot, const Vec3& axis);  // axis unit
// Distance between two lines (pivot, axis; axes need not be unit); parallel lines (|a1 x a2| < 1e-6 after
// normalising): the distance of p2 to line 1.
double line_distance(const Vec3& p1, const Vec3& a1, const Vec3& p2, const Vec3& a2);
// Angle between two axes in degrees, the minimum over ±b, in [0, 90]: atan2(|a x b|, |a.b|), so rounding never
// gives NaN (the cosine form needs clipping); a zero or non-finite axis gives 90.
double axis_angle_deg(const Vec3& a, const Vec3& b);
// The axis line's point nearest the origin from voxel centres and their distances to it; nullopt with fewer
// than 2 voxels.
std::optional<Vec3> pivot_from_distances(const std::vector<Vec3>& centres, const std::vector<double>& distances,
                                         const Vec3& axis);

// The joint read back from the joint net's per-voxel output over one part's voxels (train/README.md "Joint
// targets"): type from the mean sigmoid of the type logit, axis = normalised mean of the per-voxel unit axes,
// pivot from the predicted distances (pivot_from_distances). The training metrics and inference use this one.
struct JointEstimate {
  bool valid = false;
  double prismatic_probability = 0;
  Vec3 axis{0, 0, 1}, pivot{0, 0, 0};
  int64_t voxels = 0;  // voxels of the part the estimate averaged over
};
// output: one sample's joint-net output [5, v^3] (channel-major), mask [v^3] (nonzero = the part's voxels).
JointEstimate estimate_joint(const float* output, const float* mask, const VoxelGrid& grid);

}  // namespace sfa::models
