#include "infer/heuristic_perception.h"

#include <pcl/console/print.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "infer/articulated_model.h"

namespace sfa::infer {

namespace {

constexpr size_t kCoarsePoints = 400;  // points per side in the multi-start ICP
constexpr double kRegionVoxels = 3.0;  // the refinement region: this far around the changed points
constexpr int kRefinedCandidates = 6;  // best coarse candidates refined on the region
constexpr double kScoreSlack = 0.03;   // candidates this close to the best region score count as equally good
constexpr int kMinSmallSidePoints = 4;  // translation_of_change: the fewest points on the smaller side of the change

using XyzCloud = pcl::PointCloud<pcl::PointXYZ>;
using NormalCloud = pcl::PointCloud<pcl::PointNormal>;

XyzCloud::Ptr xyz_cloud(const std::vector<OrientedPoint>& points) {
  XyzCloud::Ptr cloud(new XyzCloud);
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.position.x(), p.position.y(), p.position.z()));
  return cloud;
}

NormalCloud::Ptr normal_cloud(const std::vector<OrientedPoint>& points) {
  NormalCloud::Ptr cloud(new NormalCloud);
  cloud->reserve(points.size());
  for (const auto& p : points) {
    pcl::PointNormal q;
    q.x = p.position.x(), q.y = p.position.y(), q.z = p.position.z();
    q.normal_x = p.normal.x(), q.normal_y = p.normal.y(), q.normal_z = p.normal.z();
    cloud->push_back(q);
  }
  return cloud;
}

Eigen::Vector3d centroid(const std::vector<OrientedPoint>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p.position.cast<double>();
  return c / static_cast<double>(std::max<size_t>(points.size(), 1));
}

Eigen::Vector3f apply(const RigidMotion& m, const Eigen::Vector3f& p) {
  return (m.rotation * p.cast<double>() + m.translation).cast<float>();
}

double rotation_angle(const RigidMotion& m) { return Eigen::AngleAxisd(m.rotation).angle(); }

// Every k-th point so that at most `max_points` remain (deterministic).
std::vector<OrientedPoint> subsample(const std::vector<OrientedPoint>& points, size_t max_points) {
  if (points.size() <= max_points) return points;
  std::vector<OrientedPoint> out;
  const double step = static_cast<double>(points.size()) / static_cast<double>(max_points);
  for (size_t i = 0; i < max_points; ++i) out.push_back(points[static_cast<size_t>(i * step)]);
  return out;
}

// The points of `points` within `radius` of some point of `seeds`.
std::vector<OrientedPoint> within(const std::vector<OrientedPoint>& points, const std::vector<OrientedPoint>& seeds,
                                  double radius) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(xyz_cloud(seeds));
  std::vector<OrientedPoint> out;
  std::vector<int> index(1);
  std::vector<float> sq(1);
  for (const auto& p : points) {
    const pcl::PointXYZ q(p.position.x(), p.position.y(), p.position.z());
    if (tree.nearestKSearch(q, 1, index, sq) > 0 && sq[0] <= radius * radius) out.push_back(p);
  }
  return out;
}

// Voxel geometry of the grid (SPEC §2): index (i, j, k) <-> centre min + (idx + 0.5) size, linear (i v + j) v + k.
struct Grid {
  Eigen::Vector3d min;
  double size;
  int64_t v;
  explicit Grid(const models::VoxelGrid& g)
      : min(g.min[0], g.min[1], g.min[2]), size(g.voxel_size()), v(g.resolution) {}
  int64_t voxels() const { return v * v * v; }
  int64_t index_of(const Eigen::Vector3f& p) const {  // -1 outside
    int64_t idx[3];
    for (int a = 0; a < 3; ++a) {
      const double t = std::floor((p[a] - min[a]) / size);
      if (!(t >= 0 && t < static_cast<double>(v))) return -1;
      idx[a] = static_cast<int64_t>(t);
    }
    return (idx[0] * v + idx[1]) * v + idx[2];
  }
  Eigen::Vector3f centre(int64_t linear) const {
    const int64_t i = linear / (v * v), j = (linear / v) % v, k = linear % v;
    return (min + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * size).cast<float>();
  }
};

