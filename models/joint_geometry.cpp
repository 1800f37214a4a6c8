#include "models/joint_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sfa::models {

namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

}  // namespace

Vec3 canonical_axis(const Vec3& axis) {
  const double n = norm(axis);
  if (!(n > 1e-12)) throw std::invalid_argument("canonical_axis: zero or non-finite axis");
  Vec3 a = scale(axis, 1.0 / n);
  const double gn = std::sqrt(1.0 + 4.0 + 64.0);
  if (dot(a, {1 / gn, 2 / gn, 8 / gn}) < 0) a = scale(a, -1.0);
  return a;
}

double distance_to_line(const Vec3& point, const Vec3& pivot, const Vec3& axis) {
  const Vec3 r = sub(point, pivot);
  return norm(sub(r, scale(axis, dot(r, axis))));
}

double line_distance(const Vec3& p1, const Vec3& a1_in, const Vec3& p2, const Vec3& a2_in) {
  // Unit directions first: the parallel test and the fallback (distance of p2 to line 1) assume them.
  const Vec3 a1 = scale(a1_in, 1.0 / std::max(norm(a1_in), 1e-12));
  const Vec3 a2 = scale(a2_in, 1.0 / std::max(norm(a2_in), 1e-12));
  const Vec3 n = cross(a1, a2);
  const double nn = norm(n);
  if (nn < 1e-6) return distance_to_line(p2, p1, a1);
  return std::abs(dot(sub(p2, p1), n)) / nn;
}

double axis_angle_deg(const Vec3& a, const Vec3& b) {
  // atan2(|a x b|, |a.b|) instead of acos of the cosine: exact near 0° (acos loses half the digits there), in
  // [0°, 90°] by construction, never NaN from rounding. A zero or non-finite axis is the worst answer (90°).
  const double s = norm(cross(a, b)), c = std::abs(dot(a, b));
  if (!std::isfinite(s) || !std::isfinite(c) || !(norm(a) > 1e-12) || !(norm(b) > 1e-12)) return 90.0;
  return std::atan2(s, c) * 180.0 / M_PI;
}

std::optional<Vec3> pivot_from_distances(const std::vector<Vec3>& centres, const std::vector<double>& distances,
                                         const Vec3& axis_in) {
  const size_t m = centres.size();
  if (m < 2 || distances.size() != m) return std::nullopt;
  const Vec3 a = scale(axis_in, 1.0 / std::max(norm(axis_in), 1e-12));
  // An orthonormal basis (u, w) of the plane perpendicular to a.
  const Vec3 helper = std::abs(a[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = scale(cross(a, helper), 1.0 / norm(cross(a, helper)));
  const Vec3 w = cross(a, u);
  std::vector<double> qu(m), qw(m);
  double mu = 0, mw = 0, mq2 = 0, md2 = 0;
  for (size_t i = 0; i < m; ++i) {
    qu[i] = dot(centres[i], u);
    qw[i] = dot(centres[i], w);
    mu += qu[i];
    mw += qw[i];
    mq2 += qu[i] * qu[i] + qw[i] * qw[i];
    md2 += distances[i] * distances[i];
  }
  mu /= m, mw /= m, mq2 /= m, md2 /= m;
  // Unknown delta = p - q̄; row i: 2 (q_i - q̄)·delta = rhs_i - 2 (q_i - q̄)·q̄.
  double A00 = 0, A01 = 0, A11 = 0, b0 = 0, b1 = 0;
  for (size_t i = 0; i < m; ++i) {
    const double ru = 2 * (qu[i] - mu), rw = 2 * (qw[i] - mw);
    const double rhs = (qu[i] * qu[i] + qw[i] * qw[i] - mq2) - (distances[i] * distances[i] - md2) -
                       (ru * mu + rw * mw);
    A00 += ru * ru, A01 += ru * rw, A11 += rw * rw;
    b0 += ru * rhs, b1 += rw * rhs;
  }
  const double ridge = 1e-10 * (A00 + A11) + 1e-15;
  A00 += ridge, A11 += ridge;
  const double det = A00 * A11 - A01 * A01;
  const double du = (A11 * b0 - A01 * b1) / det, dw = (A00 * b1 - A01 * b0) / det;
  const double pu = mu + du, pw = mw + dw;
  return Vec3{u[0] * pu + w[0] * pw, u[1] * pu + w[1] * pw, u[2] * pu + w[2] * pw};
}

JointEstimate estimate_joint(const float* output, const float* mask, const VoxelGrid& grid) {
  JointEstimate e;
  const int64_t v = grid.resolution, vol = v * v * v;
  double prob = 0;
  Vec3 axis{0, 0, 0};
  std::vector<Vec3> centres;
  std::vector<double> distances;
  for (int64_t x = 0; x < vol; ++x) {
    if (mask[x] == 0) continue;
    prob += 1.0 / (1.0 + std::exp(-static_cast<double>(output[x])));
    Vec3 a{output[vol + x], output[2 * vol + x], output[3 * vol + x]};
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (n > 1e-12)
      for (int k = 0; k < 3; ++k) axis[k] += a[k] / n;
    const int64_t i = x / (v * v), j = (x / v) % v, k = x % v;
    centres.push_back(grid.centre_double(i, j, k));
    distances.push_back(output[4 * vol + x]);
  }
  e.voxels = static_cast<int64_t>(centres.size());
  if (centres.empty()) return e;
  const double an = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (!(an > 1e-12)) return e;
  e.valid = true;
  e.prismatic_probability = prob / static_cast<double>(centres.size());
  e.axis = {axis[0] / an, axis[1] / an, axis[2] / an};
  if (auto p = pivot_from_distances(centres, distances, e.axis)) e.pivot = *p;
  return e;
}

}  // namespace sfa::models
