// Geometry of the joint net's targets and of reading joint parameters back from its per-voxel output
// (train/README.md "Joint targets"):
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

namespace sfa::train {

using Vec3 = std::array<double, 3>;

Vec3 canonical_axis(const Vec3& axis);  // unit, canonical sign; throws on a zero vector
double distance_to_line(const Vec3& point, const Vec3& pivot, const Vec3& axis);  // axis unit
// Distance between two lines (pivot, unit axis); parallel lines: the distance of p2 to line 1.
double line_distance(const Vec3& p1, const Vec3& a1, const Vec3& p2, const Vec3& a2);
// Angle between two axes in degrees, the minimum over ±b.
double axis_angle_deg(const Vec3& a, const Vec3& b);
// The axis line's point nearest the origin from voxel centres and their distances to it; nullopt with fewer
// than 2 voxels.
std::optional<Vec3> pivot_from_distances(const std::vector<Vec3>& centres, const std::vector<double>& distances,
                                         const Vec3& axis);

}  // namespace sfa::train