std::vector<OrientedPoint> points_of(const Tensor& points) {
  if (points.dim() != 2 || points.size(1) < 6)
    throw std::invalid_argument("heuristic perception: points " + points.str() + " are not [n, 9]");
  const float* p = points.data<float>();
  const int64_t n = points.size(0), c = points.size(1);
  std::vector<OrientedPoint> out(n);
  for (int64_t i = 0; i < n; ++i) {
    out[i].position = Eigen::Vector3f(p[i * c], p[i * c + 1], p[i * c + 2]);
    out[i].normal = Eigen::Vector3f(p[i * c + 3], p[i * c + 4], p[i * c + 5]);
  }
  return out;
}

std::vector<char> occupancy_of(const Tensor& voxels, const Grid& grid) {
  if (voxels.dim() != 4 || voxels.size(1) != grid.v || voxels.size(2) != grid.v || voxels.size(3) != grid.v)
    throw std::invalid_argument("heuristic perception: voxels " + voxels.str() + " do not match the grid (v = " +
                                std::to_string(grid.v) + ")");
  const float* occ = voxels.data<float>();  // channel 0
  std::vector<char> out(grid.voxels());
  for (int64_t i = 0; i < grid.voxels(); ++i) out[i] = occ[i] > 0.5f;
  return out;
}

// argmax over the channels of H [d, v^3].
std::vector<int> labels_of(const Tensor& history, const Grid& grid) {
  if (history.dim() != 4 || history.size(0) != models::kHistoryChannels || history.size(1) != grid.v)
    throw std::invalid_argument("heuristic perception: history " + history.str() + " is not [7, v, v, v]");
  const float* h = history.data<float>();
  const int64_t n = grid.voxels();
  std::vector<int> out(n, 0);
  for (int64_t i = 0; i < n; ++i) {
    float best = h[i];
    for (int c = 1; c < models::kHistoryChannels; ++c)
      if (h[c * n + i] > best) best = h[c * n + i], out[i] = c;
  }
  return out;
}

Tensor one_hot(const std::vector<int>& labels, const Grid& grid) {
  Tensor h = Tensor::zeros({models::kHistoryChannels, grid.v, grid.v, grid.v});
  float* p = h.data<float>();
  const int64_t n = grid.voxels();
  for (int64_t i = 0; i < n; ++i) p[labels[i] * n + i] = 1.0f;
  return h;
}

// The largest 26-connected component of `mask` (ties: the one found first, lowest index).
std::vector<int64_t> largest_component(const std::vector<char>& mask, const Grid& grid) {
  std::vector<char> seen(mask.size(), 0);
  std::vector<int64_t> best, current, stack;
  const int64_t v = grid.v;
  for (int64_t seed = 0; seed < static_cast<int64_t>(mask.size()); ++seed) {
    if (!mask[seed] || seen[seed]) continue;
    current.clear();
    stack.assign(1, seed);
    seen[seed] = 1;
    while (!stack.empty()) {
      const int64_t at = stack.back();
      stack.pop_back();
      current.push_back(at);
      const int64_t i = at / (v * v), j = (at / v) % v, k = at % v;
      for (int64_t di = -1; di <= 1; ++di)
        for (int64_t dj = -1; dj <= 1; ++dj)
          for (int64_t dk = -1; dk <= 1; ++dk) {
            const int64_t a = i + di, b = j + dj, c = k + dk;
            if (a < 0 || b < 0 || c < 0 || a >= v || b >= v || c >= v) continue;
            const int64_t n = (a * v + b) * v + c;
            if (mask[n] && !seen[n]) seen[n] = 1, stack.push_back(n);
          }
    }
    if (current.size() > best.size()) best = current;
  }
  return best;
}

