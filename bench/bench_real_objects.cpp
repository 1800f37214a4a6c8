// Loading and pushing the real PartNet-Mobility objects (../shared/partnet-mobility, never committed; skipped when
// absent) against procedural objects of the same category generated in the same run (the reference):
//   BENCH real_objects id=<id> category=<c> load_ms=<best of 3> procedural_load_ms=<..> load_ratio=<real / procedural>
//         push_ms=<mean over the movable joints> procedural_push_ms=<..> push_ratio=<..>
// A push is the one tests/datagen_sim/test_real_objects_sim.cpp checks: at the point of the part its joint moves
// the most, along that point's direction of motion, generalised force 1. (These timings were wall-clock
// assertions inside the tests; here they are figures, with the machine's load stated by whoever quotes them.)
//   bench_real_objects [--dir ../shared/partnet-mobility]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"
#include "datagen/sim/simulation.h"
#include "tests/datagen_sim/joint_push.h"  // the push the physics test checks

namespace fs = std::filesystem;
using namespace sfa::datagen;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double best_load_ms(const fs::path& dir) {
  double best = 1e30;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = Clock::now();
    const ArticulatedObject obj = load_object(dir);
    best = std::min(best, ms_since(t0));
  }
  return best;
}

// Mean wall time of one push per movable joint (0 when the object has none with geometry).
double mean_push_ms(const ArticulatedObject& obj) {
  const auto rest = rest_state(obj);
  const auto poses = link_poses(obj, rest);
  double total = 0;
  int n = 0;
  for (int j : obj.movable_joints()) {
    const sfa::datagen::testing::JointPush push = sfa::datagen::testing::strongest_push(obj, rest, poses, j);
    if (push.link < 0) continue;
    SimConfig config;
    config.push_force = push.force;
    Simulation sim(obj, config);
    const auto t0 = Clock::now();
    sim.push(push.link, push.point, push.dir);
    total += ms_since(t0);
    ++n;
  }
  return n ? total / n : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path root = fs::path(SFA_SOURCE_DIR) / ".." / "shared" / "partnet-mobility";
  for (int i = 1; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--dir") root = argv[i + 1];
  if (!fs::is_directory(root)) {
    std::printf("# bench_real_objects: %s absent, nothing to measure\n", root.string().c_str());
    return 0;
  }
  const fs::path scratch = fs::temp_directory_path() / ("sfa_bench_real_" + std::to_string(getpid()));
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(root))
    if (fs::exists(e.path() / "mobility.urdf")) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& dir : dirs) {
    try {
      const ArticulatedObject obj = load_object(dir);
      std::string category = obj.category;
      bool known = true;
      try {
        procedural::find_category(category);
      } catch (const std::exception&) {
        known = false;  // e.g. Chair: no procedural twin, StorageFurniture stands in
      }
      if (!known) category = "StorageFurniture";
      const fs::path twin = procedural::generate_object(category, 1, scratch, true);
      const double load = best_load_ms(dir), twin_load = best_load_ms(twin);
      const double push = mean_push_ms(obj), twin_push = mean_push_ms(load_object(twin));
      std::printf("BENCH real_objects id=%s category=%s load_ms=%.1f procedural_load_ms=%.1f load_ratio=%.2f "
                  "push_ms=%.1f procedural_push_ms=%.1f push_ratio=%.2f\n",
                  obj.id.c_str(), obj.category.c_str(), load, twin_load, load / twin_load, push, twin_push,
                  twin_push > 0 ? push / twin_push : 0.0);
    } catch (const std::exception& e) {
      std::printf("# bench_real_objects: %s: %s\n", dir.string().c_str(), e.what());
    }
  }
  fs::remove_all(scratch);
  return 0;
}
