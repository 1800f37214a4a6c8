#include "infer/mesh_properties.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sfa::infer {
namespace {

Eigen::Vector3d corner(const TriangleMesh& mesh, const Eigen::Vector3i& t, int c) {
  return mesh.vertices[t[c]].cast<double>();
}

// Solid box inertia about its centre.
MassProperties box_properties(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double density,
                              double min_box_side) {
  const Eigen::Vector3d d = (hi - lo).cwiseMax(min_box_side);
  MassProperties out;
  out.mass = density * d.prod();
  out.center_of_mass = 0.5 * (lo + hi);
  out.inertia = (out.mass / 12.0 *
                 Eigen::Vector3d(d.y() * d.y() + d.z() * d.z(), d.x() * d.x() + d.z() * d.z(),
                                 d.x() * d.x() + d.y() * d.y()))
                    .asDiagonal();
  return out;
}

}  // namespace

double surface_area(const TriangleMesh& mesh) {
  double area = 0;
  for (const auto& t : mesh.triangles)
    area += 0.5 * (corner(mesh, t, 1) - corner(mesh, t, 0)).cross(corner(mesh, t, 2) - corner(mesh, t, 0)).norm();
  return area;
}

double enclosed_volume(const TriangleMesh& mesh) {
  double six_volume = 0;
  for (const auto& t : mesh.triangles)
    six_volume += corner(mesh, t, 0).dot(corner(mesh, t, 1).cross(corner(mesh, t, 2)));
  return six_volume / 6.0;
}

bool is_closed(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  // Directed edges as sorted 64-bit keys (from << 32 | to): closed when no key repeats and every reverse exists.
  std::vector<uint64_t> directed;
  directed.reserve(3 * mesh.triangles.size());
  auto key = [](int from, int to) { return static_cast<uint64_t>(static_cast<uint32_t>(from)) << 32 | static_cast<uint32_t>(to); };
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) directed.push_back(key(t[c], t[(c + 1) % 3]));
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;
  for (const uint64_t e : directed)
    if (!std::binary_search(directed.begin(), directed.end(), key(static_cast<int>(e & 0xffffffffu), static_cast<int>(e >> 32))))
      return false;
  return true;
}

MassProperties mass_properties(const TriangleMesh& mesh, double density, double min_box_side) {
  if (!(density > 0)) throw std::invalid_argument("mass properties: density must be positive");
  if (!(min_box_side > 0)) throw std::invalid_argument("mass properties: min_box_side must be positive");
  if (mesh.vertices.empty()) return box_properties(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), density, min_box_side);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& t : mesh.triangles)
    for (int c = 0; c < 3; ++c) {
      lo = lo.cwiseMin(corner(mesh, t, c));
      hi = hi.cwiseMax(corner(mesh, t, c));
    }
  if (mesh.triangles.empty()) return box_properties(lo, lo, density, min_box_side);
  if (!is_closed(mesh)) return box_properties(lo, hi, density, min_box_side);

  // Signed tetrahedra (reference point r, a, b, c), relative to the box centre r to keep the sums well conditioned:
  // volume det[a b c]/6, first moment volume (a+b+c)/4, second moment volume/20 (aa' + bb' + cc' + ss'), s = a+b+c.
  const Eigen::Vector3d r = 0.5 * (lo + hi);
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = corner(mesh, t, 0) - r, b = corner(mesh, t, 1) - r, c = corner(mesh, t, 2) - r;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4.0;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  const double extent = (hi - lo).maxCoeff();
  if (!(volume > 1e-12 * extent * extent * extent)) return box_properties(lo, hi, density, min_box_side);
  const Eigen::Vector3d com = first / volume;
  const Eigen::Matrix3d covariance = density * (second - volume * com * com.transpose());
  MassProperties out;
  out.mass = density * volume;
  out.center_of_mass = com + r;
  out.inertia = covariance.trace() * Eigen::Matrix3d::Identity() - covariance;
  out.inertia = 0.5 * (out.inertia + out.inertia.transpose());
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(out.inertia).eigenvalues();
  if (!(moments.minCoeff() > 1e-9 * moments.maxCoeff())) return box_properties(lo, hi, density, min_box_side);
  out.from_mesh = true;
  return out;
}

}  // namespace sfa::infer