// Starts for the coarse ICP: the centroid shift, and ±30°, ±60°, ±90° about the grid axes and the source's
// principal axes through the source centroid, then onto the target centroid.
std::vector<RigidMotion> coarse_starts(const std::vector<OrientedPoint>& source,
                                       const std::vector<OrientedPoint>& target) {
  const Eigen::Vector3d cs = centroid(source), ct = centroid(target);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : source) cov += (p.position.cast<double>() - cs) * (p.position.cast<double>() - cs).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  for (int k = 0; k < 3; ++k) axes.push_back(pca.eigenvectors().col(k).normalized());
  std::vector<RigidMotion> starts(1);
  starts[0].translation = ct - cs;
  for (const auto& axis : axes)
    for (double deg : {-90.0, -60.0, -30.0, 30.0, 60.0, 90.0}) {
      RigidMotion m;
      m.rotation = Eigen::AngleAxisd(deg * M_PI / 180.0, axis).toRotationMatrix();
      m.translation = ct - m.rotation * cs;
      starts.push_back(m);
    }
  return starts;
}

// One PCL ICP run from `guess`: point-to-point (IterativeClosestPoint) or point-to-plane (...WithNormals).
template <class Icp, class CloudPtr>
Eigen::Matrix4d align_icp(const CloudPtr& source, const CloudPtr& target, const Eigen::Matrix4f& guess,
                          double max_distance, int iterations) {
  Icp icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(max_distance);
  icp.setMaximumIterations(iterations);
  icp.setTransformationEpsilon(1e-10);
  typename Icp::PointCloudSource aligned;
  icp.align(aligned, guess);
  return icp.getFinalTransformation().template cast<double>();
}

// The points of P_{t-1} in voxels vacated at t and of P_t in voxels newly occupied at t (step 2).
struct Change {
  std::vector<OrientedPoint> vacated, arrived;
};
Change change_points(const std::vector<OrientedPoint>& p_prev, const std::vector<OrientedPoint>& p_cur,
                     const std::vector<char>& occ_prev, const std::vector<char>& occ_cur, const Grid& grid) {
  Change c;
  for (const auto& p : p_prev) {
    const int64_t i = grid.index_of(p.position);
    if (i >= 0 && occ_prev[i] && !occ_cur[i]) c.vacated.push_back(p);
  }
  for (const auto& p : p_cur) {
    const int64_t i = grid.index_of(p.position);
    if (i >= 0 && occ_cur[i] && !occ_prev[i]) c.arrived.push_back(p);
  }
  return c;
}

// Point-to-point ICP over translations alone: from `start`, each source point is paired with its nearest target
// point within `max_distance` and the translation moves by the mean offset of the pairs.
Eigen::Vector3d icp_translation(const std::vector<OrientedPoint>& source, const pcl::KdTreeFLANN<pcl::PointXYZ>& target,
                                const std::vector<OrientedPoint>& target_points, const Eigen::Vector3d& start,
                                double max_distance, int iterations) {
  std::vector<int> index(1);
  std::vector<float> sq(1);
  Eigen::Vector3d t = start;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    int pairs = 0;
    for (const auto& p : source) {
      const Eigen::Vector3f q = p.position + t.cast<float>();
      if (target.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, sq) > 0 &&
          sq[0] <= max_distance * max_distance) {
        offset += (target_points[index[0]].position - q).cast<double>();
        ++pairs;
      }
    }
    if (pairs == 0) break;
    t += offset / pairs;
    if (offset.norm() < 1e-6 * pairs) break;
  }
  return t;
}

// The points of `source` that `motion` displaces by more than `voxel` onto `target` (within `voxel` of one of its
// points): the moved surface. The identity, which fits every static point, keeps none.
std::vector<OrientedPoint> displaced_onto(const std::vector<OrientedPoint>& source,
                                          const pcl::KdTreeFLANN<pcl::PointXYZ>& target, const RigidMotion& motion,
                                          double voxel) {
  std::vector<int> index(1);
  std::vector<float> sq(1);
  std::vector<OrientedPoint> moved;
  for (const auto& p : source) {
    const Eigen::Vector3f q = apply(motion, p.position);
    if ((q - p.position).norm() <= voxel) continue;
    if (target.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, sq) > 0 && sq[0] <= voxel * voxel)
      moved.push_back(p);
  }
  return moved;
}

