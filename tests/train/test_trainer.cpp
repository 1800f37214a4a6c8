// The trainers end to end on a tiny synthetic dataset: strict config validation, determinism (same seed = same
// losses), resume after an interruption = no interruption, the loss falls, the run folder's files, and the
// `sfa train` command's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include "models/model_io.h"
#include "synthetic_dataset.h"
#include "train/run_log.h"
#include "train/train_config.h"
#include "train/trainer.h"
#include "tests/common/helpers.h"

using namespace sfa;
using namespace sfa::train;
namespace fs = std::filesystem;
using sfa::testing::error_of;

namespace {

class TrainerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("sfa_test_train_" + std::to_string(getpid()));
    fs::create_directories(root_);
    synthetic::SyntheticSpec spec;
    spec.resolution = 32;  // read at v = 16 by the tiny nets: exercises the reader's downsampling
    synthetic::write_synthetic_dataset((root_ / "train.h5").string(), spec);
    spec.episodes = 2;
    spec.seed = 7;
    synthetic::write_synthetic_dataset((root_ / "val.h5").string(), spec);
    std::ofstream((root_ / "tiny.yaml").string()) << synthetic::tiny_model_preset(16);
  }
  // SFA_TEST_KEEP=1 keeps the run folders (e.g. to look at curves.png).
  static void TearDownTestSuite() {
    if (!std::getenv("SFA_TEST_KEEP")) fs::remove_all(root_);
  }

  static std::string write_config(const std::string& name, const std::string& body) {
    const std::string path = (root_ / name).string();
    std::ofstream(path) << body;
    return path;
  }
  static std::string config_text(const std::string& task, const std::string& extra = "") {
    return "task: " + task +
           "\nmodel: tiny.yaml\nseed: 3\nepochs: 2\nbatch_size: 2\nprefetch: 2\ncheckpoint_every: 2\n"
           "optimizer:\n  kind: adamw\n  lr: 0.003\n  weight_decay: 0.0\n  grad_clip: 5.0\n"
           "schedule:\n  kind: cosine\n  min_lr: 0.0001\n"
           "augment:\n  rotate_z: true\n  jitter: 0.002\n  color_jitter: 0.05\n" +
           extra;
  }
  static TrainOptions options(Task task, const std::string& config, const std::string& out) {
    TrainOptions o;
    o.task = task;
    o.config_path = config;
    o.data_path = (root_ / "train.h5").string();
    o.val_path = (root_ / "val.h5").string();
    o.out_dir = (root_ / out).string();
    o.progress = false;
    return o;
  }
  static fs::path root_;
};
fs::path TrainerTest::root_;

}  // namespace

