#include "train/trainer.h"

#include <yaml-cpp/yaml.h>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
#include "tensor/storage_bytes.h"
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

namespace {

// What step 1 checked and opened: the config (with the run's seed), both datasets and their samples, the run folder.
struct RunSetup {
  TrainConfig cfg;
  uint64_t seed = 0;
  std::unique_ptr<ds::DatasetReader> train_reader, val_reader;
  std::vector<SampleRef> samples, val_samples;
  fs::path out;
  std::string ckpt;          // the run folder's training checkpoint
  bool export_file = false;  // --export names the .h5 file itself (one-net tasks), not a folder
};

// 1. Everything is validated before any work: the config and its task, both datasets against the nets' grid, the
// run folder (no run there unless --resume) and the export target; then the folders are created.
RunSetup validate_run(const TrainOptions& o) {
  RunSetup s;
  const TrainConfig config = load_train_config(o.config_path);
  if (config.task != o.task)
    throw std::invalid_argument(o.config_path + ": key 'task' is " + task_name(config.task) + ", but `sfa train " +
                                task_name(o.task) + "` was run");
  s.seed = o.seed.value_or(config.seed);
  s.cfg = config;
  s.cfg.seed = s.seed;
  s.train_reader = open_dataset("--data", o.data_path, s.cfg);
  s.val_reader = open_dataset("--val", o.val_path, s.cfg);
  if (o.out_dir.empty()) throw std::invalid_argument("--out is required");
  s.out = fs::path(o.out_dir);
  s.ckpt = (s.out / kCheckpointFile).string();
  if (!o.resume && fs::exists(s.ckpt))
    throw std::runtime_error(o.out_dir + ": already holds a run (" + kCheckpointFile +
                             "); pass --resume to continue it or choose another --out");
  s.samples = list_samples(*s.train_reader, s.cfg.task, s.cfg.max_train_samples);
  s.val_samples = list_samples(*s.val_reader, s.cfg.task, s.cfg.max_val_samples);
  fs::create_directories(s.out);
  // --export: a folder (<dir>/<net>.h5 per net), or for the one-net tasks the file itself (weights/joint.h5).
  s.export_file = fs::path(o.export_dir).extension() == ".h5";
  if (s.export_file && s.cfg.task == Task::Action)
    throw std::invalid_argument("--export " + o.export_dir +
                                ": the action task trains two nets (hold, push); give a folder, it gets hold.h5 and "
                                "push.h5");
  if (!o.export_dir.empty()) {
    const fs::path dir = s.export_file ? fs::path(o.export_dir).parent_path() : fs::path(o.export_dir);
    if (!dir.empty()) fs::create_directories(dir);
  }
  return s;
}

// SFA_MEM_TRACE=1: one stderr line per step with the tensor bytes alive after it, the step's peak, the allocator's
// cache and malloc's heap (train/README.md, "Memory"). Values in MiB.
void trace_memory(int64_t step) {
  const StorageBytes m = storage_bytes();
  std::fprintf(stderr, "mem step %lld: tensors %lld, step peak %lld, cache %lld", static_cast<long long>(step),
               static_cast<long long>(m.live >> 20), static_cast<long long>(m.peak >> 20),
               static_cast<long long>(m.cached >> 20));
#ifdef __GLIBC__
  const struct mallinfo2 mi = mallinfo2();
  std::fprintf(stderr, ", malloc heap %zu (in use %zu), malloc mmap %zu", mi.arena >> 20, mi.uordblks >> 20,
               mi.hblkhd >> 20);
#endif
  std::fprintf(stderr, "\n");
  reset_storage_peak();
}

// One run after validation: the nets, optimizer, schedule, log and progress bar, and steps 2-4 (trainer.h).
class TrainingRun {
 public:
  TrainingRun(const TrainOptions& o, RunSetup setup);
  TrainingRun(const TrainingRun&) = delete;  // the task and the batch specs point at cfg_
  TrainingRun& operator=(const TrainingRun&) = delete;
  TrainResult run();

