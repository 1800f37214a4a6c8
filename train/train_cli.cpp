// `sfa train action|aggregation|joint`: see train/README.md.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "train/train_cli.h"
#include "train/trainer.h"

namespace sfa {

void add_train_command(CLI::App& app) {
  CLI::App* train = app.add_subcommand("train", "Train the SfA nets: action (hold + push), aggregation, joint");
  train->require_subcommand(1);
  for (train::Task task : {train::Task::Action, train::Task::Aggregation, train::Task::Joint}) {
    const std::string name = train::task_name(task);
    const char* what = task == train::Task::Action        ? "hold and push nets (Point Transformers)"
                       : task == train::Task::Aggregation ? "part aggregation net (3D U-Net)"
                                                          : "joint estimation net (3D U-Net)";
    CLI::App* sub = train->add_subcommand(name, std::string("Train the ") + what);
    auto opts = std::make_shared<train::TrainOptions>();
    auto seed = std::make_shared<int64_t>(-1);
    auto quiet = std::make_shared<bool>(false);
    opts->task = task;
    sub->add_option("--config", opts->config_path, "Training config YAML (configs/train/" + name + "-cpu-small.yaml)")
        ->required();
    sub->add_option("--data", opts->data_path, "Training dataset (HDF5, from sfa datagen)")->required();
    sub->add_option("--val", opts->val_path, "Validation dataset (HDF5)")->required();
    sub->add_option("--out", opts->out_dir, "Run folder: checkpoint, log.csv, curves.png, <net>.h5")->required();
    sub->add_option("--seed", *seed, "Seed (overrides the config's seed)")->check(CLI::NonNegativeNumber);
    sub->add_flag("--resume", opts->resume, "Continue from the run folder's last checkpoint");
    sub->add_option("--export", opts->export_dir, "Also write the inference checkpoints: a folder gets <net>.h5 per net; for aggregation/joint a .h5 path is the file");
    sub->add_option("--stop-after", opts->stop_after_steps,
                    "Stop after this many steps in total, with a checkpoint (continue with --resume)")
        ->check(CLI::NonNegativeNumber);
    sub->add_flag("--quiet", *quiet, "No progress bar");
    sub->callback([opts, seed, quiet] {
      train::TrainOptions o = *opts;
      if (*seed >= 0) o.seed = static_cast<uint64_t>(*seed);
      o.progress = !*quiet;
      const train::TrainResult r = train::run_training(o);
      for (const std::string& p : r.exported) std::printf("wrote %s\n", p.c_str());
    });
  }
}

}  // namespace sfa
