#include "train/train_config.h"

#include <filesystem>
#include <stdexcept>

#include "core/text_file.h"
#include "core/yaml_section.h"

namespace sfa::train {

const char* task_name(Task task) {
  switch (task) {
    case Task::Action: return "action";
    case Task::Aggregation: return "aggregation";
    case Task::Joint: return "joint";
  }
  return "?";
}

Task parse_task(const std::string& name) {
  if (name == "action") return Task::Action;
  if (name == "aggregation") return Task::Aggregation;
  if (name == "joint") return Task::Joint;
  throw std::invalid_argument("unknown training task '" + name + "' (action | aggregation | joint)");
}

namespace {

void positive(core::YamlSection& s, const std::string& key, double v) {
  if (!(v > 0)) s.fail(key, "must be > 0");
}
void non_negative(core::YamlSection& s, const std::string& key, double v) {
  if (!(v >= 0)) s.fail(key, "must be >= 0");
}

void parse_task_and_model(core::YamlSection& s, const std::string& base_dir, TrainConfig& c) {
  s.require("task");
  std::string task;
  s.get("task", task);
  try {
    c.task = parse_task(task);
  } catch (const std::invalid_argument& e) {
    s.fail("task", e.what());
  }

  s.require("model");
  s.get("model", c.model_preset);
  std::filesystem::path preset(c.model_preset);
  if (preset.is_relative()) preset = std::filesystem::path(base_dir) / preset;
  c.model_preset = preset.lexically_normal().string();
  if (!std::filesystem::is_regular_file(c.model_preset))
    s.fail("model", "model preset file '" + c.model_preset + "' does not exist");
  try {
    c.models = models::load_model_preset(c.model_preset);
  } catch (const std::exception& e) {
    s.fail("model", std::string("bad model preset: ") + e.what());
  }
}

// seed, epochs, batch and sample counts, prefetch, checkpoint interval.
void parse_run_settings(core::YamlSection& s, TrainConfig& c) {
  int64_t seed = 0;
  s.get("seed", seed);
  if (seed < 0) s.fail("seed", "must be >= 0");
  c.seed = static_cast<uint64_t>(seed);
  s.get("epochs", c.epochs);
  if (c.epochs < 1) s.fail("epochs", "must be >= 1");
  s.get("batch_size", c.batch_size);
  if (c.batch_size < 1) s.fail("batch_size", "must be >= 1");
  s.get("max_train_samples", c.max_train_samples);
  if (c.max_train_samples < 0) s.fail("max_train_samples", "must be >= 0 (0 = all)");
  s.get("max_val_samples", c.max_val_samples);
  if (c.max_val_samples < 0) s.fail("max_val_samples", "must be >= 0 (0 = all)");
  s.get("prefetch", c.prefetch);
  if (c.prefetch < 1) s.fail("prefetch", "must be >= 1");
  s.get("checkpoint_every", c.checkpoint_every);
  if (c.checkpoint_every < 1) s.fail("checkpoint_every", "must be >= 1");
}

void parse_optimizer(core::YamlSection& s, OptimizerConfig& optimizer) {
  core::YamlSection o = s.child("optimizer");
  o.get("kind", optimizer.kind);
  if (optimizer.kind != "sgd" && optimizer.kind != "adam" && optimizer.kind != "adamw")
    o.fail("kind", "must be sgd, adam or adamw, got '" + optimizer.kind + "'");
  o.get("lr", optimizer.lr);
  positive(o, "lr", optimizer.lr);
  o.get("weight_decay", optimizer.weight_decay);
  non_negative(o, "weight_decay", optimizer.weight_decay);
  o.get("momentum", optimizer.momentum);
  if (!(optimizer.momentum >= 0 && optimizer.momentum < 1)) o.fail("momentum", "must be in [0, 1)");
  o.get("grad_clip", optimizer.grad_clip);
  non_negative(o, "grad_clip", optimizer.grad_clip);
  o.finish();
}

void parse_schedule(core::YamlSection& s, ScheduleConfig& schedule) {
  core::YamlSection o = s.child("schedule");
  o.get("kind", schedule.kind);
  if (schedule.kind != "constant" && schedule.kind != "cosine" && schedule.kind != "step")
    o.fail("kind", "must be constant, cosine or step, got '" + schedule.kind + "'");
  o.get("min_lr", schedule.min_lr);
  non_negative(o, "min_lr", schedule.min_lr);
  o.get("step_epochs", schedule.step_epochs);
  if (schedule.step_epochs < 1) o.fail("step_epochs", "must be >= 1");
  o.get("gamma", schedule.gamma);
  positive(o, "gamma", schedule.gamma);
  o.finish();
}

void parse_augment(core::YamlSection& s, AugmentConfig& augment) {
  core::YamlSection o = s.child("augment");
  o.get("rotate_z", augment.rotate_z);
  o.get("rotate_z_max_deg", augment.rotate_z_max_deg);
  if (!(augment.rotate_z_max_deg >= 0 && augment.rotate_z_max_deg <= 180))
    o.fail("rotate_z_max_deg", "must be in [0, 180] degrees");
  o.get("jitter", augment.jitter);
  non_negative(o, "jitter", augment.jitter);
  o.get("color_jitter", augment.color_jitter);
  if (!(augment.color_jitter >= 0 && augment.color_jitter < 1)) o.fail("color_jitter", "must be in [0, 1)");
  o.get("scale_xyz", augment.scale_xyz);
  if (!(augment.scale_xyz >= 0 && augment.scale_xyz <= 1)) o.fail("scale_xyz", "must be in [0, 1]");
  o.get("mirror_y", augment.mirror_y);
  o.finish();
}

void parse_action_section(core::YamlSection& s, ActionLossConfig& action) {
  core::YamlSection o = s.child("action");
  o.get("hold_pos_weight", action.hold_pos_weight);
  positive(o, "hold_pos_weight", action.hold_pos_weight);
  o.get("push_loss_weight", action.push_loss_weight);
  non_negative(o, "push_loss_weight", action.push_loss_weight);
  std::string target = "move";
  o.get("push_target", target);
  if (target == "move") action.push_target = PushTarget::Move;
  else if (target == "flow_all") action.push_target = PushTarget::FlowAll;
  else if (target == "canonical") action.push_target = PushTarget::Canonical;
  else o.fail("push_target", "must be move, flow_all or canonical, got '" + target + "'");
  o.get("push_moving_weight", action.push_moving_weight);
  positive(o, "push_moving_weight", action.push_moving_weight);
  o.get("push_direction_weight", action.push_direction_weight);
  non_negative(o, "push_direction_weight", action.push_direction_weight);
  o.get("top_k", action.top_k);
  if (action.top_k < 1) o.fail("top_k", "must be >= 1");
  o.finish();
}

void parse_aggregation_section(core::YamlSection& s, AggregationLossConfig& aggregation) {
  core::YamlSection o = s.child("aggregation");
  std::vector<double> w(aggregation.class_weights.begin(), aggregation.class_weights.end());
  o.get_list("class_weights", w, aggregation.class_weights.size());
  for (size_t i = 0; i < w.size(); ++i) {
    if (!(w[i] >= 0)) o.fail("class_weights", "weights must be >= 0");
    aggregation.class_weights[i] = w[i];
  }
  o.get("history_noise", aggregation.history_noise);
  if (!(aggregation.history_noise >= 0 && aggregation.history_noise <= 1))
    o.fail("history_noise", "must be in [0, 1]");
  o.finish();
}

void parse_joint_section(core::YamlSection& s, JointLossConfig& joint) {
  core::YamlSection o = s.child("joint");
  o.get("type_weight", joint.type_weight);
  non_negative(o, "type_weight", joint.type_weight);
  o.get("axis_weight", joint.axis_weight);
  non_negative(o, "axis_weight", joint.axis_weight);
  o.get("pivot_weight", joint.pivot_weight);
  non_negative(o, "pivot_weight", joint.pivot_weight);
  o.get("type_pos_weight", joint.type_pos_weight);
  positive(o, "type_pos_weight", joint.type_pos_weight);
  o.finish();
}

// Only the section of the config's own task is allowed: a joint setting in an action config is a mistake.
void parse_task_section(core::YamlSection& s, TrainConfig& c) {
  for (Task other : {Task::Action, Task::Aggregation, Task::Joint})
    if (other != c.task && s.has(task_name(other)))
      s.fail(task_name(other), std::string("is a setting of task ") + task_name(other) + ", this config's task is " +
                                   task_name(c.task));
  if (c.task == Task::Action) parse_action_section(s, c.action);
  else if (c.task == Task::Aggregation) parse_aggregation_section(s, c.aggregation);
  else parse_joint_section(s, c.joint);
}

// Volume rotation by 90 degrees maps voxel centres onto voxel centres only on a grid centred on the Z axis.
void check_volume_rotation(core::YamlSection& s, const TrainConfig& c) {
  if (c.task != Task::Action && c.augment.scale_xyz > 0)
    s.fail("augment", "scale_xyz applies to point clouds (task action) only; set it to 0");
  if (c.task == Task::Action) return;
  const models::VoxelGrid& g = c.models.get(c.task == Task::Joint ? models::NetKind::Joint
                                                                  : models::NetKind::Aggregation).grid;
  if (c.augment.mirror_y && g.min[1] != -g.extent / 2)
    s.fail("augment", "mirror_y on volumes needs a grid centred on y = 0 (min y = -extent/2); set augment.mirror_y: "
                      "false");
  if (!c.augment.rotate_z) return;
  const float half = -g.extent / 2;
  if (g.min[0] != half || g.min[1] != half)
    s.fail("augment", "rotate_z on volumes needs a grid centred on the Z axis (min x = min y = -extent/2); set "
                      "augment.rotate_z: false");
}

}  // namespace

TrainConfig parse_train_config(const std::string& text, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = core::parse_yaml(text, source);
  TrainConfig c;
  c.source = source;
  c.text = text;
  core::YamlSection s(root, "", source);
  parse_task_and_model(s, base_dir, c);
  parse_run_settings(s, c);
  parse_optimizer(s, c.optimizer);
  parse_schedule(s, c.schedule);
  parse_augment(s, c.augment);
  parse_task_section(s, c);
  s.finish();
  check_volume_rotation(s, c);
  return c;
}

TrainConfig load_train_config(const std::string& path) {
  return parse_train_config(core::read_text(path), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace sfa::train
