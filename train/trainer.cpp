#include "train/trainer.h"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "core/h5_file.h"
#include "datagen/dataset/reader.h"
#include "models/model_io.h"
#include "nn/checkpoint.h"
#include "nn/optim.h"
#include "nn/schedule.h"
#include "tensor/autograd.h"
#include "train/loader.h"
#include "train/plot.h"
#include "train/progress.h"
#include "train/run_log.h"
#include "train/sample_order.h"
#include "train/tasks.h"

namespace sfa::train {

namespace fs = std::filesystem;
namespace ds = datagen::dataset;

namespace {

// The net whose grid the dataset's volumes must match (action nets read points only).
const models::ModelConfig& main_model(const TrainConfig& c) {
  switch (c.task) {
    case Task::Action: return c.models.hold;
    case Task::Aggregation: return c.models.aggregation;
    case Task::Joint: return c.models.joint;
  }
  throw std::logic_error("main_model");
}

std::unique_ptr<ds::DatasetReader> open_dataset(const std::string& flag, const std::string& path,
                                                const TrainConfig& c) {
  if (path.empty()) throw std::invalid_argument(flag + " is required");
  if (!fs::is_regular_file(path)) throw std::runtime_error(flag + " " + path + ": dataset file not found");
  auto probe = std::make_unique<ds::DatasetReader>(path);
  const ds::DatasetHeader& h = probe->header();
  const models::VoxelGrid& g = main_model(c).grid;
  if (c.task == Task::Action) return probe;
  if (Eigen::Vector3f(h.grid_min[0], h.grid_min[1], h.grid_min[2]) != g.min || h.grid_extent != g.extent)
    throw std::runtime_error(path + ": the dataset's voxel grid box differs from the model config's (" +
                             c.model_preset + ")");
  if (h.resolution % g.resolution != 0)
    throw std::runtime_error(path + ": dataset resolution " + std::to_string(h.resolution) +
                             " is not a multiple of the net's grid resolution " + std::to_string(g.resolution) +
                             " (" + c.model_preset + ")");
  const int factor = static_cast<int>(h.resolution / g.resolution);
  if (factor == 1) return probe;
  probe.reset();
  return std::make_unique<ds::DatasetReader>(path, factor);
}

std::unique_ptr<nn::Optimizer> make_optimizer(const OptimizerConfig& o, const nn::NamedTensors& params) {
  if (o.kind == "sgd") {
    nn::SGDOptions s;
    s.lr = o.lr, s.momentum = o.momentum, s.weight_decay = o.weight_decay;
    return std::make_unique<nn::SGD>(params, s);
  }
  nn::AdamOptions a;
  a.lr = o.lr, a.weight_decay = o.weight_decay;
  if (o.kind == "adam") return std::make_unique<nn::Adam>(params, a);
  return std::make_unique<nn::AdamW>(params, a);
}

std::unique_ptr<nn::LRSchedule> make_schedule(const TrainConfig& c, nn::Optimizer& opt) {
  if (c.schedule.kind == "cosine")
    return std::make_unique<nn::CosineAnnealingLR>(opt, std::max<int64_t>(1, c.epochs - 1), c.schedule.min_lr,
                                                   c.optimizer.lr);
  if (c.schedule.kind == "step")
    return std::make_unique<nn::StepLR>(opt, c.schedule.step_epochs, c.schedule.gamma, c.optimizer.lr);
  return nullptr;
}

// The checkpoint's config attribute: what a resume needs besides tensors.
std::string state_yaml(const TrainConfig& c, uint64_t seed, int64_t validated_epochs) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "sfa-train-state";
  e << YAML::Key << "task" << YAML::Value << task_name(c.task);
  e << YAML::Key << "seed" << YAML::Value << seed;
  e << YAML::Key << "validated_epochs" << YAML::Value << validated_epochs;
  e << YAML::Key << "train_config" << YAML::Value << YAML::Literal << c.text;
  e << YAML::EndMap;
  return e.c_str();
}

struct ResumeState {
  int64_t step = 0, validated_epochs = 0;
};

ResumeState load_resume(const std::string& path, const TrainConfig& c, uint64_t seed, nn::Module& nets,
                        nn::Optimizer& opt) {
  if (!fs::is_regular_file(path))
    throw std::runtime_error(path + ": --resume needs a checkpoint here, there is none");
  const nn::CheckpointMeta meta = nn::read_checkpoint_meta(path);
  YAML::Node s;
  try {
    s = YAML::Load(meta.config);
  } catch (const YAML::Exception&) {
    throw std::runtime_error(path + ": not a training checkpoint (config attribute is not the training state)");
  }
  if (!s.IsMap() || !s["format"] || s["format"].as<std::string>() != "sfa-train-state")
    throw std::runtime_error(path + ": not a training checkpoint of sfa train (an inference checkpoint?)");
  if (s["task"].as<std::string>() != task_name(c.task))
    throw std::runtime_error(path + ": checkpoint of task " + s["task"].as<std::string>() + ", not " +
                             task_name(c.task));
  if (s["seed"].as<uint64_t>() != seed)
    throw std::runtime_error(path + ": checkpoint was trained with seed " + s["seed"].as<std::string>() +
                             ", not " + std::to_string(seed) + " (resume with the same --seed)");
  if (s["train_config"].as<std::string>() != c.text)
    throw std::runtime_error(path + ": the training config differs from the one this run started with (" +
                             c.source + "); resume with the same config");
  nn::load_checkpoint(path, nets, &opt);
  ResumeState r;
  r.step = meta.train_step;
  r.validated_epochs = s["validated_epochs"].as<int64_t>();
  if (r.step < 0) throw std::runtime_error(path + ": checkpoint has no training step");
  return r;
}

std::vector<std::string> log_columns(const TrainTask& task) {
  std::vector<std::string> cols = task.loss_names();
  for (const std::string& m : task.metric_names()) cols.push_back(m);
  for (const char* extra : {"lr", "grad_norm", "samples_per_s"}) cols.push_back(extra);
  return cols;
}

}  // namespace

