// Inference speed (issue "infer", SPEC §7): seconds per interaction step of the learned loop (infer/episode.h) on
// a procedural object, for the cpu-small and the paper presets, with the share of each stage, the mesh extraction
// time and the peak memory. cpu-small runs the shipped weights (weights/, so parts are found and meshed); the
// paper preset has no trained weights and runs random ones (the nets' time does not depend on the values, but no
// part channel reaches the mesh level, so its mesh_s is that of empty meshes). Prints
//   BENCH infer preset=<p> s_per_step=.. goal_s=<2 | 10> ratio_to_goal=<s_per_step / goal> mesh_s=.. peak_rss_mb=..
//         nets_share=.. sim_share=.. observe_share=.. mesh_share=..
// (nets = the hold/push nets of the policy + the aggregation/joint nets of perception; the shares are of the
// whole episode's time, setup excluded).
//   bench_infer [--steps 3] [--presets cpu-small,paper] [--category StorageFurniture] [--threads 2]
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>

#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"
#include "infer/episode.h"
#include "infer/inference_nets.h"
#include "models/model_io.h"

namespace fs = std::filesystem;
using namespace sfa;

int main(int argc, char** argv) try {
  int steps = 3;
  std::string presets = "cpu-small,paper", category = "StorageFurniture";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--steps") steps = std::atoi(argv[i + 1]);
    else if (a == "--presets") presets = argv[i + 1];
    else if (a == "--category") category = argv[i + 1];
    else if (a == "--threads") omp_set_num_threads(std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "bench_infer: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const fs::path dir = fs::temp_directory_path() / ("sfa_bench_infer_" + std::to_string(getpid()));
  const datagen::ArticulatedObject obj =
      datagen::load_object(datagen::procedural::generate_object(category, 1, dir, true));
  std::stringstream list(presets);
  for (std::string preset; std::getline(list, preset, ',');) {
    const models::ModelPreset mp = models::load_model_preset("configs/models/" + preset + ".yaml");
    nn::Rng rng(1);
    infer::InferenceNets nets;
    const bool shipped = preset == "cpu-small" && fs::is_regular_file("weights/hold.h5");
    if (shipped) {
      nets = infer::load_inference_nets("weights");
    } else {
      nets.hold = std::dynamic_pointer_cast<models::HoldNet>(models::build_model(mp.hold, rng));
      nets.push = std::dynamic_pointer_cast<models::PushNet>(models::build_model(mp.push, rng));
      nets.aggregation = std::dynamic_pointer_cast<models::AggregationNet>(models::build_model(mp.aggregation, rng));
      nets.joint = std::dynamic_pointer_cast<models::JointNet>(models::build_model(mp.joint, rng));
      for (models::Net* n : std::initializer_list<models::Net*>{nets.hold.get(), nets.push.get(), nets.aggregation.get(),
                                                                nets.joint.get()})
        n->eval();
    }
    infer::EpisodeOptions opt;
    infer::apply_datagen_config(datagen::load_datagen_config("configs/datagen/" + preset + ".yaml"), opt);
    opt.steps = steps;
    opt.seed = 1;
    const infer::EpisodeResult r = infer::run_episode(obj, nets, opt);
    double nets_s = 0, sim_s = 0, obs_s = 0;
    for (const infer::StepRecord& s : r.steps) {
      nets_s += s.seconds_policy + s.seconds_perception;
      sim_s += s.seconds_sim;
      obs_s += s.seconds_observe;
    }
    const double total = nets_s + sim_s + obs_s + r.seconds_model;
    const double per_step = (nets_s + sim_s + obs_s) / steps;
    const double goal = preset == "paper" ? 10.0 : 2.0;
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("BENCH infer preset=%s s_per_step=%.3f goal_s=%.0f ratio_to_goal=%.2f mesh_s=%.3f peak_rss_mb=%.0f "
                "nets_share=%.2f sim_share=%.2f observe_share=%.2f mesh_share=%.2f steps=%d weights=%s\n",
                preset.c_str(), per_step, goal, per_step / goal, r.seconds_model, ru.ru_maxrss / 1024.0, nets_s / total,
                sim_s / total, obs_s / total, r.seconds_model / total, steps, shipped ? "shipped" : "random");
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_infer: error: %s\n", e.what());
  return 1;
}
