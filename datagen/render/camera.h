// Pinhole camera model shared by the rasteriser, the back-projection and the inspect image.
// Camera frame follows the OpenCV/RealSense convention: x right, y down, z forward (the viewing direction).
// Pixel (u, v) covers [u, u+1) x [v, v+1); its centre is (u+0.5, v+0.5). Depth is the z coordinate in the
// camera frame (what an RGB-D camera reports), not the distance along the ray.
#pragma once
#include <Eigen/Geometry>

namespace sfa::datagen {

struct CameraIntrinsics {
  int width = 256, height = 256;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  // Square pixels, principal point at the image centre, vertical field of view in degrees.
  static CameraIntrinsics from_fov(int width, int height, double fov_y_deg);
};

struct Camera {
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();

  Eigen::Vector3d position() const { return world_from_camera.translation(); }
  // World point of pixel coordinates (u, v) (continuous, pixel centre = +0.5) at camera depth z.
  Eigen::Vector3d unproject(double u, double v, double depth) const;
  // Pixel coordinates (u, v) and camera depth of a world point (depth <= 0: behind the camera).
  Eigen::Vector3d project(const Eigen::Vector3d& world) const;
  // World length that one pixel covers at depth z (the "pixel footprint").
  double pixel_footprint(double depth) const { return depth / intrinsics.fx; }
};

// Camera at `eye` looking at `target`, image "up" as close to world +Z as possible (Z up, SPEC §2).
// Throws std::invalid_argument when eye == target or the view direction is parallel to Z.
Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const CameraIntrinsics& intrinsics);

}  // namespace sfa::datagen