// Their share of `source` (0 for an empty one).
double displaced_fraction(const std::vector<OrientedPoint>& source, const pcl::KdTreeFLANN<pcl::PointXYZ>& target,
                          const RigidMotion& motion, double voxel) {
  if (source.empty()) return 0;
  return static_cast<double>(displaced_onto(source, target, motion, voxel).size()) /
         static_cast<double>(source.size());
}

}  // namespace

RigidMotion icp_rigid_motion(const std::vector<OrientedPoint>& source, const std::vector<OrientedPoint>& target,
                             const RigidMotion& guess, double max_distance, int iterations, bool use_normals) {
  if (source.empty() || target.empty()) throw std::invalid_argument("icp_rigid_motion: empty point set");
  Eigen::Matrix4f g = Eigen::Matrix4f::Identity();
  g.block<3, 3>(0, 0) = guess.rotation.cast<float>();
  g.block<3, 1>(0, 3) = guess.translation.cast<float>();
  const Eigen::Matrix4d m =
      use_normals ? align_icp<pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal>>(
                        normal_cloud(source), normal_cloud(target), g, max_distance, iterations)
                  : align_icp<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>(
                        xyz_cloud(source), xyz_cloud(target), g, max_distance, iterations);
  RigidMotion out;
  // Re-orthonormalise the float rotation so the screw decomposition sees a proper rotation.
  out.rotation = Eigen::Quaterniond(Eigen::Matrix3d(m.block<3, 3>(0, 0))).normalized().toRotationMatrix();
  out.translation = m.block<3, 1>(0, 3);
  return out;
}

double inlier_fraction(const std::vector<OrientedPoint>& source, const std::vector<OrientedPoint>& target,
                       const RigidMotion& motion, double distance) {
  if (source.empty() || target.empty()) return 0;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(xyz_cloud(target));
  std::vector<int> index(1);
  std::vector<float> sq(1);
  int inliers = 0;
  for (const auto& p : source) {
    const Eigen::Vector3f q = apply(motion, p.position);
    if (tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, sq) > 0 && sq[0] <= distance * distance)
      ++inliers;
  }
  return static_cast<double>(inliers) / static_cast<double>(source.size());
}

StepJoint joint_from_rigid_motion(const RigidMotion& motion, const Eigen::Vector3d& centre,
                                  double revolute_min_angle_deg) {
  StepJoint j;
  const Eigen::AngleAxisd aa(motion.rotation);
  const double theta = aa.angle();  // [0, π], about aa.axis()
  if (theta * 180.0 / M_PI > revolute_min_angle_deg) {
    const Eigen::Vector3d w = aa.axis().normalized();
    const Eigen::Vector3d t = motion.translation;
    const Eigen::Vector3d t_perp = t - t.dot(w) * w;
    // Axis point nearest the origin: (I − R) p = t_perp with p ⊥ w  ⇒  p = (t_perp + cot(θ/2) w × t_perp) / 2.
    const Eigen::Vector3d p = 0.5 * (t_perp + w.cross(t_perp) / std::tan(0.5 * theta));
    j.type = kRevolute;
    j.prismatic_probability = 0;
    j.axis = w;
    j.pivot = p + (centre - p).dot(w) * w;
    j.amount = theta;
  } else {
    const double d = motion.translation.norm();
    j.type = kPrismatic;
    j.prismatic_probability = 1;
    j.axis = d > 1e-12 ? Eigen::Vector3d(motion.translation / d) : Eigen::Vector3d::UnitZ();
    j.pivot = centre;
    j.amount = d;
  }
  return j;
}

HeuristicPerception::HeuristicPerception(const models::VoxelGrid& grid, HeuristicConfig config)
    : grid_(grid), config_(config) {
  // PCL's ICP reports "Not enough correspondences found" on stderr (at error level) for a candidate start that
  // does not overlap, the expected outcome of some starts here; every registration's result is judged by its
  // inlier fraction below, so PCL's console messages are off.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
}

