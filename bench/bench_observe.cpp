// Observation throughput: per step, jittered K-camera rig -> pose the object -> rasterise K views -> fuse ->
// voxel downsample -> PCL normals -> FPS to 2048 -> sparse voxels V_t. Prints two lines
//   BENCH observe views=4 res=256 steps_per_s=<..> mode=sequential|concurrent workers=<..> cpu_ms_per_step=<..>
//     render_ms=.. fuse_ms=.. downsample_ms=.. normals_ms=.. fps_ms=.. voxel_ms=.. points=<dense cloud> ...
// and a BENCH observe_fps line (PCL's FPS vs ours on the same cloud). Per-stage times are wall-clock means per
// step; in concurrent mode each worker runs whole observations single-threaded. cpu_ms_per_step is process CPU
// time, the steadier figure when other processes share the cores. The object is a built-in 3-part cabinet (hollow carcass, drawer, door:
// one prismatic and one revolute joint) unless --object DIR names a PartNet-Mobility-layout folder.
//   bench_observe [--views 4] [--res 256] [--steps 60] [--voxels 48] [--object DIR]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/observe/farthest_point_sampling.h"
#include "datagen/observe/observation.h"
#include "datagen/observe/voxelize.h"
#include "datagen/render/camera_rig.h"
#include "datagen/render/rasterizer.h"
#include "datagen/render/triangle_soup.h"
#include "tests/datagen_episodes/test_objects.h"

using namespace sfa::datagen;

namespace {

// The 3-part cabinet of the episode tests (open at +X: a drawer in the upper bay, a door in the lower).
using sfa::datagen::testing::three_part_cabinet;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}
// Process CPU time (all threads): the steadier figure when other processes share the cores.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct StepTimes {
  double render_ms = 0, fuse_ms = 0, downsample_ms = 0, normals_ms = 0, fps_ms = 0, voxel_ms = 0;
  double render_cpu = 0, fuse_cpu = 0, downsample_cpu = 0, normals_cpu = 0, fps_cpu = 0, voxel_cpu = 0;
  size_t points = 0, voxels = 0, triangles = 0;
  void add(const StepTimes& o) {
    render_ms += o.render_ms, fuse_ms += o.fuse_ms, downsample_ms += o.downsample_ms, normals_ms += o.normals_ms;
    fps_ms += o.fps_ms, voxel_ms += o.voxel_ms, points += o.points, voxels += o.voxels;
    render_cpu += o.render_cpu, fuse_cpu += o.fuse_cpu, downsample_cpu += o.downsample_cpu;
    normals_cpu += o.normals_cpu, fps_cpu += o.fps_cpu, voxel_cpu += o.voxel_cpu;
    triangles = o.triangles;
  }
};

// One datagen observation: a different joint state and camera jitter every step, as in datagen episodes.
StepTimes observe_step(const ArticulatedObject& obj, const CameraRigConfig& rig, const ObservationConfig& config,
                       const core::VoxelGrid& grid, int s) {
  StepTimes out;
  std::vector<double> q = rest_state(obj);
  const std::vector<int> movable = obj.movable_joints();
  for (size_t m = 0; m < movable.size(); ++m) {
    const Joint& j = obj.joints[movable[m]];
    q[movable[m]] = j.lower + (j.upper - j.lower) * (((s + 1) * (m + 3)) % 7) / 6.0;
  }
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_ms();
  const std::vector<Camera> cameras = make_camera_rig(rig, static_cast<uint64_t>(s));
  const TriangleSoup soup = posed_soup(obj, q);
  const std::vector<RenderedView> images = render_views(soup, cameras);
  out.render_ms = ms_since(t0);
  out.render_cpu = thread_cpu_ms() - c0;
  ObservationTimings timings;
  const Observation obs = make_observation(images, cameras, config, static_cast<uint32_t>(s), &timings);
  const auto t1 = Clock::now();
  const double c1 = thread_cpu_ms();
  const SparseVoxels vox = voxelize(obs.dense, grid);
  out.voxel_ms = ms_since(t1);
  out.voxel_cpu = thread_cpu_ms() - c1;
  out.fuse_cpu = timings.fuse_cpu_ms;
  out.downsample_cpu = timings.downsample_cpu_ms;
  out.normals_cpu = timings.normals_cpu_ms;
  out.fps_cpu = timings.fps_cpu_ms;
  out.fuse_ms = timings.fuse_ms;
  out.downsample_ms = timings.downsample_ms;
  out.normals_ms = timings.normals_ms;
  out.fps_ms = timings.fps_ms;
  out.points = obs.dense.size();
  out.voxels = vox.size();
  out.triangles = soup.faces.size();
  return out;
}

