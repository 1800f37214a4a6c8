#include "infer/frame.h"

#include <stdexcept>
#include <string>

#include "datagen/render/camera.h"
#include "models/voxel_volume.h"

namespace sfa::infer {
namespace {

// Eight far cameras on the cube's corners around `centre`; each point "was seen" by the one of its octant, so
// estimate_normals orients its normal outwards.
std::vector<datagen::Camera> octant_cameras(const Eigen::Vector3f& centre) {
  std::vector<datagen::Camera> cameras;
  const datagen::CameraIntrinsics intrinsics = datagen::CameraIntrinsics::from_fov(64, 64, 60);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d dir((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
    cameras.push_back(datagen::look_at(centre.cast<double>() + 100.0 * dir, centre.cast<double>(), intrinsics));
  }
  return cameras;
}

}  // namespace

Tensor voxel_frame(const datagen::LabeledCloud& cloud, const models::VoxelGrid& grid) {
  const datagen::SparseVoxels voxels = datagen::voxelize(cloud, grid);
  return models::densify_features_linear(voxels.index, voxels.features, datagen::kVoxelFeatures, grid.resolution);
}

Frame frame_from_observation(const datagen::Observation& observation, const models::VoxelGrid& grid) {
  Frame f;
  f.points = Tensor::from_vector(observation.points, {observation.num_points, datagen::kPointChannels});
  f.voxels = voxel_frame(observation.dense, grid);
  return f;
}

Frame frame_from_cloud(const RecordedCloud& cloud, const datagen::ObservationConfig& config,
                       const models::VoxelGrid& grid, uint32_t seed, const char* what) {
  const std::string w = what;
  if (cloud.xyz.empty()) throw std::invalid_argument(w + ": the point cloud is empty");
  if (cloud.rgb.size() != cloud.xyz.size())
    throw std::invalid_argument(w + ": " + std::to_string(cloud.xyz.size()) + " points but " +
                                std::to_string(cloud.rgb.size()) + " colours");
  if (!cloud.normal.empty() && cloud.normal.size() != cloud.xyz.size())
    throw std::invalid_argument(w + ": " + std::to_string(cloud.xyz.size()) + " points but " +
                                std::to_string(cloud.normal.size()) + " normals");
  datagen::LabeledCloud lc;
  lc.reserve(cloud.xyz.size());
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  size_t inside = 0;
  const Eigen::Vector3f lo(grid.min[0], grid.min[1], grid.min[2]);
  for (size_t i = 0; i < cloud.xyz.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    if (!p.allFinite() || !cloud.rgb[i].allFinite() || (!cloud.normal.empty() && !cloud.normal[i].allFinite()))
      throw std::invalid_argument(w + ": point " + std::to_string(i) + " has a non-finite coordinate, colour or normal");
    lc.push_back(p, cloud.rgb[i].cwiseMax(0.0f).cwiseMin(1.0f), 0, 0);
    centre += p.cast<double>();
    if ((p - lo).minCoeff() >= 0 && (p - lo).maxCoeff() < grid.extent) ++inside;
  }
  if (2 * inside < cloud.xyz.size())
    throw std::invalid_argument(w + ": only " + std::to_string(inside) + " of " + std::to_string(cloud.xyz.size()) +
                                " points lie inside the voxel grid; the cloud must be in the normalised frame "
                                "(object in [-1, 1]^3, Z up)");
  centre /= static_cast<double>(cloud.xyz.size());

  Frame f;
  datagen::LabeledCloud dense;
  if (cloud.normal.empty()) {
    dense = datagen::voxel_downsample(lc, config.downsample);
    const std::vector<datagen::Camera> cameras = octant_cameras(centre.cast<float>());
    for (size_t i = 0; i < dense.size(); ++i) {
      const Eigen::Vector3f d = dense.xyz[i] - centre.cast<float>();
      dense.camera[i] = (d.x() > 0 ? 1 : 0) | (d.y() > 0 ? 2 : 0) | (d.z() > 0 ? 4 : 0);
    }
    datagen::estimate_normals(dense, cameras, config.normals);
  } else {
    // Downsampling keeps the first point of each cell; carry the given normals through by index.
    lc.normal = cloud.normal;
    for (auto& n : lc.normal) n = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ();
    dense = datagen::voxel_downsample(lc, config.downsample);
  }
  const int n = std::min<int>(config.num_points, static_cast<int>(dense.size()));
  if (n < config.num_points)
    throw std::invalid_argument(w + ": " + std::to_string(dense.size()) + " points after downsampling, fewer than the " +
                                std::to_string(config.num_points) + " the nets take");
  const std::vector<int> pick = datagen::farthest_point_sampling_fast(dense.xyz, n, seed);
  std::vector<float> pts(static_cast<size_t>(n) * 9);
  for (int i = 0; i < n; ++i) {
    const int s = pick[i];
    for (int a = 0; a < 3; ++a) {
      pts[9 * i + a] = dense.xyz[s][a];
      pts[9 * i + 3 + a] = dense.normal[s][a];
      pts[9 * i + 6 + a] = dense.rgb[s][a];
    }
  }
  f.points = Tensor::from_vector(pts, {n, 9});
  f.voxels = voxel_frame(dense, grid);
  return f;
}

}  // namespace sfa::infer
