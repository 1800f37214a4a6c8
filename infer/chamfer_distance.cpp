#include "infer/chamfer_distance.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <random>
#include <stdexcept>

namespace sfa::infer {

namespace {

// A double in [0, 1) from the top 53 bits: the same on every standard library (std::uniform_real_distribution
// is implementation-defined).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Mean over `from` of the squared distance to the nearest point of `to`.
double mean_nearest_squared(const std::vector<Eigen::Vector3f>& from, const std::vector<Eigen::Vector3f>& to) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(to.size());
  for (const auto& p : to) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> index(1);
  std::vector<float> sq(1);
  double sum = 0;
  for (const auto& p : from) {
    tree.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, index, sq);
    // FLANN's float distance; recomputed in double so the sum does not depend on its rounding.
    sum += (p - to[index[0]]).cast<double>().squaredNorm();
  }
  return sum / static_cast<double>(from.size());
}

}  // namespace

std::vector<Eigen::Vector3f> sample_surface(const TriangleMesh& mesh, int count, uint64_t seed) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices.at(t[0]).cast<double>(), b = mesh.vertices.at(t[1]).cast<double>(),
                          c = mesh.vertices.at(t[2]).cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  std::vector<Eigen::Vector3f> out;
  if (!(total > 0) || count <= 0) return out;
  std::mt19937_64 rng(seed);
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double pick = unit(rng) * total;
    const size_t k = std::min(cumulative.size() - 1,
                              static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), pick) -
                                                  cumulative.begin()));
    const Eigen::Vector3i& t = mesh.triangles[k];
    // Uniform in the triangle: barycentrics (1 − √r1, √r1 (1 − r2), √r1 r2).
    const double s = std::sqrt(unit(rng)), r2 = unit(rng);
    const Eigen::Vector3d p = (1 - s) * mesh.vertices[t[0]].cast<double>() +
                              s * (1 - r2) * mesh.vertices[t[1]].cast<double>() +
                              s * r2 * mesh.vertices[t[2]].cast<double>();
    out.push_back(p.cast<float>());
  }
  return out;
}

double chamfer_distance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  if (a.empty() || b.empty()) throw std::invalid_argument("chamfer_distance: empty point set");
  return 1000.0 * (mean_nearest_squared(a, b) + mean_nearest_squared(b, a));
}

double mesh_chamfer_distance(const TriangleMesh& a, const TriangleMesh& b, int samples, uint64_t seed) {
  const std::vector<Eigen::Vector3f> pa = sample_surface(a, samples, seed), pb = sample_surface(b, samples, seed + 1);
  if (pa.empty() || pb.empty()) throw std::invalid_argument("mesh_chamfer_distance: a mesh has no surface area");
  return chamfer_distance(pa, pb);
}

}  // namespace sfa::infer
