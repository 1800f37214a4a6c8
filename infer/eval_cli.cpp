// `sfa eval`: the paper's evaluation over many objects and methods, resumable, with the report (docs/eval.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <sstream>

#include "infer/commands.h"
#include "datagen/cli/whole_number_range.h"
#include "infer/default_config.h"
#include "infer/eval_job.h"
#include "infer/perception_options.h"

namespace sfa {

void add_eval_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval",
      "Evaluate on many objects: every method (learned, oracle / random actions, no history, the ICP heuristic) "
      "through the simulated loop; per-object results, report.md / report.csv (the paper's tables) and "
      "iou_steps.png");
  auto job = std::make_shared<infer::EvalJob>();
  auto weights = std::make_shared<std::string>();
  auto methods = std::make_shared<std::string>();
  auto perception = std::make_shared<infer::PerceptionOptions>();
  for (const std::string& m : infer::eval_default_methods()) *methods += (methods->empty() ? "" : ",") + m;
  cmd->add_option("--objects", job->objects,
                  "procedural:unseen (the 7 held-out categories) | procedural:train (new instances of the 10 "
                  "training categories) | procedural:all | DIR (PartNet-Mobility-layout folders)")
      ->required();
  cmd->add_option("--count", job->count, "objects (procedural: required; DIR: 0 = each object once)")
      ->capture_default_str()
      ->check(whole_number_range(0, 1e6));
  cmd->add_option("--weights", *weights, "folder with hold.h5 push.h5 aggregation.h5 joint.h5 (default: ./weights, "
                                         "else the shipped weights/)");
  cmd->add_option("--datagen-config", job->datagen_config,
                  "observation settings (cameras, points); default: the embedded cpu-small preset");
  cmd->add_option("--steps", job->steps, "interaction steps T per object")
      ->capture_default_str()
      ->check(whole_number_range(1, 100));
  cmd->add_option("--seed", job->seed, "seed of the objects and of every episode")
      ->capture_default_str()
      ->check(whole_number_range(0, 18446744073709551615.0L));
  cmd->add_option("--out", job->out_dir, "output folder (a rerun resumes it)")->capture_default_str();
  cmd->add_option("--methods", *methods,
                  "comma-separated subset of sfa,gt-act,random-act,no-history,heuristic,no-memory,point-memory,no-discount,"
                  "net-push,normal-push,flow-push,gt-hold,far-hold,draw-hold,no-rods,no-rod-push (variants of sfa's policy, not in the default set: "
                  "no-memory = without the push memory, the paper's; point-memory = the point memory alone, no face or "
                  "direction memory, no direction discount, no score smoothing (docs/infer.md); no-discount = without the "
                  "direction discount; net-push = a push on a part with a joint estimate as the push net says, not along "
                  "the joint; normal-push / flow-push = push along the surface normal / "
                  "the predicted flow; far-hold / draw-hold = hold the top-k candidate farthest from the push / a uniform draw of them; "
                  "no-rods = without the rod hold and rod push, no-rod-push = without the rod push (docs/infer.md); gt-hold = a "
                  "diagnostic: hold a random base point, push with the learned net)")
      ->capture_default_str();
  infer::add_perception_options(*cmd, *perception);
  cmd->add_option("--threads", job->threads, "objects evaluated in parallel (0: OpenMP default)")
      ->capture_default_str()
      ->check(whole_number_range(0, 1024));
  cmd->add_flag("--quiet", [job](int64_t) { job->progress = false; }, "no progress lines");
  cmd->callback([job, weights, methods, perception] {
    infer::PipelineConfig pipeline;
    perception->apply(pipeline);  // throws on an unknown name
    job->joint_readout = pipeline.perception.joint_readout;
    job->moved_part = pipeline.perception.moved_part;
    job->history_update = perception->history_update;
    job->merge_same_hinge = pipeline.merge_same_hinge;
    job->consensus_joint = pipeline.consensus_joint;
    job->methods = infer::parse_eval_methods(*methods);
    job->weights_dir = weights->empty() ? infer::default_weights_dir() : std::filesystem::path(*weights);
    std::ostringstream line;  // the options as they took effect, for the report
    line << "sfa eval --objects " << job->objects << " --count " << job->count << " --weights "
         << job->weights_dir.string() << " --steps " << job->steps << " --seed " << job->seed << " --out "
         << job->out_dir.string() << " --methods " << *methods << " --threads " << job->threads
         << perception->command_line();
    if (!job->datagen_config.empty()) line << " --datagen-config " << job->datagen_config.string();
    job->command_line = line.str();
    const infer::EvalSummary s = infer::run_eval_job(*job);
    std::printf("eval: %zu pairs (%zu computed in %.1f s, %zu resumed, %zu failed); wrote %s/report.md, report.csv, "
                "iou_steps.png\n",
                s.pairs, s.computed, s.seconds, s.resumed, s.failed, job->out_dir.string().c_str());
  });
}

}  // namespace sfa
