// The K RGB-D cameras around the object (paper: four RealSense cameras). Defaults place 4 cameras at equal
// azimuth steps around world Z, all looking at the origin from slightly above; per-episode jitter (seeded)
// perturbs azimuth, elevation, distance and the look-at point so that training sees varied viewpoints.
#pragma once
#include <cstdint>
#include <vector>

#include "datagen/render/camera.h"

namespace sfa::datagen {

struct CameraRigConfig {
  int num_cameras = 4;
  int width = 256, height = 256;
  double fov_y_deg = 50.0;
  double distance = 4.5;                 // from the look-at point; the [-1,1]^3 object (SPEC §2) fills about half the image
  // Camera c gets elevations[c % size]; alternating heights see both tops and sides of the object.
  std::vector<double> elevations_deg = {35.0, 20.0};
  double azimuth_offset_deg = 30.0;      // azimuth of camera 0 from world +X, then 360/K steps
  // Per-episode jitter: uniform in [-x, x]. Zero disables it (and the seed is unused).
  double azimuth_jitter_deg = 10.0;
  double elevation_jitter_deg = 5.0;
  double distance_jitter = 0.3;
  double target_jitter = 0.05;           // per axis, around the origin
};

// Throws std::invalid_argument on a config that cannot give a valid rig (no cameras, bad sizes, elevation ±90).
std::vector<Camera> make_camera_rig(const CameraRigConfig& config, uint64_t seed);

// The same rig without jitter (benchmarks, inspect images, tests).
std::vector<Camera> make_camera_rig_nominal(const CameraRigConfig& config);

}  // namespace sfa::datagen
