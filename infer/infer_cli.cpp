// `sfa infer`: run the interaction–perception loop on one object (simulated) or on recorded clouds, and write the
// articulated model (docs/infer.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "infer/commands.h"
#include "infer/default_config.h"
#include "infer/infer_job.h"

namespace sfa {

void add_infer_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "infer",
      "Interact with an object (hold + push in the Bullet simulation), aggregate its parts, estimate its joints and "
      "write the articulated model: model.urdf, meshes/, steps.json, result.png");
  auto job = std::make_shared<infer::InferJob>();
  auto policy = std::make_shared<std::string>("learned");
  auto weights = std::make_shared<std::string>();
  const infer::LearnedPerceptionConfig defaults;
  auto readout = std::make_shared<std::string>(infer::joint_readout_name(defaults.joint_readout));
  auto moved_part = std::make_shared<std::string>(infer::moved_part_name(defaults.moved_part));
  auto history = std::make_shared<std::string>(infer::history_update_name(defaults));
  auto same_hinge = std::make_shared<std::string>(infer::same_hinge_name(infer::PipelineConfig{}.merge_same_hinge));
  auto fusion = std::make_shared<std::string>(infer::joint_fusion_name(infer::PipelineConfig{}.consensus_joint));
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
  cmd->add_option("--joint-readout", *readout,
                  "net (the paper: JointNet read back over the moved part) | geometric (the moved surface's rigid "
                  "motion) | hybrid (the net's type, the motion's axis) | fit (hybrid, or the net's hinge where its motion "
                  "explains the change better; docs/infer.md)")
      ->capture_default_str();
  cmd->add_option("--moved-part", *moved_part,
                  "which part moved: net (the aggregation net's label, the paper) | vacated (a new label when the "
                  "net's part stayed) | carried (first the known part that left, then vacated; docs/infer.md)")
      ->capture_default_str();
  cmd->add_option("--history-update", *history,
                  "how H_t is made: net (the aggregation net's output every step, the paper) | geometric (H_{t-1} "
                  "kept when nothing moved, the moved part's voxels carried along its joint; docs/infer.md)")
      ->capture_default_str();
  cmd->add_option("--same-hinge", *same_hinge,
                  "a new part turning about a known part's hinge and touching it: merge (it is that part moved "
                  "again) | split (a part of its own, the paper; docs/infer.md)")
      ->capture_default_str();
  cmd->add_option("--joint-fusion", *fusion,
                  "a part's final joint: consensus (the step reading that explains all its moves best) | median "
                  "(of the step readings, the paper; docs/infer.md)")
      ->capture_default_str();
  cmd->add_option("--seed", job->episode.seed, "seed of every random choice")->capture_default_str();
  cmd->add_option("--out", job->out_dir, "output folder")->capture_default_str();
  cmd->add_flag("--quiet", job->quiet, "no progress lines");
  cmd->callback([job, policy, weights, readout, moved_part, history, same_hinge, fusion] {
    job->episode.pipeline.merge_same_hinge = infer::parse_same_hinge(*same_hinge);
    job->episode.pipeline.consensus_joint = infer::parse_joint_fusion(*fusion);
    job->episode.policy = infer::parse_policy(*policy);
    job->episode.pipeline.perception.joint_readout = infer::parse_joint_readout(*readout);
    job->episode.pipeline.perception.moved_part = infer::parse_moved_part(*moved_part);
    infer::set_history_update(job->episode.pipeline.perception, *history);
    job->weights_dir = weights->empty() ? infer::default_weights_dir() : std::filesystem::path(*weights);
    infer::run_infer_job(*job);
    std::printf("wrote %s/model.urdf, meshes/, steps.json, result.png\n", job->out_dir.string().c_str());
  });
}

}  // namespace sfa
