// A whole `sfa eval` run (docs/eval.md): every object × every method through the simulated episode of `sfa infer`
// (infer/episode.h), scored (infer/metrics.h), one result file per object and method, then the report.
//   <out>/job.json                          the run's parameters but the count; a resume with other ones is refused
//   <out>/results/<method>/<NNNN>_<object>.json   one finished (object, method), written atomically
//   <out>/results/<method>/<NNNN>_<object>.failed the error of one that failed (reported, not retried)
//   <out>/objects/                          procedural objects generated for the run
//   <out>/report.md, report.csv, iou_steps.png   rebuilt from every result file at the end
// Running the same command again skips the finished pairs; a larger --count extends the run (object i does not
// depend on the count). Objects run in parallel (OpenMP threads, one
// episode per thread, each with its own copy of the nets); every episode's randomness comes from its object's
// seed, so the scores do not depend on the thread count or on interruptions (timings do).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "infer/learned_perception.h"
#include "infer/pipeline.h"

namespace sfa::infer {

// The methods of docs/eval.md, in report order.
const std::vector<std::string>& eval_method_names();  // sfa, gt-act, random-act, no-history, heuristic, no-memory
const std::vector<std::string>& eval_default_methods();  // all but no-memory (what an empty --methods runs)
// Splits "a,b" into method names; throws std::invalid_argument naming an unknown one or a repeat.
std::vector<std::string> parse_eval_methods(const std::string& list);

struct EvalJob {
  std::string objects;                   // procedural:train | procedural:unseen | procedural:all | DIR
  size_t count = 0;                      // objects (0: one per object of a DIR)
  std::filesystem::path weights_dir;     // hold.h5 push.h5 aggregation.h5 joint.h5
  std::filesystem::path datagen_config;  // observation settings; empty = the embedded cpu-small preset
  std::filesystem::path out_dir = "eval";
  int steps = 5;                         // T
  uint64_t seed = 0;
  std::vector<std::string> methods;      // empty = all
  JointReadout joint_readout = LearnedPerceptionConfig{}.joint_readout;  // of the learned perception's methods
  MovedPart moved_part = LearnedPerceptionConfig{}.moved_part;
  std::string history_update = history_update_name(LearnedPerceptionConfig{});  // net | carry | geometric
  bool merge_same_hinge = PipelineConfig{}.merge_same_hinge;  // --same-hinge merge | split
  bool consensus_joint = PipelineConfig{}.consensus_joint;    // --joint-fusion consensus | median
  int threads = 0;                       // 0: OpenMP default
  bool progress = true;
  std::string command_line;              // printed into the report
};

struct EvalSummary {
  size_t pairs = 0;       // objects × methods planned
  size_t computed = 0;    // run by this call
  size_t resumed = 0;     // found finished
  size_t failed = 0;      // with an error (this run or before)
  double seconds = 0;
};

// Throws std::runtime_error on bad weights / objects / config, or an <out> holding a run with other parameters.
EvalSummary run_eval_job(const EvalJob& job);

}  // namespace sfa::infer
