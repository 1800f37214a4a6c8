// `sfa eval`: the paper's evaluation over many objects and methods, resumable, with the report (docs/eval.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <sstream>

#include "infer/commands.h"
#include "datagen/cli/whole_number_range.h"
#include "infer/default_config.h"
#include "infer/eval_job.h"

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
  auto readout = std::make_shared<std::string>(infer::joint_readout_name(job->joint_readout));
  auto moved_part = std::make_shared<std::string>(infer::moved_part_name(job->moved_part));
  auto history = std::make_shared<std::string>(job->history_update);
  auto same_hinge = std::make_shared<std::string>(infer::same_hinge_name(job->merge_same_hinge));
  auto fusion = std::make_shared<std::string>(infer::joint_fusion_name(job->consensus_joint));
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
                  "comma-separated subset of sfa,gt-act,random-act,no-history,heuristic,no-memory,point-memory,normal-push,"
                  "flow-push,gt-hold,far-hold,draw-hold (variants of sfa's policy, not in the default set: no-memory = "
                  "without the push memory, the paper's; point-memory = the point memory alone, no face or direction "
                  "memory, no score smoothing (docs/infer.md); normal-push / flow-push = push along the surface normal / "
                  "the predicted flow; far-hold / draw-hold = hold the top-k candidate farthest from the push / a uniform draw of them; gt-hold = a "
                  "diagnostic: hold a random base point, push with the learned net)")
      ->capture_default_str();
  cmd->add_option("--joint-readout", *readout,
                  "joint read-out of the learned perception: net | geometric | hybrid | fit (docs/infer.md)")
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
  cmd->add_option("--threads", job->threads, "objects evaluated in parallel (0: OpenMP default)")
      ->capture_default_str()
      ->check(whole_number_range(0, 1024));
  cmd->add_flag("--quiet", [job](int64_t) { job->progress = false; }, "no progress lines");
  cmd->callback([job, weights, methods, readout, moved_part, history, same_hinge, fusion] {
    job->merge_same_hinge = infer::parse_same_hinge(*same_hinge);
    job->consensus_joint = infer::parse_joint_fusion(*fusion);
    job->methods = infer::parse_eval_methods(*methods);
    job->joint_readout = infer::parse_joint_readout(*readout);
    job->moved_part = infer::parse_moved_part(*moved_part);
    infer::LearnedPerceptionConfig check;
    infer::set_history_update(check, *history);  // throws on an unknown name
    job->history_update = *history;
    job->weights_dir = weights->empty() ? infer::default_weights_dir() : std::filesystem::path(*weights);
    std::ostringstream line;  // the options as they took effect, for the report
    line << "sfa eval --objects " << job->objects << " --count " << job->count << " --weights "
         << job->weights_dir.string() << " --steps " << job->steps << " --seed " << job->seed << " --out "
         << job->out_dir.string() << " --methods " << *methods << " --threads " << job->threads
         << " --joint-readout " << *readout << " --moved-part " << *moved_part << " --history-update " << *history
         << " --same-hinge " << *same_hinge << " --joint-fusion " << *fusion;
    if (!job->datagen_config.empty()) line << " --datagen-config " << job->datagen_config.string();
    job->command_line = line.str();
    const infer::EvalSummary s = infer::run_eval_job(*job);
    std::printf("eval: %zu pairs (%zu computed in %.1f s, %zu resumed, %zu failed); wrote %s/report.md, report.csv, "
                "iou_steps.png\n",
                s.pairs, s.computed, s.seconds, s.resumed, s.failed, job->out_dir.string().c_str());
  });
}

}  // namespace sfa
