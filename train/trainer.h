// The training loop of `sfa train action|aggregation|joint` (train/README.md):
//  1. everything is validated before any work: the config (strict), the model preset, the dataset files (opened,
//     versions and shapes checked, grid and resolution matched to the nets), the run folder;
//  2. per epoch: the samples in the seed's order, batches from a background loader thread, forward, loss,
//     backward, gradient clipping, optimizer step; a progress bar on stderr, one CSV row per step;
//  3. after every epoch: validation loss and task metrics (CSV row), `curves.png` redrawn, a checkpoint;
//     a checkpoint also every `checkpoint_every` steps. Checkpoints are HDF5 (nn/checkpoint.h), atomic, and hold
//     the nets, the optimizer state, the step and the training config; --resume continues from the last one and
//     gives the losses an uninterrupted run would (the data order and augmentation are functions of seed, epoch
//     and position, not of a generator's state);
//  4. at the end: `<net>.h5` inference checkpoints (model config + weights) in the run folder and, with an export
//     folder, there too.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "train/train_config.h"

namespace sfa::train {

struct TrainOptions {
  Task task = Task::Action;
  std::string config_path;
  std::string data_path, val_path;
  std::string out_dir;
  std::optional<uint64_t> seed;  // overrides the config's seed
  bool resume = false;
  std::string export_dir;        // empty = no export; a folder (<net>.h5 each) or, one-net tasks, a .h5 file
  int64_t stop_after_steps = 0;  // > 0: stop (with a checkpoint) once this many steps are done in total
  bool progress = true;          // progress bar on stderr
};

struct TrainResult {
  int64_t steps = 0;                 // optimizer steps done in total (resumed ones included)
  std::vector<double> step_losses;   // total loss of each step run by this call
  std::vector<std::pair<std::string, double>> last_validation;  // means of the last validation, if any
  std::vector<std::string> exported;  // inference checkpoints written
};

TrainResult run_training(const TrainOptions& options);

// File names inside the run folder.
inline constexpr const char* kCheckpointFile = "checkpoint.h5";
inline constexpr const char* kLogFile = "log.csv";
inline constexpr const char* kCurvesFile = "curves.png";
inline constexpr const char* kConfigCopyFile = "config.yaml";

// Renders `runs/<name>/log.csv` as the curves PNG (train and val loss, every loss part, every val metric).
void write_curves(const std::string& log_path, const std::string& png_path, const std::vector<std::string>& losses,
                  const std::vector<std::string>& metrics);

}  // namespace sfa::train