void print(const char* mode, int views, int res, int steps, double wall_ms, double cpu_ms, const StepTimes& sum,
           int workers, const std::string& object) {
  std::printf(
      "BENCH observe views=%d res=%d steps_per_s=%.1f mode=%s workers=%d cpu_ms_per_step=%.1f render_ms=%.2f "
      "fuse_ms=%.2f downsample_ms=%.2f normals_ms=%.2f fps_ms=%.2f voxel_ms=%.2f points=%zu voxels=%zu "
      "triangles=%zu object=%s\n",
      views, res, 1000.0 * steps / wall_ms, mode, workers, cpu_ms / steps, sum.render_ms / steps, sum.fuse_ms / steps,
      sum.downsample_ms / steps, sum.normals_ms / steps, sum.fps_ms / steps, sum.voxel_ms / steps,
      sum.points / steps, sum.voxels / steps, sum.triangles, object.c_str());
  if (workers > 1)  // one observation per thread: thread CPU time is the whole work of each stage
    std::printf("# observe %s thread-cpu ms per step: render=%.2f fuse=%.2f downsample=%.2f normals=%.2f fps=%.2f "
                "voxel=%.2f total=%.2f\n",
                mode, sum.render_cpu / steps, sum.fuse_cpu / steps, sum.downsample_cpu / steps,
                sum.normals_cpu / steps, sum.fps_cpu / steps, sum.voxel_cpu / steps,
                (sum.render_cpu + sum.fuse_cpu + sum.downsample_cpu + sum.normals_cpu + sum.fps_cpu + sum.voxel_cpu) /
                    steps);
}

}  // namespace

int main(int argc, char** argv) try {
  int views = 4, res = 256, steps = 60, voxels = 48;
  std::string object_dir;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--views") views = std::atoi(argv[i + 1]);
    else if (a == "--res") res = std::atoi(argv[i + 1]);
    else if (a == "--steps") steps = std::atoi(argv[i + 1]);
    else if (a == "--voxels") voxels = std::atoi(argv[i + 1]);
    else if (a == "--object") object_dir = argv[i + 1];
    else {
      std::fprintf(stderr, "bench_observe: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const ArticulatedObject obj = object_dir.empty() ? three_part_cabinet() : load_object(object_dir);
  const std::string name = object_dir.empty() ? "cabinet3" : object_dir;
  CameraRigConfig rig;
  rig.num_cameras = views;
  rig.width = rig.height = res;
  ObservationConfig config;
  core::VoxelGrid grid;
  grid.resolution = voxels;
  for (int s = 0; s < 3; ++s) observe_step(obj, rig, config, grid, 1000 + s);  // warm-up

  // sequential: one observation at a time, the stages use the OpenMP threads inside (views, normals).
  StepTimes sum;
  auto t = Clock::now();
  double cpu = process_cpu_ms();
  for (int s = 0; s < steps; ++s) sum.add(observe_step(obj, rig, config, grid, s));
  print("sequential", views, res, steps, ms_since(t), process_cpu_ms() - cpu, sum, 1, name);

  // concurrent: one observation per thread (how datagen runs episodes); nested regions run single-threaded.
  const int workers = omp_get_max_threads();
  std::vector<StepTimes> per_step(steps);
  t = Clock::now();
  cpu = process_cpu_ms();
#pragma omp parallel for schedule(dynamic, 1)
  for (int s = 0; s < steps; ++s) per_step[s] = observe_step(obj, rig, config, grid, s);
  const double wall = ms_since(t);
  cpu = process_cpu_ms() - cpu;
  StepTimes concurrent;
  for (const auto& st : per_step) concurrent.add(st);
  print("concurrent", views, res, steps, wall, cpu, concurrent, workers, name);

  // Why the observation uses its own FPS: both implementations on the same dense cloud (they pick the same points).
  const std::vector<Camera> cameras = make_camera_rig(rig, 0);
  const Observation obs = make_observation(render_views(posed_soup(obj, rest_state(obj)), cameras), cameras, config, 0);
  double pcl_ms = 1e30, fast_ms = 1e30;
  bool same = true;
  for (int r = 0; r < 5; ++r) {
    auto t0 = Clock::now();
    const std::vector<int> a = farthest_point_sampling(obs.dense.xyz, config.num_points, r);
    pcl_ms = std::min(pcl_ms, ms_since(t0));
    t0 = Clock::now();
    const std::vector<int> b = farthest_point_sampling_fast(obs.dense.xyz, config.num_points, r);
    fast_ms = std::min(fast_ms, ms_since(t0));
    same = same && a == b;
  }
  std::printf("BENCH observe_fps points=%zu n=%d pcl_ms=%.2f fast_ms=%.2f speedup=%.1f same_indices=%s\n",
              obs.dense.size(), config.num_points, pcl_ms, fast_ms, pcl_ms / fast_ms, same ? "yes" : "no");
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_observe: error: %s\n", e.what());
  return 1;
}