 private:
  bool train_epoch(int64_t epoch);  // 2.; false when --stop-after stopped the run (checkpoint written)
  void train_step(const Batch& batch, int64_t epoch);
  void validate(int64_t epoch);     // 3.
  void checkpoint();
  void write_inference_checkpoints();  // 4.

  const TrainOptions& o_;
  RunSetup s_;
  const TrainConfig& cfg_ = s_.cfg;
  nn::Rng init_rng_;
  std::unique_ptr<TrainTask> task_;
  NetGroup& nets_;
  std::unique_ptr<nn::Optimizer> opt_;
  std::unique_ptr<nn::LRSchedule> schedule_;
  std::vector<Tensor> params_;
  ResumeState state_;
  std::unique_ptr<RunLog> log_;
  int64_t steps_per_epoch_ = 0;
  std::unique_ptr<ProgressBar> bar_;
  TrainResult result_;
  int64_t step_ = 0, validated_ = 0;
  const bool mem_trace_ = std::getenv("SFA_MEM_TRACE") != nullptr;
};

TrainingRun::TrainingRun(const TrainOptions& o, RunSetup setup)
    : o_(o),
      s_(std::move(setup)),
      init_rng_(core::combine_seed(s_.seed, kInitStream)),
      task_(make_task(s_.cfg, init_rng_)),
      nets_(task_->nets()),
      opt_(make_optimizer(cfg_.optimizer, nets_.named_parameters())),
      schedule_(make_schedule(cfg_, *opt_)),
      params_(nets_.parameters()) {
  if (o.resume) state_ = load_resume(s_.ckpt, cfg_, s_.seed, nets_, *opt_);
  {
    std::ofstream copy(s_.out / kConfigCopyFile);
    copy << cfg_.text;
  }
  log_ = std::make_unique<RunLog>((s_.out / kLogFile).string(), log_columns(*task_), o.resume ? state_.step : -1,
                                  state_.validated_epochs);
  steps_per_epoch_ = BatchLoader::batch_count(s_.samples.size(), cfg_.batch_size);
  bar_ = std::make_unique<ProgressBar>(o.progress, steps_per_epoch_ * cfg_.epochs, state_.step);
  bar_->message("sfa train " + std::string(task_name(cfg_.task)) + ": " + std::to_string(s_.samples.size()) +
                " training samples, " + std::to_string(s_.val_samples.size()) + " validation samples, " +
                std::to_string(steps_per_epoch_) + " steps per epoch, " + std::to_string(nets_.parameter_count()) +
                " parameters" + (o.resume ? ", resumed at step " + std::to_string(state_.step) : std::string()));
  step_ = state_.step;
  validated_ = state_.validated_epochs;
}

TrainResult TrainingRun::run() {
  // A run stopped right after an epoch's last step has that epoch's validation still to do.
  int64_t start_epoch = step_ / steps_per_epoch_;
  if (step_ > 0 && step_ % steps_per_epoch_ == 0 && validated_ < start_epoch) --start_epoch;
  bool stopped = false;
  for (int64_t epoch = start_epoch; epoch < cfg_.epochs; ++epoch) {
    if (schedule_) schedule_->set_epoch(epoch);
    if (!train_epoch(epoch)) {
      stopped = true;
      break;
    }
    if (validated_ <= epoch) validate(epoch);
    checkpoint();
    write_curves((s_.out / kLogFile).string(), (s_.out / kCurvesFile).string(), task_->loss_names(),
                 task_->metric_names());
  }
  if (!stopped) {
    write_inference_checkpoints();
    bar_->message("done: " + std::to_string(step_) + " steps; run folder " + o_.out_dir);
  } else {
    bar_->message("stopped after step " + std::to_string(step_) + " (checkpoint written; continue with --resume)");
  }
  result_.steps = step_;
  return std::move(result_);
}

bool TrainingRun::train_epoch(int64_t epoch) {
  const int64_t first_batch = step_ - epoch * steps_per_epoch_;
  if (first_batch >= steps_per_epoch_) return true;  // trained before a resume; only its validation may be left
  nets_.train();
  BatchSpec spec{&cfg_, task_->grid(), true, kTrainSampleStream, epoch};
  BatchLoader loader(*s_.train_reader, spec, epoch_order(s_.samples, s_.seed, epoch), cfg_.batch_size, first_batch,
                     cfg_.prefetch);
  while (std::unique_ptr<Batch> batch = loader.next()) {
    train_step(*batch, epoch);
    if (mem_trace_) trace_memory(step_);
    const bool stop_now = o_.stop_after_steps > 0 && step_ >= o_.stop_after_steps;
    if (step_ % cfg_.checkpoint_every == 0 || stop_now) checkpoint();
    if (stop_now) return false;
  }
  return true;
}

// Forward, loss, backward, gradient clipping, optimizer step; then the progress bar and the step's CSV row.
void TrainingRun::train_step(const Batch& batch, int64_t epoch) {
  opt_->zero_grad();
  std::vector<Tensor> losses = task_->losses(batch);
  const double loss = losses[0].item();
  if (!std::isfinite(loss))
    throw std::runtime_error("training diverged: loss is " + std::to_string(loss) + " at step " +
                             std::to_string(step_ + 1) + " (lower optimizer.lr in " + cfg_.source + ")");
  losses[0].backward();
  const double grad_norm = cfg_.optimizer.grad_clip > 0 ? nn::clip_grad_norm(params_, cfg_.optimizer.grad_clip) : NAN;
  opt_->step();
  ++step_;
  bar_->update(epoch, cfg_.epochs, step_, loss, batch.samples);
  LogRow row{step_, epoch, "train", {}};
  const std::vector<std::string> names = task_->loss_names();
  for (size_t i = 0; i < names.size(); ++i) row.values[names[i]] = losses[i].item();
  row.values["lr"] = opt_->lr();
  if (std::isfinite(grad_norm)) row.values["grad_norm"] = grad_norm;
  row.values["samples_per_s"] = bar_->samples_per_second();
  log_->write(row);
  result_.step_losses.push_back(loss);
}

// Validation loss and task metrics over the whole validation set (no augmentation, no gradients): a CSV row and a
// line under the progress bar.
void TrainingRun::validate(int64_t epoch) {
  nets_.eval();
  NoGrad no_grad;
  MetricTable table;
  BatchSpec spec{&cfg_, task_->grid(), false, kValSampleStream, 0};
  BatchLoader loader(*s_.val_reader, spec, s_.val_samples, cfg_.batch_size, 0, cfg_.prefetch);
  while (std::unique_ptr<Batch> batch = loader.next()) task_->evaluate(*batch, table);
  LogRow row{step_, epoch, "val", {}};
  std::string line = "epoch " + std::to_string(epoch + 1) + " validation:";
  for (const auto& [name, value] : table.means()) {
    row.values[name] = value;
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s %.4g", name.c_str(), value);
    line += buf;
  }
  log_->write(row);
  result_.last_validation = table.means();
  validated_ = epoch + 1;
  bar_->message(line);
  nets_.train();
}

void TrainingRun::checkpoint() {
  nn::CheckpointMeta meta;
  meta.config = state_yaml(cfg_, s_.seed, validated_);
  meta.train_step = step_;
  std::lock_guard<std::mutex> lock(core::h5::hdf5_mutex());  // the loader thread may be reading the dataset
  nn::save_checkpoint(s_.ckpt, nets_, meta, opt_.get());
}

// `<net>.h5` (model config + weights) in the run folder and, with --export, there too.
void TrainingRun::write_inference_checkpoints() {
  nets_.eval();
  for (const auto& [name, net] : nets_.nets()) {
    const std::string path = (s_.out / (name + ".h5")).string();
    models::save_model(path, *net);
    result_.exported.push_back(path);
    if (!o_.export_dir.empty()) {
      const std::string exported =
          s_.export_file ? o_.export_dir : (fs::path(o_.export_dir) / (name + ".h5")).string();
      models::save_model(exported, *net);
      result_.exported.push_back(exported);
    }
  }
}

}  // namespace

TrainResult run_training(const TrainOptions& o) {
  TrainingRun run(o, validate_run(o));
  return run.run();
}

}  // namespace sfa::train
