// The training config of `sfa train action|aggregation|joint` (train/README.md documents every key; the presets are
// configs/train/<task>-{cpu-small,paper}.yaml). Parsing is strict: an unknown key, a wrong type, a value out of
// range or a missing model preset file throws std::runtime_error "<file>: key '<dotted.key>' (line N): <what>",
// before any data is read or any model is built.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "models/model_config.h"

namespace sfa::train {

enum class Task { Action, Aggregation, Joint };
const char* task_name(Task task);                 // "action", "aggregation", "joint"
Task parse_task(const std::string& name);         // throws std::invalid_argument on an unknown name

struct OptimizerConfig {
  std::string kind = "adamw";  // sgd | adam | adamw
  double lr = 1e-3;
  double weight_decay = 1e-4;
  double momentum = 0.9;       // sgd only
  double grad_clip = 1.0;      // max global gradient L2 norm; 0 = no clipping
};

struct ScheduleConfig {
  std::string kind = "cosine";  // constant | cosine | step (per epoch)
  double min_lr = 0.0;          // cosine: lr at the last epoch
  int64_t step_epochs = 10;     // step: multiply by gamma every step_epochs epochs
  double gamma = 0.1;
};

struct AugmentConfig {
  bool rotate_z = true;       // points: a uniform angle about Z; volumes: a multiple of 90 degrees (grid stays exact)
  // The largest turn drawn, in degrees: points get a uniform angle in [-max, max], volumes the quarter turns within
  // it. 180 = any angle. Below 180 the nets keep which side of the object faces +x (the front of the procedural
  // categories and of the real front-opening objects checked, docs/training.md): a closed door then differs from
  // the back.
  double rotate_z_max_deg = 180;
  double jitter = 0.005;      // std of Gaussian noise on point xyz (labels and flow unchanged)
  double color_jitter = 0.05; // per sample: rgb * (1 + u) + w, u, w ~ U(-c, c) per channel, clamped to [0, 1]
  // Point clouds only (task action): each axis scaled by its own factor, log-uniform in [1/(1+s), 1+s] (0 = off),
  // and the cloud mirrored y -> -y with probability 1/2 (the front stays at +x). New proportions and handedness
  // for the few training categories; flows scale with the points, normals with the inverse.
  double scale_xyz = 0;
  bool mirror_y = false;
};

// Which flow the push net regresses (train/README.md "Supervision"): the move's flow (paper), `flow_all` (every
// undiscovered part's own flow under a drawn move: any of them is a good push, SPEC §6), or `canonical` (the
// dataset's push_flow: every undiscovered part's motion under a fixed move towards its farther limit, either sign
// accepted where the part can move both ways).
enum class PushTarget { Move, FlowAll, Canonical };

struct ActionLossConfig {
  double hold_pos_weight = 1.0;   // BCE pos_weight of the hold labels
  double push_loss_weight = 1.0;  // total = hold BCE + push_loss_weight * push MSE
  PushTarget push_target = PushTarget::Move;
  double push_moving_weight = 1.0;  // MSE weight of the target's moving points (1 = the paper's plain MSE)
  double push_direction_weight = 0.0;  // + this * cosine loss of the flow on the target's moving points (0 = off)
  int64_t top_k = 100;            // metric: precision of the top-k hold scores (SPEC §4's k)
};

struct AggregationLossConfig {
  std::array<double, 7> class_weights{0.05, 1, 1, 1, 1, 1, 1};  // cross-entropy weight per label
  double history_noise = 0.1;  // input H_{t-1}: one-hot mixed with random distributions, up to this weight
};

struct JointLossConfig {
  double type_weight = 1.0, axis_weight = 1.0, pivot_weight = 1.0;
  double type_pos_weight = 1.0;  // BCE pos_weight of prismatic voxels (1 = the paper's plain BCE)
};

struct TrainConfig {
  std::string source;          // the file it was read from (error messages)
  std::string text;            // the YAML text as read (stored in checkpoints, compared on --resume)
  Task task = Task::Action;
  std::string model_preset;    // path, resolved against the config file's folder
  models::ModelPreset models;  // loaded from model_preset
  uint64_t seed = 0;
  int64_t epochs = 10;
  int64_t batch_size = 4;
  int64_t max_train_samples = 0;  // per epoch, 0 = all
  int64_t max_val_samples = 0;    // 0 = all
  int64_t prefetch = 2;           // batches the loader thread keeps ready
  int64_t checkpoint_every = 50;  // steps; a checkpoint is also written after every epoch
  OptimizerConfig optimizer;
  ScheduleConfig schedule;
  AugmentConfig augment;
  ActionLossConfig action;
  AggregationLossConfig aggregation;
  JointLossConfig joint;
};

// Reads and validates a config file (missing/unreadable file, YAML syntax, unknown key, wrong type, range, a
// section of another task, a missing model preset: one error naming the file and the key).
TrainConfig load_train_config(const std::string& path);
TrainConfig parse_train_config(const std::string& yaml_text, const std::string& source,
                               const std::string& base_dir);

}  // namespace sfa::train