void write_curves(const std::string& log_path, const std::string& png_path, const std::vector<std::string>& losses,
                  const std::vector<std::string>& metrics) {
  const std::vector<LogRow> rows = RunLog::read(log_path);
  const std::array<uint8_t, 3> train_color{31, 119, 180}, val_color{214, 39, 40}, smooth_color{120, 170, 215};
  std::vector<PlotPanel> panels;
  for (const std::string& name : losses) {
    PlotPanel p;
    p.title = name == "loss" ? "loss (total)" : name;
    p.x_label = "step";
    PlotSeries train{"train", {}, {}, smooth_color, false}, smooth{"train (mean of 10)", {}, {}, train_color, false},
        val{"val", {}, {}, val_color, true};
    std::vector<double> window;
    for (const LogRow& r : rows) {
      auto it = r.values.find(name);
      if (it == r.values.end()) continue;
      if (r.split == "train") {
        train.x.push_back(static_cast<double>(r.step));
        train.y.push_back(it->second);
        window.push_back(it->second);
        if (window.size() > 10) window.erase(window.begin());
        double m = 0;
        for (double w : window) m += w;
        smooth.x.push_back(static_cast<double>(r.step));
        smooth.y.push_back(m / window.size());
      } else if (r.split == "val") {
        val.x.push_back(static_cast<double>(r.step));
        val.y.push_back(it->second);
      }
    }
    p.series = {train, smooth, val};
    panels.push_back(p);
  }
  for (const std::string& name : metrics) {
    PlotPanel p;
    p.title = "val " + name;
    p.x_label = "epoch";
    PlotSeries val{"val", {}, {}, val_color, true};
    for (const LogRow& r : rows) {
      auto it = r.values.find(name);
      if (r.split == "val" && it != r.values.end()) {
        val.x.push_back(static_cast<double>(r.epoch + 1));
        val.y.push_back(it->second);
      }
    }
    p.series = {val};
    panels.push_back(p);
  }
  core::write_png(png_path, render_plot(panels));
}

