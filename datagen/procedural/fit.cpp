#include "datagen/procedural/fit.h"

#include <cmath>
#include <stdexcept>

namespace sfa::datagen::procedural {

Eigen::Isometry3d link_motion(const BlueprintLink& link, double q) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (link.joint == JointType::Prismatic) {
    m.translate(q * link.axis);
  } else if (link.joint == JointType::Revolute) {
    m.translate(link.pivot);
    m.rotate(Eigen::AngleAxisd(q, link.axis));
    m.translate(-link.pivot);
  }
  return m;
}

Bounds link_bounds(const BlueprintLink& link, double q) {
  const Eigen::Isometry3d m = link_motion(link, q);
  Bounds b;
  for (const Piece& p : link.pieces)
    for (const Vec3& v : p.vertices) b.add(m * v);
  return b;
}

Bounds rest_bounds(const Blueprint& bp) {
  Bounds b;
  for (const BlueprintLink& l : bp.links)
    for (const Piece& p : l.pieces)
      for (const Vec3& v : p.vertices) b.add(v);
  return b;
}

void normalise_into_cube(Blueprint& bp) {
  const Bounds b = rest_bounds(bp);
  const Vec3 center = (b.lo + b.hi) / 2;
  const double half = (b.hi - b.lo).maxCoeff() / 2;
  if (!(half > 0)) throw std::logic_error("procedural " + bp.category + ": empty geometry");
  const double s = 1.0 / half;
  for (BlueprintLink& l : bp.links) {
    for (Piece& p : l.pieces)
      for (Vec3& v : p.vertices) v = (v - center) * s;
    l.pivot = (l.pivot - center) * s;
    if (l.joint == JointType::Prismatic) { l.lower *= s; l.upper *= s; }
  }
}

namespace {

// Largest |q| in direction `dir` (+1 / -1) up to `limit` for which the link stays inside the box.
double fit_side(const BlueprintLink& link, double limit, double dir, double reach) {
  if (limit <= 0) return 0;
  const double step = link.joint == JointType::Revolute ? std::min(0.02, limit / 8) : limit / 200;
  const int n = (int)std::ceil(limit / step);
  double safe = 0;
  for (int i = 1; i <= n; ++i) {
    const double q = std::min(limit, i * step);
    if (link_bounds(link, dir * q).max_abs() > reach) return safe;
    safe = q;
  }
  return safe;
}

}  // namespace

void fit_limits_into_box(Blueprint& bp, double reach) {
  for (size_t i = 1; i < bp.links.size(); ++i) {
    BlueprintLink& l = bp.links[i];
    if (l.joint == JointType::Fixed) continue;
    if (!(l.lower <= 0 && l.upper >= 0)) throw std::logic_error("procedural: joint range must contain 0");
    l.upper = fit_side(l, l.upper, +1, reach);
    l.lower = -fit_side(l, -l.lower, -1, reach);
    const double min_range = l.joint == JointType::Revolute ? kMinRevoluteRange : kMinPrismaticRange;
    if (l.upper - l.lower < min_range)
      throw std::runtime_error("procedural " + bp.category + " seed " + std::to_string(bp.seed) + ": part " +
                               std::to_string(i) + " (" + l.semantic + ") can move only " +
                               std::to_string(l.upper - l.lower) + " inside the grid box");
  }
}

}  // namespace sfa::datagen::procedural
