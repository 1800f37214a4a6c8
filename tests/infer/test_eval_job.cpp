// `sfa eval` end to end with tiny nets: two objects, every table written, the same scores for 1 and 2 threads,
// and a run killed half-way resumes without recomputing the finished objects.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/text_file.h"
#include "infer/eval_job.h"
#include "infer/score_json.h"
#include "tests/infer/tiny_weights.h"
#include "tests/common/helpers.h"

using namespace sfa::infer;
namespace fs = std::filesystem;

namespace {

// Every result file below `dir`, by path, with its timing zeroed (the only field that depends on the run).
std::map<std::string, std::string> results(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir / "results")) {
    if (e.path().extension() != ".json") continue;
    EpisodeScore s = read_score_json(e.path());
    s.seconds_total = 0;
    out[fs::relative(e.path(), dir).string()] = score_to_json(s);
  }
  return out;
}

EvalJob tiny_job(const fs::path& dir, const fs::path& weights) {
  EvalJob job;
  job.objects = "procedural:unseen";
  job.count = 2;
  job.weights_dir = weights;
  job.out_dir = dir;
  job.steps = 2;
  job.seed = 3;
  job.methods = {"sfa", "heuristic"};
  job.progress = false;
  job.command_line = "sfa eval --objects procedural:unseen --count 2";
  return job;
}

}  // namespace

TEST(EvalJob, MethodNames) {
  EXPECT_EQ(parse_eval_methods("heuristic,sfa"), (std::vector<std::string>{"heuristic", "sfa"}));
  EXPECT_THROW(parse_eval_methods("sfa,oracle"), std::invalid_argument);
  EXPECT_THROW(parse_eval_methods("sfa,sfa"), std::invalid_argument);
}

TEST(EvalJob, TwoObjectsWriteEveryTableAndDoNotDependOnThreads) {
  const fs::path root = sfa::testing::fresh_temp_dir("eval", "tables");
  const fs::path weights = sfa::infer::testing::write_tiny_weights(root / "weights");
  EvalJob job = tiny_job(root / "two", weights);
  job.threads = 2;
  const EvalSummary s = run_eval_job(job);
  EXPECT_EQ(s.pairs, 4u);
  EXPECT_EQ(s.computed, 4u);
  EXPECT_EQ(s.failed, 0u);
  const std::string md = sfa::core::read_text(job.out_dir / "report.md");
  EXPECT_NE(md.find("Command: `sfa eval --objects procedural:unseen --count 2`"), std::string::npos);
  for (const char* title : {"## Optimal action ratio", "## Part IoU", "## Joint type accuracy",
                            "## Revolute axis angle error", "## Chamfer distance", "## Part IoU w.r.t. steps"})
    EXPECT_NE(md.find(title), std::string::npos) << title;
  EXPECT_NE(md.find("| unseen | *mean* |"), std::string::npos);
  EXPECT_NE(sfa::core::read_text(job.out_dir / "report.csv").find("optimal_action_ratio,unseen,mean,heuristic,"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(job.out_dir / "iou_steps.png"));
  const auto two = results(job.out_dir);
  ASSERT_EQ(two.size(), 4u);
  // One thread: the same scores, byte for byte.
  EvalJob one = tiny_job(root / "one", weights);
  one.threads = 1;
  run_eval_job(one);
  EXPECT_EQ(results(one.out_dir), two);
  // Other settings in the same folder are refused, naming the file.
  EvalJob other = job;
  other.seed = 4;
  try {
    run_eval_job(other);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("job.json: this folder holds an eval run with other settings"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(root);
}

TEST(EvalJob, KilledRunResumesWithoutRecomputingFinishedObjects) {
  const fs::path root = sfa::testing::fresh_temp_dir("eval", "resume");
  const fs::path weights = sfa::infer::testing::write_tiny_weights(root / "weights");
  const fs::path out = root / "eval";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child: `sfa eval` one pair at a time, killed below
    const std::string w = weights.string(), o = out.string();
    execl(SFA_BINARY, SFA_BINARY, "eval", "--objects", "procedural:unseen", "--count", "2", "--weights", w.c_str(),
          "--steps", "2", "--seed", "3", "--out", o.c_str(), "--methods", "sfa,heuristic", "--threads", "1",
          "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it as soon as the first result is on disk.
  fs::path first;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (first.empty() && std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(out / "results"))
      for (const auto& e : fs::recursive_directory_iterator(out / "results"))
        if (e.path().extension() == ".json") first = e.path();
    if (first.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_FALSE(first.empty()) << "no result within the deadline";
  const std::string before = sfa::core::read_text(first);
  const auto mtime = fs::last_write_time(first);
  size_t on_disk = 0;
  for (const auto& e : fs::recursive_directory_iterator(out / "results")) on_disk += e.path().extension() == ".json";

  // The same command again (in-process, the same settings): only the missing pairs run.
  EvalJob job = tiny_job(out, weights);
  job.threads = 1;
  job.command_line = "";
  const EvalSummary s = run_eval_job(job);
  EXPECT_EQ(s.resumed, on_disk);
  EXPECT_EQ(s.computed, 4u - on_disk);
  EXPECT_EQ(sfa::core::read_text(first), before);
  EXPECT_EQ(fs::last_write_time(first), mtime);
  EXPECT_EQ(results(out).size(), 4u);
  EXPECT_TRUE(fs::is_regular_file(out / "report.md"));
  fs::remove_all(root);
}