TrainResult run_training(const TrainOptions& o) {
  // --- 1. validate everything before any work ------------------------------------------------------------
  const TrainConfig config = load_train_config(o.config_path);
  if (config.task != o.task)
    throw std::invalid_argument(o.config_path + ": key 'task' is " + task_name(config.task) + ", but `sfa train " +
                                task_name(o.task) + "` was run");
  const uint64_t seed = o.seed.value_or(config.seed);
  TrainConfig cfg = config;
  cfg.seed = seed;
  const auto train_reader = open_dataset("--data", o.data_path, cfg);
  const auto val_reader = open_dataset("--val", o.val_path, cfg);
  if (o.out_dir.empty()) throw std::invalid_argument("--out is required");
  const fs::path out(o.out_dir);
  const std::string ckpt = (out / kCheckpointFile).string();
  if (!o.resume && fs::exists(ckpt))
    throw std::runtime_error(o.out_dir + ": already holds a run (" + kCheckpointFile +
                             "); pass --resume to continue it or choose another --out");
  const std::vector<SampleRef> samples = list_samples(*train_reader, cfg.task, cfg.max_train_samples);
  const std::vector<SampleRef> val_samples = list_samples(*val_reader, cfg.task, cfg.max_val_samples);
  fs::create_directories(out);
  // --export: a folder (<dir>/<net>.h5 per net), or for the one-net tasks the file itself (weights/joint.h5).
  const bool export_file = fs::path(o.export_dir).extension() == ".h5";
  if (export_file && cfg.task == Task::Action)
    throw std::invalid_argument("--export " + o.export_dir +
                                ": the action task trains two nets (hold, push); give a folder, it gets hold.h5 and "
                                "push.h5");
  if (!o.export_dir.empty()) {
    const fs::path dir = export_file ? fs::path(o.export_dir).parent_path() : fs::path(o.export_dir);
    if (!dir.empty()) fs::create_directories(dir);
  }

  nn::Rng init_rng(core::combine_seed(seed, kInitStream));
  std::unique_ptr<TrainTask> task = make_task(cfg, init_rng);
  NetGroup& nets = task->nets();
  std::unique_ptr<nn::Optimizer> opt = make_optimizer(cfg.optimizer, nets.named_parameters());
  std::unique_ptr<nn::LRSchedule> schedule = make_schedule(cfg, *opt);
  const std::vector<Tensor> params = nets.parameters();

  ResumeState state;
  if (o.resume) state = load_resume(ckpt, cfg, seed, nets, *opt);
  {
    std::ofstream copy(out / kConfigCopyFile);
    copy << cfg.text;
  }
  const std::vector<std::string> columns = log_columns(*task);
  RunLog log((out / kLogFile).string(), columns, o.resume ? state.step : -1, state.validated_epochs);

  const int64_t spe = BatchLoader::batch_count(samples.size(), cfg.batch_size);
  const int64_t total = spe * cfg.epochs;
  ProgressBar bar(o.progress, total, state.step);
  bar.message("sfa train " + std::string(task_name(cfg.task)) + ": " + std::to_string(samples.size()) +
              " training samples, " + std::to_string(val_samples.size()) + " validation samples, " +
              std::to_string(spe) + " steps per epoch, " + std::to_string(nets.parameter_count()) + " parameters" +
              (o.resume ? ", resumed at step " + std::to_string(state.step) : std::string()));

  TrainResult result;
  int64_t step = state.step, validated = state.validated_epochs;
  auto checkpoint = [&] {
    nn::CheckpointMeta meta;
    meta.config = state_yaml(cfg, seed, validated);
    meta.train_step = step;
    std::lock_guard<std::mutex> lock(core::h5::hdf5_mutex());  // the loader thread may be reading the dataset
    nn::save_checkpoint(ckpt, nets, meta, opt.get());
  };
  auto curves = [&] {
    write_curves((out / kLogFile).string(), (out / kCurvesFile).string(), task->loss_names(), task->metric_names());
  };
  bool stopped = false;

  // A run stopped right after an epoch's last step has that epoch's validation still to do.
  int64_t start_epoch = step / spe;
  if (step > 0 && step % spe == 0 && validated < start_epoch) --start_epoch;
  for (int64_t epoch = start_epoch; epoch < cfg.epochs && !stopped; ++epoch) {
    if (schedule) schedule->set_epoch(epoch);
    // --- 2. training steps of this epoch ---------------------------------------------------------------
    const int64_t first_batch = step - epoch * spe;
    if (first_batch < spe) {
      nets.train();
      BatchSpec spec{&cfg, task->grid(), true, kTrainSampleStream, epoch};
      BatchLoader loader(*train_reader, spec, epoch_order(samples, seed, epoch), cfg.batch_size, first_batch,
                         cfg.prefetch);
      while (std::unique_ptr<Batch> batch = loader.next()) {
        opt->zero_grad();
        std::vector<Tensor> losses = task->losses(*batch);
        const double loss = losses[0].item();
        if (!std::isfinite(loss))
          throw std::runtime_error("training diverged: loss is " + std::to_string(loss) + " at step " +
                                   std::to_string(step + 1) + " (lower optimizer.lr in " + cfg.source + ")");
        losses[0].backward();
        const double grad_norm =
            cfg.optimizer.grad_clip > 0 ? nn::clip_grad_norm(params, cfg.optimizer.grad_clip) : NAN;
        opt->step();
        ++step;
        bar.update(epoch, cfg.epochs, step, loss, batch->samples);
        LogRow row{step, epoch, "train", {}};
        const std::vector<std::string> names = task->loss_names();
        for (size_t i = 0; i < names.size(); ++i) row.values[names[i]] = losses[i].item();
        row.values["lr"] = opt->lr();
        if (std::isfinite(grad_norm)) row.values["grad_norm"] = grad_norm;
        row.values["samples_per_s"] = bar.samples_per_second();
        log.write(row);
        result.step_losses.push_back(loss);
        const bool stop_now = o.stop_after_steps > 0 && step >= o.stop_after_steps;
        if (step % cfg.checkpoint_every == 0 || stop_now) checkpoint();
        if (stop_now) {
          stopped = true;
          break;
        }
      }
    }
    if (stopped) break;
    // --- 3. validation after the epoch -----------------------------------------------------------------
    if (validated <= epoch) {
      nets.eval();
      NoGrad no_grad;
      MetricTable table;
      BatchSpec spec{&cfg, task->grid(), false, kValSampleStream, 0};
      BatchLoader loader(*val_reader, spec, val_samples, cfg.batch_size, 0, cfg.prefetch);
      while (std::unique_ptr<Batch> batch = loader.next()) task->evaluate(*batch, table);
      LogRow row{step, epoch, "val", {}};
      std::string line = "epoch " + std::to_string(epoch + 1) + " validation:";
      for (const auto& [name, value] : table.means()) {
        row.values[name] = value;
        char buf[64];
        std::snprintf(buf, sizeof buf, " %s %.4g", name.c_str(), value);
        line += buf;
      }
      log.write(row);
      result.last_validation = table.means();
      validated = epoch + 1;
      bar.message(line);
      nets.train();
    }
    checkpoint();
    curves();
  }
  if (!stopped) {
    // --- 4. inference checkpoints ------------------------------------------------------------------------
    nets.eval();
    for (const auto& [name, net] : nets.nets()) {
      const std::string path = (out / (name + ".h5")).string();
      models::save_model(path, *net);
      result.exported.push_back(path);
      if (!o.export_dir.empty()) {
        const std::string exported =
            export_file ? o.export_dir : (fs::path(o.export_dir) / (name + ".h5")).string();
        models::save_model(exported, *net);
        result.exported.push_back(exported);
      }
    }
    bar.message("done: " + std::to_string(step) + " steps; run folder " + o.out_dir);
  } else {
    bar.message("stopped after step " + std::to_string(step) + " (checkpoint written; continue with --resume)");
  }
  result.steps = step;
  return result;
}

}  // namespace sfa::train
