// Normalisation and joint-limit fitting of a Blueprint (SPEC §2): the rest state is scaled and centred into the
// cube [-1,1]^3, then every joint range is shrunk (towards q = 0) until its link stays inside the grid box at every
// reachable state, and checked to stay large enough for the motion to be seen.
#pragma once
#include <Eigen/Geometry>

#include "datagen/procedural/blueprint.h"

namespace sfa::datagen::procedural {

struct Bounds {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  void add(const Vec3& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  double max_abs() const { return std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()); }
};

// Rigid motion of a link of the depth-1 tree when its joint is at q (object frame, rest at q = 0).
Eigen::Isometry3d link_motion(const BlueprintLink& link, double q);
Bounds link_bounds(const BlueprintLink& link, double q);
Bounds rest_bounds(const Blueprint& bp);

// Uniform scale + translation so the rest bounding box is centred at 0 with its largest half-extent 1.
// Prismatic limits scale with the geometry.
void normalise_into_cube(Blueprint& bp);

// Smallest joint ranges that still count as visible motion: a few times the "moved" thresholds of SPEC §3
// (0.1 rad, 0.05 units).
constexpr double kMinRevoluteRange = 0.35;
constexpr double kMinPrismaticRange = 0.12;

// Shrinks each [lower, upper] so the link's vertices stay within [-reach, reach]^3 at every sampled state (steps of
// at most 0.02 rad / 0.5 % of the range, so between samples a link moves less than the margin left to the grid).
// Throws std::runtime_error naming the category, seed and link when a range ends up below the minimum above.
void fit_limits_into_box(Blueprint& bp, double reach);

}  // namespace sfa::datagen::procedural
