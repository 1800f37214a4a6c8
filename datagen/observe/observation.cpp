#include "datagen/observe/observation.h"

#include <chrono>
#include <ctime>

#include "datagen/observe/farthest_point_sampling.h"
#include "datagen/observe/fuse_views.h"

namespace sfa::datagen {
namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}
}  // namespace

Observation make_observation(const std::vector<RenderedView>& views, const std::vector<Camera>& cameras,
                             const ObservationConfig& config, uint32_t seed, ObservationTimings* timings) {
  ObservationTimings local;
  auto t = Clock::now();
  double cpu = thread_cpu_ms();
  const LabeledCloud fused = fuse_views(views, cameras);
  fused.validate("observation");
  local.fuse_ms = ms_since(t);
  local.fuse_cpu_ms = thread_cpu_ms() - cpu;

  t = Clock::now();
  cpu = thread_cpu_ms();
  Observation obs;
  obs.dense = voxel_downsample(fused, config.downsample);
  local.downsample_ms = ms_since(t);
  local.downsample_cpu_ms = thread_cpu_ms() - cpu;

  t = Clock::now();
  cpu = thread_cpu_ms();
  estimate_normals(obs.dense, cameras, config.normals);
  local.normals_ms = ms_since(t);
  local.normals_cpu_ms = thread_cpu_ms() - cpu;

  t = Clock::now();
  cpu = thread_cpu_ms();
  obs.sampled = config.fps == FpsBackend::Pcl ? farthest_point_sampling(obs.dense.xyz, config.num_points, seed)
                                              : farthest_point_sampling_fast(obs.dense.xyz, config.num_points, seed);
  local.fps_ms = ms_since(t);
  local.fps_cpu_ms = thread_cpu_ms() - cpu;

  obs.num_points = config.num_points;
  obs.points.resize(static_cast<size_t>(config.num_points) * kPointChannels);
  obs.link.resize(config.num_points);
  for (int i = 0; i < config.num_points; ++i) {
    const int s = obs.sampled[i];
    float* row = obs.points.data() + static_cast<size_t>(i) * kPointChannels;
    for (int a = 0; a < 3; ++a) {
      row[a] = obs.dense.xyz[s][a];
      row[3 + a] = obs.dense.normal[s][a];
      row[6 + a] = obs.dense.rgb[s][a];
    }
    obs.link[i] = obs.dense.link[s];
  }
  if (timings) *timings = local;
  return obs;
}

}  // namespace sfa::datagen
