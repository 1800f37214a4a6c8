// `sfa demo`: the product in one command — a procedural object of a category the nets never saw in training is
// generated, the learned loop runs on it with the shipped weights, and the articulated model is written to
// demo-out/ (model.urdf, meshes/, steps.json, result.png) and scored against the object's ground truth.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "infer/commands.h"
#include "datagen/procedural/categories.h"
#include "infer/default_config.h"
#include "infer/infer_job.h"

namespace sfa {
namespace {

struct DemoOptions {
  std::string category;  // empty = chosen by the seed among the unseen categories
  std::string object_dir;
  std::string weights;
  uint64_t seed = 1;  // a Kettle whose lid the shipped weights find (the README's picture; docs/results.md for the rest)
  int steps = 5;
  std::string out = "demo-out";
  bool quiet = false;
};

void run_demo(const DemoOptions& o) {
  infer::InferJob job;
  if (!o.object_dir.empty()) {
    job.object_dir = o.object_dir;
  } else {
    const auto unseen = datagen::procedural::categories_of_split("unseen");
    job.procedural_category = o.category.empty() ? unseen[o.seed % unseen.size()]->name
                                                 : datagen::procedural::find_category(o.category).name;
    // The test split's seed range (top bits 2, datagen/episodes/object_sources.h): never a training object.
    job.object_seed = (uint64_t{2} << 62) | (1000003 + o.seed);
  }
  job.weights_dir = o.weights.empty() ? infer::default_weights_dir() : std::filesystem::path(o.weights);
  job.out_dir = o.out;
  job.episode.steps = o.steps;
  job.episode.seed = o.seed;
  job.quiet = o.quiet;
  infer::run_infer_job(job);
  std::printf("wrote %s/model.urdf, meshes/, steps.json, result.png\n", o.out.c_str());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo",
                                 "Turn an unseen procedural object into an articulated URDF with the shipped weights "
                                 "(writes demo-out/)");
  auto o = std::make_shared<DemoOptions>();
  cmd->add_option("--category", o->category, "object category (default: one of the unseen categories, by --seed)");
  cmd->add_option("--object", o->object_dir, "use this PartNet-Mobility-layout folder instead");
  cmd->add_option("--seed", o->seed, "seed of the object and of every choice")->capture_default_str();
  cmd->add_option("--steps", o->steps, "interaction steps")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--weights", o->weights, "weights folder (default: the shipped weights/)");
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress lines");
  cmd->callback([o] { run_demo(*o); });
}

}  // namespace sfa
