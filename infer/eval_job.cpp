#include "infer/eval_job.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "datagen/episodes/object_sources.h"
#include "infer/default_config.h"
#include "infer/episode.h"
#include "infer/eval_report.h"
#include "infer/heuristic_perception.h"
#include "infer/inference_nets.h"
#include "infer/metrics.h"
#include "infer/score_json.h"
#include "core/text_file.h"

namespace sfa::infer {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// A file-name-safe object name: letters, digits, '-', '_' and '.' kept, everything else '_'.
std::string safe_name(const std::string& id) {
  std::string out = id;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return out.empty() ? "object" : out;
}

// The episode settings of one method (docs/eval.md "Methods"); the perception is made by make_perception.
EpisodeOptions options_for(const std::string& method, const EpisodeOptions& base) {
  EpisodeOptions o = base;
  o.policy = method == "gt-act" ? ActionPolicy::Oracle : method == "random-act" ? ActionPolicy::Random
                                                                                 : ActionPolicy::Learned;
  if (method == "no-history") {
    o.pipeline.policy.zero_history = true;
    o.pipeline.perception.zero_history = true;
  }
  if (method == "no-memory") o.pipeline.policy.push_memory = false;  // sfa with the paper's memoryless policy
  if (method == "point-memory") {  // sfa with the policy of 2026-12-15: point memory, the single best point
    o.pipeline.policy.rod_hold = o.pipeline.policy.rod_push = false;
    o.pipeline.policy.face_memory = false;
    o.pipeline.policy.direction_memory_radius = 0;
    o.pipeline.policy.score_radius = 0;
    o.pipeline.policy.direction_discount = 1;
    o.pipeline.policy.known_part_push = KnownPartPush::Net;
  }
  if (method == "no-discount") o.pipeline.policy.direction_discount = 1;  // sfa without the direction discount
  if (method == "net-push") o.pipeline.policy.known_part_push = KnownPartPush::Net;  // sfa before 2026-12-25
  if (method == "normal-push") o.pipeline.policy.push_direction = PushDirection::Normal;
  if (method == "flow-push") o.pipeline.policy.push_direction = PushDirection::Flow;
  if (method == "gt-hold") o.oracle_hold = true;  // a diagnostic: sfa's push with a GT base hold
  if (method == "far-hold") o.pipeline.policy.hold_rule = HoldRule::Far;
  if (method == "draw-hold") o.pipeline.policy.hold_rule = HoldRule::Draw;
  if (method == "no-rods") o.pipeline.policy.rod_hold = o.pipeline.policy.rod_push = false;  // sfa before 2026-12-25 (ninth session)
  if (method == "no-rod-push") o.pipeline.policy.rod_push = false;  // the rod hold alone
  return o;
}

std::unique_ptr<Perception> make_perception(const std::string& method, const InferenceNets& nets) {
  if (method == "heuristic") return std::make_unique<HeuristicPerception>(nets.grid());
  return nullptr;  // the learned one
}

std::string job_text(const EvalJob& job) {
  std::ostringstream s;
  // Not the count: object i is the same for every count, so a larger --count extends a finished run.
  s << "objects: " << job.objects << "\nseed: " << job.seed << "\nsteps: " << job.steps
    << "\nweights: " << job.weights_dir.string() << "\ndatagen_config: " << job.datagen_config.string()
    << "\njoint_readout: " << joint_readout_name(job.joint_readout)
    << "\nmoved_part: " << moved_part_name(job.moved_part) << "\nhistory_update: " << job.history_update
    << "\nsame_hinge: " << same_hinge_name(job.merge_same_hinge)
    << "\njoint_fusion: " << joint_fusion_name(job.consensus_joint) << "\n";
  return s.str();
}

}  // namespace

const std::vector<std::string>& eval_method_names() {
  static const std::vector<std::string> names = {"sfa", "gt-act", "random-act", "no-history", "heuristic",
                                                 "no-memory", "point-memory", "no-discount", "net-push", "normal-push", "flow-push", "gt-hold",
                                                 "far-hold", "draw-hold", "no-rods", "no-rod-push"};
  return names;
}

const std::vector<std::string>& eval_default_methods() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const std::string& m : eval_method_names())
      if (m == "sfa" || m == "gt-act" || m == "random-act" || m == "no-history" || m == "heuristic")
        v.push_back(m);  // the variants of sfa's own policy are asked for by name
    return v;
  }();
  return names;
}

std::vector<std::string> parse_eval_methods(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto& known = eval_method_names();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("--methods: unknown method '" + name + "' (known: " + list + ")");
    }
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw std::invalid_argument("--methods: '" + name + "' given twice");
    out.push_back(name);
  }
  if (out.empty()) throw std::invalid_argument("--methods: no method given");
  return out;
}