TEST_F(TrainerTest, ConfigErrorsNameTheFileAndKey) {
  const std::string unknown = write_config("unknown.yaml", config_text("joint", "joint:\n  typo_weight: 1\n"));
  std::string e = error_of([&] { load_train_config(unknown); });
  EXPECT_NE(e.find(unknown), std::string::npos) << e;
  EXPECT_NE(e.find("joint.typo_weight"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;

  const std::string type = write_config("type.yaml", "task: joint\nmodel: tiny.yaml\nbatch_size: two\n");
  e = error_of([&] { load_train_config(type); });
  EXPECT_NE(e.find("batch_size"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;

  const std::string preset = write_config("preset.yaml", "task: joint\nmodel: nowhere.yaml\n");
  e = error_of([&] { load_train_config(preset); });
  EXPECT_NE(e.find("nowhere.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;

  const std::string other = write_config("other.yaml", config_text("joint", "action:\n  top_k: 5\n"));
  e = error_of([&] { load_train_config(other); });
  EXPECT_NE(e.find("'action'"), std::string::npos) << e;

  e = error_of([&] { load_train_config((root_ / "missing.yaml").string()); });
  EXPECT_NE(e.find("missing.yaml"), std::string::npos) << e;

  const TrainConfig ok = load_train_config(write_config("ok.yaml", config_text("aggregation")));
  EXPECT_EQ(ok.task, Task::Aggregation);
  EXPECT_EQ(ok.batch_size, 2);
  EXPECT_EQ(ok.models.aggregation.grid.resolution, 16);
  EXPECT_DOUBLE_EQ(ok.aggregation.class_weights[0], 0.05);  // default
}

TEST_F(TrainerTest, MissingDataAndTaskMismatchFailBeforeWork) {
  const std::string cfg = write_config("agg.yaml", config_text("aggregation"));
  TrainOptions o = options(Task::Aggregation, cfg, "never");
  o.data_path = (root_ / "absent.h5").string();
  std::string e = error_of([&] { run_training(o); });
  EXPECT_NE(e.find("absent.h5"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(root_ / "never"));
  o = options(Task::Joint, cfg, "never");
  e = error_of([&] { run_training(o); });
  EXPECT_NE(e.find("task"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(root_ / "never"));
}

TEST_F(TrainerTest, SameSeedSameLossesAndResumeEqualsNoInterruption) {
  const std::string cfg = write_config("joint.yaml", config_text("joint"));
  const TrainResult a = run_training(options(Task::Joint, cfg, "joint_a"));
  const TrainResult b = run_training(options(Task::Joint, cfg, "joint_b"));
  // 4 episodes x 2 pairs = 8 samples, batches of 2: 4 steps per epoch, 2 epochs.
  ASSERT_EQ(a.steps, 8);
  ASSERT_EQ(a.step_losses.size(), 8u);
  EXPECT_EQ(a.step_losses, b.step_losses);
  // A different seed gives a different run.
  TrainOptions other = options(Task::Joint, cfg, "joint_seed");
  other.seed = 11;
  other.stop_after_steps = 2;
  EXPECT_NE(run_training(other).step_losses[1], a.step_losses[1]);

  // Interrupted mid-epoch (step 3 of 4), then resumed: the same losses, validation and final weights.
  TrainOptions first = options(Task::Joint, cfg, "joint_c");
  first.stop_after_steps = 3;
  const TrainResult c1 = run_training(first);
  ASSERT_EQ(c1.steps, 3);
  TrainOptions rest = options(Task::Joint, cfg, "joint_c");
  rest.resume = true;
  const TrainResult c2 = run_training(rest);
  EXPECT_EQ(c2.steps, 8);
  std::vector<double> joined = c1.step_losses;
  joined.insert(joined.end(), c2.step_losses.begin(), c2.step_losses.end());
  EXPECT_EQ(joined, a.step_losses);
  ASSERT_FALSE(a.last_validation.empty());
  EXPECT_EQ(c2.last_validation, a.last_validation);
  // The resumed log has every step once and two validations.
  const std::vector<LogRow> rows = RunLog::read((root_ / "joint_c" / kLogFile).string());
  int train_rows = 0, val_rows = 0;
  for (const LogRow& r : rows) (r.split == "train" ? train_rows : val_rows)++;
  EXPECT_EQ(train_rows, 8);
  EXPECT_EQ(val_rows, 2);
  // Without --resume an existing run is not overwritten.
  EXPECT_NE(error_of([&] { run_training(options(Task::Joint, cfg, "joint_a")); }).find("--resume"),
            std::string::npos);
  // Run folder: inference checkpoint, curves, config copy.
  EXPECT_TRUE(fs::is_regular_file(root_ / "joint_a" / kCurvesFile));
  EXPECT_TRUE(fs::is_regular_file(root_ / "joint_a" / kConfigCopyFile));
  auto net = models::load_model_as<models::JointNet>((root_ / "joint_a" / "joint.h5").string());
  EXPECT_EQ(net->config().grid.resolution, 16);
}

TEST_F(TrainerTest, AggregationLossFalls) {
  const std::string cfg = write_config(
      "agg_long.yaml", config_text("aggregation", "aggregation:\n  history_noise: 0.05\n").replace(
                           config_text("aggregation").find("epochs: 2"), 9, "epochs: 6"));
  TrainOptions o = options(Task::Aggregation, cfg, "agg");
  o.export_dir = (root_ / "weights" / "agg_net.h5").string();  // a one-net task may name the file
  const TrainResult r = run_training(o);
  ASSERT_EQ(r.step_losses.size(), 24u);
  const double first = (r.step_losses[0] + r.step_losses[1]) / 2;
  const double last = (r.step_losses[22] + r.step_losses[23]) / 2;
  EXPECT_LT(last, 0.7 * first) << "first " << first << " last " << last;
  EXPECT_NO_THROW(models::load_model_as<models::AggregationNet>((root_ / "weights" / "agg_net.h5").string()));
  double iou = -1;
  for (const auto& [name, value] : r.last_validation)
    if (name == "part_iou") iou = value;
  EXPECT_GT(iou, 0.0);
}

TEST_F(TrainerTest, ActionTrainerRunsAndLogsItsMetrics) {
  std::string text = config_text("action", "action:\n  hold_pos_weight: 1.0\n  top_k: 16\n");
  text.replace(text.find("epochs: 2"), 9, "epochs: 3");
  const std::string cfg = write_config("action.yaml", text);
  TrainOptions file_export = options(Task::Action, cfg, "action_file");
  file_export.export_dir = (root_ / "weights" / "action.h5").string();
  EXPECT_NE(error_of([&] { run_training(file_export); }).find("two nets"), std::string::npos);
  TrainOptions o = options(Task::Action, cfg, "action");
  o.export_dir = (root_ / "action_weights").string();
  const TrainResult r = run_training(o);
  ASSERT_EQ(r.step_losses.size(), 12u);  // 4 episodes x 2 steps, batches of 2, 3 epochs
  EXPECT_LT((r.step_losses[10] + r.step_losses[11]) / 2, (r.step_losses[0] + r.step_losses[1]) / 2);
  std::map<std::string, double> v(r.last_validation.begin(), r.last_validation.end());
  ASSERT_TRUE(v.count("hold_topk_precision"));
  EXPECT_GE(v["hold_topk_precision"], 0.0);
  EXPECT_LE(v["hold_topk_precision"], 1.0);
  ASSERT_TRUE(v.count("push_angle_deg"));
  // The t = 0 figures are over the 2 initial-state samples of the 2 validation episodes: a multiple of 1/2, and
  // the other 2 samples (t = 1) make up the mean over all 4.
  ASSERT_TRUE(v.count("push_on_movable_t0") && v.count("push_angle_canonical_t0_deg"));
  const double t0 = v["push_on_movable_t0"], t1 = 2 * v["push_on_movable"] - t0;
  EXPECT_NEAR(t0 * 2, std::round(t0 * 2), 1e-9);
  EXPECT_NEAR(t1 * 2, std::round(t1 * 2), 1e-9);
  EXPECT_GE(t1, -1e-9);
  EXPECT_LE(t1, 1 + 1e-9);
  EXPECT_TRUE(fs::is_regular_file(root_ / "action" / "hold.h5"));
  EXPECT_TRUE(fs::is_regular_file(root_ / "action" / "push.h5"));
  EXPECT_NO_THROW(models::load_model_as<models::HoldNet>((root_ / "action_weights" / "hold.h5").string()));
  EXPECT_NO_THROW(models::load_model_as<models::PushNet>((root_ / "action_weights" / "push.h5").string()));
}

TEST_F(TrainerTest, CommandReportsBadInput) {
  const std::string cmd = std::string(SFA_BINARY) + " train joint --config " + (root_ / "nope.yaml").string() +
                          " --data x.h5 --val y.h5 --out " + (root_ / "cli").string() + " 2>" +
                          (root_ / "cli_err.txt").string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  std::ifstream in(root_ / "cli_err.txt");
  const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(err.find("nope.yaml"), std::string::npos) << err;
}
