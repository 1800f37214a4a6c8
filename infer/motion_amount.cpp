#include "infer/motion_amount.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "infer/articulated_model.h"

namespace sfa::infer {

std::vector<Eigen::Vector3f> points_in_voxels(const Tensor& points, const models::VoxelGrid& grid,
                                              const std::function<bool(int64_t voxel)>& keep) {
  std::vector<Eigen::Vector3f> out;
  const float* p = points.data<float>();
  const int64_t v = grid.resolution;
  const double size = grid.voxel_size();
  for (int64_t i = 0; i < points.size(0); ++i) {
    int64_t idx[3];
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      idx[a] = static_cast<int64_t>(std::floor((p[9 * i + a] - grid.min[a]) / size));
      inside = inside && idx[a] >= 0 && idx[a] < v;
    }
    if (inside && keep((idx[0] * v + idx[1]) * v + idx[2])) out.emplace_back(p[9 * i], p[9 * i + 1], p[9 * i + 2]);
  }
  return out;
}

namespace {

struct Scorer {
  const std::vector<Eigen::Vector3f>& points;
  const std::vector<uint8_t>& occupied;
  const models::VoxelGrid& grid;
  int type;
  Eigen::Vector3d axis, pivot;

  double operator()(double amount) const {
    if (points.empty()) return 0;
    const int64_t v = grid.resolution;
    const double size = grid.voxel_size();
    // Undo the motion: p_{t-1} = M(-amount) p_t.
    const Eigen::Matrix3d r = Eigen::AngleAxisd(-amount, axis).toRotationMatrix();
    int64_t hits = 0;
    for (const Eigen::Vector3f& pf : points) {
      const Eigen::Vector3d p = pf.cast<double>();
      const Eigen::Vector3d q = type == kPrismatic ? Eigen::Vector3d(p - amount * axis) : Eigen::Vector3d(pivot + r * (p - pivot));
      int64_t idx[3];
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        idx[a] = static_cast<int64_t>(std::floor((q[a] - grid.min[a]) / size));
        inside = inside && idx[a] >= 0 && idx[a] < v;
      }
      if (inside && occupied[(idx[0] * v + idx[1]) * v + idx[2]]) ++hits;
    }
    return static_cast<double>(hits) / static_cast<double>(points.size());
  }
};

// Best of lo, lo + step, ..., hi. Occupancy makes the score a step function: the best motions form a plateau one
// voxel wide, so the answer is the middle of the run of best samples nearest to zero motion.
MotionAmount grid_search(const Scorer& score, double lo, double hi, double step) {
  const int n = static_cast<int>(std::round((hi - lo) / step));
  std::vector<double> s(n + 1);
  double best = -1;
  for (int i = 0; i <= n; ++i) best = std::max(best, s[i] = score(lo + i * step));
  int pick = -1;
  for (int i = 0; i <= n; ++i)
    if (s[i] == best && (pick < 0 || std::abs(lo + i * step) < std::abs(lo + pick * step))) pick = i;
  int a = pick, b = pick;
  while (a > 0 && s[a - 1] == best) --a;
  while (b < n && s[b + 1] == best) ++b;
  return {lo + 0.5 * (a + b) * step, best};
}

}  // namespace

MotionAmount estimate_motion_amount(const std::vector<Eigen::Vector3f>& points, const std::vector<uint8_t>& occupied_prev,
                                    const models::VoxelGrid& grid, int type, const Eigen::Vector3d& axis,
                                    const Eigen::Vector3d& pivot) {
  const Scorer score{points, occupied_prev, grid, type, axis.normalized(), pivot};
  if (points.empty()) return {};
  if (type == kPrismatic) {
    const double step = grid.voxel_size();
    const MotionAmount coarse = grid_search(score, -grid.extent, grid.extent, step);
    return grid_search(score, coarse.amount - 2 * step, coarse.amount + 2 * step, step / 10);
  }
  const double deg = M_PI / 180;
  const MotionAmount coarse = grid_search(score, -M_PI, M_PI, deg);
  return grid_search(score, coarse.amount - 3 * deg, coarse.amount + 3 * deg, deg / 20);
}

}  // namespace sfa::infer
