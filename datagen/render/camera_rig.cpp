#include "datagen/render/camera_rig.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace sfa::datagen {
namespace {

// Uniform in [-half_width, half_width] from the top 53 bits: the same on every platform, unlike
// std::uniform_real_distribution whose algorithm is implementation-defined.
double symmetric_uniform(std::mt19937_64& rng, double half_width) {
  const double unit = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return (2.0 * unit - 1.0) * half_width;
}

std::vector<Camera> build_rig(const CameraRigConfig& config, std::mt19937_64* rng) {
  if (config.num_cameras <= 0)
    throw std::invalid_argument("camera rig: num_cameras must be positive, got " + std::to_string(config.num_cameras));
  if (config.elevations_deg.empty()) throw std::invalid_argument("camera rig: elevations_deg is empty");
  if (!(config.distance > 0)) throw std::invalid_argument("camera rig: distance must be positive");
  const CameraIntrinsics intrinsics = CameraIntrinsics::from_fov(config.width, config.height, config.fov_y_deg);
  auto jitter = [&](double half_width) { return rng && half_width > 0 ? symmetric_uniform(*rng, half_width) : 0.0; };

  std::vector<Camera> cameras;
  for (int c = 0; c < config.num_cameras; ++c) {
    const double azimuth =
        (config.azimuth_offset_deg + 360.0 * c / config.num_cameras + jitter(config.azimuth_jitter_deg)) * M_PI / 180;
    const double elevation_deg =
        config.elevations_deg[c % config.elevations_deg.size()] + jitter(config.elevation_jitter_deg);
    if (std::abs(elevation_deg) >= 89.0)
      throw std::invalid_argument("camera rig: elevation must be within (-89, 89) degrees, got " +
                                  std::to_string(elevation_deg));
    const double elevation = elevation_deg * M_PI / 180;
    const double distance = config.distance + jitter(config.distance_jitter);
    const Eigen::Vector3d target(jitter(config.target_jitter), jitter(config.target_jitter),
                                 jitter(config.target_jitter));
    const Eigen::Vector3d eye =
        target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                            std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    cameras.push_back(look_at(eye, target, intrinsics));
  }
  return cameras;
}

}  // namespace

std::vector<Camera> make_camera_rig(const CameraRigConfig& config, uint64_t seed) {
  std::mt19937_64 rng(seed);
  return build_rig(config, &rng);
}

std::vector<Camera> make_camera_rig_nominal(const CameraRigConfig& config) { return build_rig(config, nullptr); }

}  // namespace sfa::datagen
