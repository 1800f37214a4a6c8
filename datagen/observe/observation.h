// Observation P_t (SPEC §3): rendered views -> fused world-frame cloud -> voxel downsample (~10k points) ->
// PCL normals oriented to the camera -> farthest point sampling to n points -> [n, 9] = xyz, normal, rgb in
// [0,1], plus the ground-truth link id of each point. The voxel observation V_t is computed from the same
// downsampled cloud (denser than the n sampled points), see voxelize.h.
#pragma once
#include <cstdint>
#include <vector>

#include "datagen/observe/estimate_normals.h"
#include "datagen/observe/farthest_point_sampling.h"
#include "datagen/observe/labeled_cloud.h"
#include "datagen/observe/voxel_downsample.h"
#include "datagen/observe/voxelize.h"
#include "datagen/render/rasterizer.h"

namespace sfa::datagen {

inline constexpr int kPointChannels = 9;  // xyz, normal, rgb

struct ObservationConfig {
  int num_points = 2048;
  FpsBackend fps = FpsBackend::Fast;  // Pcl: pcl::FarthestPointSampling, same points, slower
  DownsampleConfig downsample;
  NormalConfig normals;
};

struct Observation {
  int num_points = 0;
  std::vector<float> points;    // [num_points, 9] row-major: x y z nx ny nz r g b
  std::vector<int32_t> link;    // [num_points] ground-truth link index
  LabeledCloud dense;           // the downsampled cloud with normals the points were sampled from
  std::vector<int> sampled;     // index into `dense` of each of the points
};

// Milliseconds of each stage (benchmarks): wall clock, and CPU time of the calling thread (the steadier figure
// when other processes share the cores; it leaves out the work of other OpenMP threads).
struct ObservationTimings {
  double fuse_ms = 0, downsample_ms = 0, normals_ms = 0, fps_ms = 0;
  double fuse_cpu_ms = 0, downsample_cpu_ms = 0, normals_cpu_ms = 0, fps_cpu_ms = 0;
};

// `seed` picks the first FPS point. Throws std::invalid_argument when no camera sees anything ("the point cloud
// is empty") or the views contain non-finite depth.
Observation make_observation(const std::vector<RenderedView>& views, const std::vector<Camera>& cameras,
                             const ObservationConfig& config, uint32_t seed, ObservationTimings* timings = nullptr);

}  // namespace sfa::datagen
