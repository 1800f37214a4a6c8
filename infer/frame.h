// Building the loop's Frame (infer/perception.h: P_t [n, 9] and V_t [7, v, v, v]) from what a caller has:
//  * an observation made from rendered views (datagen/observe/observation.h) — the simulated loop and the
//    RGB-D path of the Pipeline;
//  * a recorded point cloud (xyz + rgb, normals optional) — `sfa infer --observations` and robot programs that
//    fuse their own cameras. It goes through the same steps as a rendered one: voxel downsample, normals
//    (PCL, when the cloud has none: oriented away from the cloud's centre, since a recorded cloud names no
//    camera), farthest point sampling to n points, and V_t from the downsampled cloud.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "datagen/observe/observation.h"
#include "infer/perception.h"

namespace sfa::infer {

// V_t of a (downsampled, normal-carrying) cloud on `grid`: [7, v, v, v]; points outside the grid are dropped.
Tensor voxel_frame(const datagen::LabeledCloud& cloud, const models::VoxelGrid& grid);

Frame frame_from_observation(const datagen::Observation& observation, const models::VoxelGrid& grid);

struct RecordedCloud {
  std::vector<Eigen::Vector3f> xyz;     // normalised world frame (SPEC §2: the object fits [-1, 1]^3, Z up)
  std::vector<Eigen::Vector3f> rgb;     // [0, 1]
  std::vector<Eigen::Vector3f> normal;  // unit; empty = estimate
};

// Throws std::invalid_argument "<what>: ..." on an empty cloud, mismatched sizes, a non-finite value, or a cloud
// of which less than half lies inside the grid (the object is not in the normalised frame).
Frame frame_from_cloud(const RecordedCloud& cloud, const datagen::ObservationConfig& config,
                       const models::VoxelGrid& grid, uint32_t seed, const char* what);

}  // namespace sfa::infer