PerceptionStep HeuristicPerception::update(const Tensor& history_prev, const Frame& prev, const Frame& cur) {
  const Grid grid(grid_);
  const double voxel = grid.size;
  const std::vector<char> occ_prev = occupancy_of(prev.voxels, grid), occ_cur = occupancy_of(cur.voxels, grid);
  std::vector<int> labels = labels_of(history_prev, grid);
  const std::vector<OrientedPoint> p_prev = points_of(prev.points), p_cur = points_of(cur.points);
  bool have_normals = true;
  for (const auto& p : p_cur) have_normals = have_normals && p.normal.squaredNorm() > 0.25f;

  PerceptionStep out;
  auto finish = [&]() {
    for (int64_t i = 0; i < grid.voxels(); ++i)
      if (occ_cur[i] && labels[i] == 0) labels[i] = 1;
    out.history = one_hot(labels, grid);
    return out;
  };

  // 2. The points in the voxels whose occupancy changed; coarse candidates from many starts.
  const auto [vacated, arrived] = change_points(p_prev, p_cur, occ_prev, occ_cur, grid);
  if (static_cast<int>(vacated.size()) < config_.min_moved_points ||
      static_cast<int>(arrived.size()) < config_.min_moved_points)
    return finish();
  const std::vector<OrientedPoint> coarse_src = subsample(vacated, kCoarsePoints);
  const std::vector<OrientedPoint> coarse_dst = subsample(arrived, kCoarsePoints);
  std::vector<std::pair<double, RigidMotion>> coarse;
  for (const RigidMotion& start : coarse_starts(coarse_src, coarse_dst)) {
    const RigidMotion m = icp_rigid_motion(coarse_src, coarse_dst, start, 8.0 * voxel, config_.icp_iterations, false);
    coarse.emplace_back(inlier_fraction(coarse_src, coarse_dst, m, voxel), m);
  }
  std::stable_sort(coarse.begin(), coarse.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  coarse.resize(std::min<size_t>(coarse.size(), kRefinedCandidates));

  // 3. Refine on the region around the change; the smallest rotation among the equally good.
  const std::vector<OrientedPoint> region_prev = within(p_prev, vacated, kRegionVoxels * voxel);
  const std::vector<OrientedPoint> region_cur = within(p_cur, arrived, kRegionVoxels * voxel);
  std::vector<std::pair<double, RigidMotion>> refined;
  double best_score = 0;
  for (const auto& [score, m] : coarse) {
    const RigidMotion r = icp_rigid_motion(region_prev, region_cur, m, 2.0 * voxel, config_.icp_iterations, have_normals);
    refined.emplace_back(inlier_fraction(region_prev, region_cur, r, voxel), r);
    best_score = std::max(best_score, refined.back().first);
  }
  // The coarse rotations compete as they are: the refinement over the region (the part and the static surface
  // around it) can spin a round lid about its own normal (a Kettle lid turned 22.9°: coarse 22.9°, refined 59.6°).
  // Not the near-translations: for a drawer the refinement is what finds the slide along itself.
  for (size_t i = 0, k = refined.size(); i < k; ++i) {
    if (rotation_angle(coarse[i].second) * 180.0 / M_PI <= config_.revolute_min_angle_deg) continue;
    refined.emplace_back(inlier_fraction(region_prev, region_cur, coarse[i].second, voxel), coarse[i].second);
    best_score = std::max(best_score, refined.back().first);
  }
  RigidMotion motion;
  double smallest = 1e9;
  for (const auto& [score, m] : refined)
    if (score >= best_score - kScoreSlack && rotation_angle(m) < smallest) smallest = rotation_angle(m), motion = m;

  // The moved points: displaced by more than a voxel onto P_t; the final motion from them alone.
  pcl::KdTreeFLANN<pcl::PointXYZ> region_tree;
  region_tree.setInputCloud(xyz_cloud(region_cur));
  auto moved_points = [&](const RigidMotion& m) { return displaced_onto(region_prev, region_tree, m, voxel); };
  std::vector<OrientedPoint> moved_prev = moved_points(motion);
  if (static_cast<int>(moved_prev.size()) < config_.min_moved_points) return finish();
  motion = icp_rigid_motion(moved_prev, region_cur, motion, 1.5 * voxel, config_.icp_iterations, have_normals);
  moved_prev = moved_points(motion);
  if (static_cast<int>(moved_prev.size()) < config_.min_moved_points) return finish();
  double mean_displacement = 0;
  for (const auto& p : moved_prev) mean_displacement += (apply(motion, p.position) - p.position).norm();
  mean_displacement /= static_cast<double>(moved_prev.size());
  if (mean_displacement < config_.min_motion) return finish();

  // 5. The part at t = the voxels of the moved points carried to t, largest connected cluster.
  std::vector<char> part_mask(grid.voxels(), 0);
  for (const auto& p : moved_prev) {
    const int64_t i = grid.index_of(apply(motion, p.position));
    if (i >= 0) part_mask[i] = 1;
  }
  const std::vector<int64_t> part = largest_component(part_mask, grid);
  if (part.empty()) return finish();

  // Which known part moved: the majority label >= 2 of the moved points at t-1, else a new label.
  std::map<int, int> votes;
  for (const auto& p : moved_prev) {
    const int64_t i = grid.index_of(p.position);
    if (i >= 0) ++votes[labels[i]];
  }
  int label = -1, best = 0;
  for (const auto& [l, n] : votes)
    if (l >= 2 && n > best) best = n, label = l;
  if (label < 0 || 2 * best < static_cast<int>(moved_prev.size())) {
    int max_label = 1;
    for (int l : labels) max_label = std::max(max_label, l);
    label = max_label + 1 < models::kHistoryChannels ? max_label + 1 : -1;  // no free channel: stays base
  }
  out.moved = true;
  if (label < 0) return finish();

  // Carry the part's old voxels (its history, seen or not) along the motion, then mark where it is seen now.
  std::vector<int64_t> old_voxels;
  for (int64_t i = 0; i < grid.voxels(); ++i)
    if (labels[i] == label) old_voxels.push_back(i);
  for (const auto& p : moved_prev) {
    const int64_t i = grid.index_of(p.position);
    if (i >= 0 && labels[i] != label) old_voxels.push_back(i);
  }
  for (int64_t i : old_voxels) labels[i] = occ_cur[i] ? 1 : 0;
  for (int64_t i : old_voxels) {
    const int64_t moved_to = grid.index_of(apply(motion, grid.centre(i)));
    if (moved_to >= 0) labels[moved_to] = label;
  }
  for (int64_t i : part) labels[i] = label;

  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int64_t i : part) centre += grid.centre(i).cast<double>();
  centre /= static_cast<double>(part.size());
  out.part_label = label;
  out.has_joint = true;
  out.joint = joint_from_rigid_motion(motion, centre, config_.revolute_min_angle_deg);
  return finish();
}