EvalSummary run_eval_job(const EvalJob& job) {
  const std::vector<std::string> methods = job.methods.empty() ? eval_default_methods() : job.methods;
  // Unseen instances of the training categories: the test seed range, disjoint from training and validation.
  const std::vector<datagen::EpisodeSource> sources =
      datagen::plan_episode_sources(job.objects, job.count, job.seed, "test");
  const InferenceNets first_nets = load_inference_nets(job.weights_dir);
  EpisodeOptions base;
  apply_datagen_config(job.datagen_config.empty() ? default_datagen_config()
                                                  : datagen::load_datagen_config(job.datagen_config),
                       base);
  base.steps = job.steps;
  base.quiet = true;
  base.pipeline.perception.joint_readout = job.joint_readout;
  base.pipeline.perception.moved_part = job.moved_part;
  set_history_update(base.pipeline.perception, job.history_update);
  base.pipeline.merge_same_hinge = job.merge_same_hinge;
  base.pipeline.consensus_joint = job.consensus_joint;

  fs::create_directories(job.out_dir);
  const fs::path job_file = job.out_dir / "job.json";
  const std::string settings = job_text(job);
  if (fs::exists(job_file)) {
    if (core::read_text(job_file) != settings)
      throw std::runtime_error(job_file.string() + ": this folder holds an eval run with other settings (" +
                               core::read_text(job_file) + "); use another --out or the same options");
  } else {
    core::write_text_atomic(job_file, settings);
  }
  for (const std::string& m : methods) fs::create_directories(job.out_dir / "results" / m);

  // Objects first (procedural ones are generated once into <out>/objects), then every (object, method) pair.
  std::vector<datagen::ArticulatedObject> objects(sources.size());
  for (size_t i = 0; i < sources.size(); ++i) objects[i] = datagen::materialize_object(sources[i], job.out_dir / "objects");
  struct Pair {
    size_t object;
    std::string method;
    fs::path result, failed;
  };
  std::vector<Pair> pairs;
  for (size_t i = 0; i < sources.size(); ++i) {
    char prefix[32];
    std::snprintf(prefix, sizeof prefix, "%04zu_", sources[i].index);
    const std::string stem = prefix + safe_name(objects[i].id);
    for (const std::string& m : methods)
      pairs.push_back({i, m, job.out_dir / "results" / m / (stem + ".json"), job.out_dir / "results" / m / (stem + ".failed")});
  }
  EvalSummary summary;
  summary.pairs = pairs.size();
  std::vector<size_t> pending;
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (fs::exists(pairs[k].result) || fs::exists(pairs[k].failed)) ++summary.resumed;
    else pending.push_back(k);
  }

  const int threads = std::max(1, std::min<int>(job.threads > 0 ? job.threads : omp_get_max_threads(),
                                                 static_cast<int>(std::max<size_t>(pending.size(), 1))));
  // One copy of the nets per thread: a forward pass keeps per-module state.
  std::vector<InferenceNets> nets(threads, first_nets);
  for (int t = 1; t < threads; ++t) nets[t] = load_inference_nets(job.weights_dir);
  if (job.progress)
    std::fprintf(stderr, "eval: %zu objects x %zu methods, %zu finished before, %d thread%s\n", sources.size(),
                 methods.size(), summary.resumed, threads, threads == 1 ? "" : "s");
  const auto start = Clock::now();
  size_t done = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (size_t k = 0; k < pending.size(); ++k) {
    const Pair& p = pairs[pending[k]];
    const datagen::ArticulatedObject& obj = objects[p.object];
    std::string error, line;
    try {
      EpisodeOptions o = options_for(p.method, base);
      o.seed = sources[p.object].episode_seed;  // the same initial state and randomness for every method
      const InferenceNets& n = nets[omp_get_thread_num()];
      EpisodeResult r = run_episode(obj, n, o, make_perception(p.method, n));
      EpisodeScore s = score_episode(r);
      s.method = p.method;
      write_score_json(p.result, s);
      char buf[256];
      std::snprintf(buf, sizeof buf, "IoU %.3f  optimal %.2f  %.1f s", s.mean_part_iou, s.optimal_action_ratio,
                    s.seconds_total);
      line = buf;
    } catch (const std::exception& e) {
      error = e.what();
    }
#pragma omp critical(sfa_eval_progress)
    {
      ++done;
      if (!error.empty()) {
        try {
          core::write_text_atomic(p.failed, error + "\n");
        } catch (const std::exception&) {
        }
        std::fprintf(stderr, "eval: [%zu/%zu] %s %s (%s) failed: %s\n", summary.resumed + done, pairs.size(),
                     p.method.c_str(), obj.id.c_str(), obj.category.c_str(), error.c_str());
      } else if (job.progress) {
        std::fprintf(stderr, "eval: [%zu/%zu] %-10s %s (%s): %s\n", summary.resumed + done, pairs.size(),
                     p.method.c_str(), obj.id.c_str(), obj.category.c_str(), line.c_str());
      }
      std::fflush(stderr);
    }
  }
  summary.computed = pending.size();
  summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();

  // The report from every result file, in plan order (independent of which run computed what).
  std::vector<EpisodeScore> scores;
  ReportContext context{job.command_line, methods, {}};
  for (const Pair& p : pairs) {
    if (fs::exists(p.result)) {
      scores.push_back(read_score_json(p.result));
    } else {
      ++summary.failed;
      std::string why = fs::exists(p.failed) ? core::read_text(p.failed) : "no result";
      while (!why.empty() && why.back() == '\n') why.pop_back();
      context.failed.push_back(p.method + " " + objects[p.object].id + ": " + why);
    }
  }
  write_report(job.out_dir, scores, context);
  return summary;
}

}  // namespace sfa::infer
