#include "datagen/render/camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sfa::datagen {

CameraIntrinsics CameraIntrinsics::from_fov(int width, int height, double fov_y_deg) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("camera: image size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  if (!(fov_y_deg > 0 && fov_y_deg < 180))
    throw std::invalid_argument("camera: field of view must be in (0, 180) degrees, got " + std::to_string(fov_y_deg));
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fov_y_deg * M_PI / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

Eigen::Vector3d Camera::unproject(double u, double v, double depth) const {
  const Eigen::Vector3d p_cam((u - intrinsics.cx) / intrinsics.fx * depth, (v - intrinsics.cy) / intrinsics.fy * depth,
                              depth);
  return world_from_camera * p_cam;
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d p = world_from_camera.inverse() * world;
  return {intrinsics.fx * p.x() / p.z() + intrinsics.cx, intrinsics.fy * p.y() / p.z() + intrinsics.cy, p.z()};
}

Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const CameraIntrinsics& intrinsics) {
  const Eigen::Vector3d forward_raw = target - eye;
  if (forward_raw.norm() < 1e-12) throw std::invalid_argument("camera: eye and target coincide");
  const Eigen::Vector3d forward = forward_raw.normalized();
  const Eigen::Vector3d right_raw = forward.cross(Eigen::Vector3d::UnitZ());
  if (right_raw.norm() < 1e-9) throw std::invalid_argument("camera: view direction is parallel to world Z");
  const Eigen::Vector3d right = right_raw.normalized();
  const Eigen::Vector3d down = forward.cross(right);  // image y grows downwards, so world +Z is image "up"
  Camera cam;
  cam.intrinsics = intrinsics;
  Eigen::Matrix3d rotation;
  rotation.col(0) = right;
  rotation.col(1) = down;
  rotation.col(2) = forward;
  cam.world_from_camera.linear() = rotation;
  cam.world_from_camera.translation() = eye;
  return cam;
}

}  // namespace sfa::datagen
