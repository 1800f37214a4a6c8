// A learning outcome, not only a metric in range: the aggregation net, trained on four samples (two synthetic
// episodes x two steps, no augmentation, no history noise) and validated on the same four, learns them. The
// thresholds are set from a measured run with margin (figures in the test's comments); a trainer that stops
// applying its gradients, mislabels targets or validates something else fails them.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "synthetic_dataset.h"
#include "tests/common/helpers.h"
#include "train/run_log.h"
#include "train/trainer.h"

namespace sfa::train {
namespace {

namespace fs = std::filesystem;

std::map<std::string, double> validation_of_epoch(const std::vector<LogRow>& rows, int64_t epoch) {
  for (const LogRow& r : rows)
    if (r.split == "val" && r.epoch == epoch) return r.values;
  return {};
}

TEST(Overfit, AggregationNetLearnsFourSamples) {
  const fs::path dir = sfa::testing::fresh_temp_dir("train", "overfit");
  synthetic::SyntheticSpec spec;
  spec.episodes = 2;
  spec.num_steps = 2;
  spec.resolution = 16;
  const std::string data = (dir / "four.h5").string();
  synthetic::write_synthetic_dataset(data, spec);
  std::ofstream(dir / "tiny.yaml") << synthetic::tiny_model_preset(16);
  std::ofstream(dir / "overfit.yaml")
      << "task: aggregation\nmodel: tiny.yaml\nseed: 5\nepochs: 60\nbatch_size: 2\nprefetch: 1\n"
         "checkpoint_every: 1000\n"
         "optimizer:\n  kind: adam\n  lr: 0.01\n  weight_decay: 0.0\n  grad_clip: 0.0\n"
         "schedule:\n  kind: constant\n"
         "augment:\n  rotate_z: false\n  jitter: 0.0\n  color_jitter: 0.0\n"
         "aggregation:\n  history_noise: 0.0\n";
  TrainOptions o;
  o.task = Task::Aggregation;
  o.config_path = (dir / "overfit.yaml").string();
  o.data_path = data;
  o.val_path = data;  // validated on the training samples: this measures fitting, not generalisation
  o.out_dir = (dir / "run").string();
  o.progress = false;
  const TrainResult r = run_training(o);
  ASSERT_EQ(r.step_losses.size(), 120u);  // 4 samples, batches of 2, 60 epochs

  const std::vector<LogRow> rows = RunLog::read((dir / "run" / kLogFile).string());
  const std::map<std::string, double> first = validation_of_epoch(rows, 0), last = validation_of_epoch(rows, 59);
  ASSERT_TRUE(first.count("part_iou") && last.count("part_iou"));
  const double loss_start = (r.step_losses[0] + r.step_losses[1]) / 2;
  const double loss_end = (r.step_losses[118] + r.step_losses[119]) / 2;
  std::printf("overfit: loss %.4f -> %.4f (x%.1f), part_iou %.3f -> %.3f, moved_part_iou %.3f -> %.3f\n",
              loss_start, loss_end, loss_start / loss_end, first.at("part_iou"), last.at("part_iou"),
              first.count("moved_part_iou") ? first.at("moved_part_iou") : -1.0,
              last.count("moved_part_iou") ? last.at("moved_part_iou") : -1.0);
  // Measured (seed 5): loss 1.883 -> 0.0119 (x159); part_iou (mean IoU over the labels present) 0.010 after the
  // first epoch -> 0.947 after the last, moved_part_iou (labels >= 2) 0.000 -> 0.925, base_iou 0.019 -> 0.969.
  EXPECT_LT(first.at("part_iou"), 0.1);
  EXPECT_LT(loss_end, loss_start / 50);
  EXPECT_GT(last.at("part_iou"), 0.9);
  EXPECT_GT(last.at("moved_part_iou"), 0.85);
  if (!std::getenv("SFA_TEST_KEEP")) fs::remove_all(dir);  // SFA_TEST_KEEP=1 keeps the run (curves.png)
}

}  // namespace
}  // namespace sfa::train
