// `sfa infer`: run the interaction–perception loop on one object (simulated) or on recorded clouds, and write the
// articulated model (docs/infer.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "infer/commands.h"
#include "infer/default_config.h"
#include "infer/infer_job.h"
#include "infer/perception_options.h"

namespace sfa {

void add_infer_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "infer",
      "Interact with an object (hold + push in the Bullet simulation), aggregate its parts, estimate its joints and "
      "write the articulated model: model.urdf, meshes/, steps.json, result.png");
  auto job = std::make_shared<infer::InferJob>();
  auto policy = std::make_shared<std::string>("learned");
  auto weights = std::make_shared<std::string>();
  auto perception = std::make_shared<infer::PerceptionOptions>();
  cmd->add_option("--object", job->object_dir, "PartNet-Mobility-layout object folder (mobility.urdf, textured_objs/)");
  cmd->add_option("--procedural", job->procedural_category,
                  "generate a procedural object of this category instead (see `sfa objects categories`)");
  cmd->add_option("--object-seed", job->object_seed, "generator seed of the procedural object")->capture_default_str();
  cmd->add_option("--observations", job->observations_dir,
                  "perception only: a folder of recorded clouds, one PLY/PCD per step (docs/infer.md)");
  cmd->add_option("--weights", *weights, "folder with hold.h5 push.h5 aggregation.h5 joint.h5 (default: ./weights, "
                                         "else the shipped weights/)");
  cmd->add_option("--datagen-config", job->datagen_config,
                  "observation settings (cameras, points); default: the embedded cpu-small preset");
  cmd->add_option("--steps", job->episode.steps, "interaction steps T")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--policy", *policy, "learned | gt (oracle actions) | random")->capture_default_str();
  infer::add_perception_options(*cmd, *perception);
  cmd->add_option("--seed", job->episode.seed, "seed of every random choice")->capture_default_str();
  cmd->add_option("--out", job->out_dir, "output folder")->capture_default_str();
  cmd->add_flag("--quiet", job->quiet, "no progress lines");
  cmd->callback([job, policy, weights, perception] {
    perception->apply(job->episode.pipeline);
    job->episode.policy = infer::parse_policy(*policy);
    job->weights_dir = weights->empty() ? infer::default_weights_dir() : std::filesystem::path(*weights);
    infer::run_infer_job(*job);
    std::printf("wrote %s/model.urdf, meshes/, steps.json, result.png\n", job->out_dir.string().c_str());
  });
}

}  // namespace sfa