ChangeRegion HeuristicPerception::change_region(const Frame& prev, const Frame& cur) const {
  const Grid grid(grid_);
  const std::vector<OrientedPoint> p_prev = points_of(prev.points), p_cur = points_of(cur.points);
  auto [vacated, arrived] =
      change_points(p_prev, p_cur, occupancy_of(prev.voxels, grid), occupancy_of(cur.voxels, grid), grid);
  ChangeRegion c;
  if (!vacated.empty() && !arrived.empty()) {  // a kd-tree needs points
    c.region_prev = within(p_prev, vacated, kRegionVoxels * grid.size);
    c.region_cur = within(p_cur, arrived, kRegionVoxels * grid.size);
  }
  c.vacated = std::move(vacated);
  c.arrived = std::move(arrived);
  return c;
}

std::optional<Translation> HeuristicPerception::translation_of_change(const ChangeRegion& change) const {
  const double voxel = Grid(grid_).size;
  const auto& [vacated, arrived, region_prev, region_cur] = change;
  // Enough change on one side; the other may be small (a drawer pulled out vacates little of what it covered: its
  // sides still fill the voxels of its old front), each way below refines on the region around the change.
  if (static_cast<int>(std::max(vacated.size(), arrived.size())) < config_.min_moved_points ||
      static_cast<int>(std::min(vacated.size(), arrived.size())) < kMinSmallSidePoints)
    return std::nullopt;
  // Both ways: the vacated surface onto the arrived one (a drawer pulled out: its old front lands on the new one,
  // beside the sides it uncovers) and the arrived surface back onto the vacated one (a drawer pushed in: most of
  // what left goes out of sight, what arrived is all of the front). Each from the centroid shift and from steps
  // along the grid axes (a drawer's vacated front and its arrived sides have different centroids), refined on the
  // region around the change (where the part also slid along itself), scored by surface_explained_fraction.
  double best_score = 0;
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  for (const double sign : {1.0, -1.0}) {
    const std::vector<OrientedPoint>& from = sign > 0 ? vacated : arrived;
    const std::vector<OrientedPoint>& to = sign > 0 ? arrived : vacated;
    const std::vector<OrientedPoint> coarse_src = subsample(from, kCoarsePoints);
    const std::vector<OrientedPoint> coarse_dst = subsample(to, kCoarsePoints);
    pcl::KdTreeFLANN<pcl::PointXYZ> coarse_tree, region_tree;
    coarse_tree.setInputCloud(xyz_cloud(coarse_dst));
    const std::vector<OrientedPoint>& region_from = sign > 0 ? region_prev : region_cur;
    const std::vector<OrientedPoint>& region_to = sign > 0 ? region_cur : region_prev;
    region_tree.setInputCloud(xyz_cloud(region_to));
    std::vector<Eigen::Vector3d> starts = {centroid(coarse_dst) - centroid(coarse_src)};
    for (int axis = 0; axis < 3; ++axis)
      for (double d : {-0.5, -0.3, -0.15, 0.15, 0.3, 0.5}) starts.push_back(d * Eigen::Vector3d::Unit(axis));
    for (const Eigen::Vector3d& start : starts) {
      const Eigen::Vector3d coarse = icp_translation(coarse_src, coarse_tree, coarse_dst, start, 8.0 * voxel,
                                                     config_.icp_iterations);
      const Eigen::Vector3d t =
          sign * icp_translation(region_from, region_tree, region_to, coarse, 2.0 * voxel, config_.icp_iterations);
      const double score = surface_explained_fraction(change, RigidMotion{Eigen::Matrix3d::Identity(), t});
      if (score > best_score) best_score = score, best = t;
    }
  }
  if (best_score == 0 || best.norm() < config_.min_motion) return std::nullopt;
  return Translation{best, best_score};
}

bool HeuristicPerception::one_sided(const ChangeRegion& change) const {
  const size_t few = std::min(change.vacated.size(), change.arrived.size());
  const size_t many = std::max(change.vacated.size(), change.arrived.size());
  return static_cast<int>(few) < config_.min_moved_points && static_cast<int>(many) >= config_.min_moved_points;
}

double HeuristicPerception::surface_explained_fraction(const ChangeRegion& change, const RigidMotion& motion) const {
  if (change.vacated.empty() || change.arrived.empty()) return 0;
  const double voxel = Grid(grid_).size;
  pcl::KdTreeFLANN<pcl::PointXYZ> cur, prev;
  cur.setInputCloud(xyz_cloud(change.region_cur));
  prev.setInputCloud(xyz_cloud(change.region_prev));
  RigidMotion inverse;
  inverse.rotation = motion.rotation.transpose();
  inverse.translation = -(inverse.rotation * motion.translation);
  return std::max(displaced_fraction(change.vacated, cur, motion, voxel),
                  displaced_fraction(change.arrived, prev, inverse, voxel));
}

}  // namespace sfa::infer
