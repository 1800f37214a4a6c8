#include "train/tasks.h"

#include <cmath>
#include <stdexcept>

#include "models/model_io.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "train/losses.h"

namespace sfa::train {

void NetGroup::add(const std::string& name, std::shared_ptr<models::Net> net) {
  register_module(name, net);
  nets_.emplace_back(name, std::move(net));
}

namespace {

template <class B>
const B& as(const Batch& batch, const char* task) {
  const B* b = dynamic_cast<const B*>(&batch);
  if (!b) throw std::logic_error(std::string(task) + " task got a batch of another task");
  return *b;
}

void add_per_sample(MetricTable& table, const std::vector<std::string>& names, const std::vector<Tensor>& losses,
                    int64_t samples) {
  for (size_t i = 0; i < names.size(); ++i)
    for (int64_t s = 0; s < samples; ++s) table.add(names[i], losses[i].item());
}

class ActionTask : public TrainTask {
 public:
  ActionTask(const TrainConfig& c, nn::Rng& rng) : config_(c) {
    hold_ = std::dynamic_pointer_cast<models::HoldNet>(models::build_model(c.models.hold, rng));
    push_ = std::dynamic_pointer_cast<models::PushNet>(models::build_model(c.models.push, rng));
    group_.add("hold", hold_);
    group_.add("push", push_);
    grid_ = c.models.hold.grid;
  }
  std::vector<std::string> loss_names() const override {
    return {"loss", "hold_bce", "push_mse", "push_bce", "push_cos"};
  }
  std::vector<std::string> metric_names() const override {
    return {"hold_topk_precision", "push_angle_deg",       "push_on_moving",      "push_angle_all_deg",
            "push_on_undiscovered", "push_angle_canonical_deg", "push_on_movable",
            "push_on_movable_t0",   "push_angle_canonical_t0_deg"};
  }
  std::vector<Tensor> losses(const Batch& batch) override {
    const ActionBatch& b = as<ActionBatch>(batch, "action");
    last_hold_ = hold_->forward(b.hold_input);
    last_output_ = push_->forward(b.push_input);
    const models::PushOutput out = models::split_push_output(last_output_, head());
    last_flow_ = out.flow;
    const Tensor h = hold_loss(last_hold_, b.hold_target, config_.action.hold_pos_weight);
    const Tensor target = config_.action.push_target == PushTarget::Canonical
                              ? signed_push_target(last_flow_, b.flow_target, b.target_reversible)
                              : b.flow_target;
    const Tensor p = push_loss(last_flow_, target, b.moving_target, config_.action.push_moving_weight);
    // Head score_flow: the movability logit learns "the target moves here" by BCE (train/README.md).
    const Tensor s = out.logit.defined() ? movable_loss(out.logit, b.moving_target) : Tensor::scalar(0.0);
    // The direction alone on the moving points: the MSE's optimum shrinks towards 0 where the net is unsure.
    const double wd = config_.action.push_direction_weight;
    const Tensor d = wd > 0 ? push_direction_loss(last_flow_, target, b.moving_target) : Tensor::scalar(0.0);
    return {h + (p + s + d * wd) * config_.action.push_loss_weight, h, p, s, d};
  }
  void evaluate(const Batch& batch, MetricTable& table) override {
    const ActionBatch& b = as<ActionBatch>(batch, "action");
    const std::vector<Tensor> l = losses(batch);
    add_per_sample(table, loss_names(), l, b.samples);
    const float* scores = last_hold_.data<float>();
    const float* flow = last_flow_.data<float>();
    const std::vector<double> push_score = models::push_scores(last_output_, head());
    const float* labels = b.hold_target.data<float>();
    const float* gt = b.flow_move.data<float>();
    const float* gt_all = b.flow_all.data<float>();
    const float* canonical = b.push_flow.data<float>();
    const float* reversible = b.push_reversible.data<float>();
    int64_t begin = 0;
    size_t sample = 0;
    for (int64_t end : b.hold_input.offsets) {
      const int64_t n = end - begin;
      table.add("hold_topk_precision",
                topk_hold_precision(scores + begin, labels + begin, n, config_.action.top_k));
      // "Moves" = the dataset's own |flow| >= hold_epsilon test (the hold labels of flow_all / canonical also
      // exclude other undiscovered parts, so they are no longer "the move leaves it still").
      const double* ps = push_score.data() + begin;
      const PushOutcome o = best_push(flow + 3 * begin, gt + 3 * begin, n, b.hold_epsilon, nullptr, ps);
      table.add("push_angle_deg", o.angle_deg);
      table.add("push_on_moving", o.on_moving_point ? 1.0 : 0.0);
      // Against flow_all: a push on any undiscovered part is a good one (SPEC §6), whichever part the move chose.
      const PushOutcome a = best_push(flow + 3 * begin, gt_all + 3 * begin, n, b.hold_epsilon, nullptr, ps);
      table.add("push_angle_all_deg", a.angle_deg);
      table.add("push_on_undiscovered", a.on_moving_point ? 1.0 : 0.0);
      // Against the canonical target: the push direction that moves an undiscovered part at its state (either
      // sign where it can move both ways), whatever the recorded move did.
      const PushOutcome c =
          best_push(flow + 3 * begin, canonical + 3 * begin, n, b.hold_epsilon, reversible + begin, ps);
      table.add("push_angle_canonical_deg", c.angle_deg);
      table.add("push_on_movable", c.on_moving_point ? 1.0 : 0.0);
      // The same at t = 0 alone: the initial (closed) state, which the loop faces at every step until a push
      // moves something — the later steps show parts the generator has already opened (docs/training.md).
      if (sample < b.steps.size() && b.steps[sample] == 0) {
        table.add("push_angle_canonical_t0_deg", c.angle_deg);
        table.add("push_on_movable_t0", c.on_moving_point ? 1.0 : 0.0);
      }
      ++sample;
      begin = end;
    }
  }

 private:
  const TrainConfig& config_;
  std::shared_ptr<models::HoldNet> hold_;
  std::shared_ptr<models::PushNet> push_;
  models::PushHead head() const { return config_.models.push.push_head; }
  Tensor last_hold_, last_output_, last_flow_;
};

class AggregationTask : public TrainTask {
 public:
  AggregationTask(const TrainConfig& c, nn::Rng& rng) : config_(c) {
    net_ = std::dynamic_pointer_cast<models::AggregationNet>(models::build_model(c.models.aggregation, rng));
    group_.add("aggregation", net_);
    grid_ = c.models.aggregation.grid;
  }
  // The generative decoder adds its site creation's loss: loss = cross_entropy + occupancy.
  std::vector<std::string> loss_names() const override {
    if (net_->generative()) return {"loss", "cross_entropy", "occupancy"};
    return {"loss"};
  }
  // Backend sparse: site_coverage = the share of H_t^gt's non-free voxels on the sites the output was computed on,
  // site_precision = the share of those sites that are non-free in H_t^gt.
  std::vector<std::string> metric_names() const override {
    if (net_->sparse_unet) return {"part_iou", "base_iou", "moved_part_iou", "site_coverage", "site_precision"};
    return {"part_iou", "base_iou", "moved_part_iou"};
  }
  std::vector<Tensor> losses(const Batch& batch) override {
    const AggregationBatch& b = as<AggregationBatch>(batch, "aggregation");
    models::SparseDecoderAux aux;
    last_ = net_->forward(b.input, b.target, &aux, &last_sites_);
    const Tensor ce = aggregation_loss(last_, b.target, config_.aggregation.class_weights);
    if (!net_->generative()) return {ce};
    const Tensor occ = occupancy_loss(aux);
    return {ce + occ, ce, occ};
  }
  void evaluate(const Batch& batch, MetricTable& table) override {
    const AggregationBatch& b = as<AggregationBatch>(batch, "aggregation");
    add_per_sample(table, loss_names(), losses(batch), b.samples);
    const Tensor pred = argmax(last_, 1);
    const int64_t vol = b.target.numel() / b.samples;
    for (int64_t s = 0; s < b.samples; ++s) {
      const std::map<int, double> iou =
          part_ious(pred.data<int64_t>() + s * vol, b.target.data<int64_t>() + s * vol, vol);
      double all = 0, moved = 0;
      int moved_n = 0;
      for (const auto& [label, value] : iou) {
        all += value;
        if (label >= 2) moved += value, ++moved_n;
      }
      if (!iou.empty()) table.add("part_iou", all / static_cast<double>(iou.size()));
      if (iou.count(1)) table.add("base_iou", iou.at(1));
      if (moved_n) table.add("moved_part_iou", moved / moved_n);
    }
    if (!last_sites_) return;
    std::vector<uint8_t> on(static_cast<size_t>(b.target.numel()), 0);
    for (int64_t k : last_sites_->keys()) on[static_cast<size_t>(k)] = 1;
    const int64_t* lab = b.target.data<int64_t>();
    for (int64_t s = 0; s < b.samples; ++s) {
      int64_t wanted = 0, covered = 0, sites = 0;
      for (int64_t k = s * vol; k < (s + 1) * vol; ++k) {
        if (lab[k] != 0) ++wanted, covered += on[static_cast<size_t>(k)];
        sites += on[static_cast<size_t>(k)];
      }
      if (wanted) table.add("site_coverage", static_cast<double>(covered) / static_cast<double>(wanted));
      if (sites) table.add("site_precision", static_cast<double>(covered) / static_cast<double>(sites));
    }
  }

 private:
  const TrainConfig& config_;
  std::shared_ptr<models::AggregationNet> net_;
  Tensor last_;
  std::shared_ptr<const nn::SparseLevel> last_sites_;  // backend sparse: the output's sites
};

class JointTask : public TrainTask {
 public:
  JointTask(const TrainConfig& c, nn::Rng& rng) : config_(c) {
    net_ = std::dynamic_pointer_cast<models::JointNet>(models::build_model(c.models.joint, rng));
    group_.add("joint", net_);
    grid_ = c.models.joint.grid;
  }
  std::vector<std::string> loss_names() const override { return {"loss", "type_bce", "axis_cos", "pivot_mse"}; }
  std::vector<std::string> metric_names() const override {
    return {"type_accuracy", "axis_error_deg", "pivot_error"};
  }
  std::vector<Tensor> losses(const Batch& batch) override {
    const JointBatch& b = as<JointBatch>(batch, "joint");
    last_ = net_->forward(b.input);
    const JointLoss l = joint_loss(last_, b.targets, config_.joint);
    return {l.total, l.type, l.axis, l.pivot};
  }
  void evaluate(const Batch& batch, MetricTable& table) override {
    const JointBatch& b = as<JointBatch>(batch, "joint");
    add_per_sample(table, loss_names(), losses(batch), b.samples);
    const int64_t vol = b.targets.part_mask.numel() / b.samples;
    const Tensor out = last_.detach();
    for (int64_t s = 0; s < b.samples; ++s) {
      const JointTruth& t = b.truth[s];
      if (!t.supervised) continue;
      const JointEstimate e = estimate_joint(out.data<float>() + s * 5 * vol,
                                             b.targets.part_mask.data<float>() + s * vol, grid_);
      if (!e.valid) continue;
      table.add("type_accuracy", (e.prismatic_probability > 0.5 ? 1 : 0) == t.type ? 1.0 : 0.0);
      table.add("axis_error_deg", axis_angle_deg(e.axis, t.axis));
      if (t.type == 0) table.add("pivot_error", line_distance(e.pivot, e.axis, t.pivot, t.axis));
    }
  }

 private:
  const TrainConfig& config_;
  std::shared_ptr<models::JointNet> net_;
  Tensor last_;
};

}  // namespace

std::unique_ptr<TrainTask> make_task(const TrainConfig& config, nn::Rng& rng) {
  switch (config.task) {
    case Task::Action: return std::make_unique<ActionTask>(config, rng);
    case Task::Aggregation: return std::make_unique<AggregationTask>(config, rng);
    case Task::Joint: return std::make_unique<JointTask>(config, rng);
  }
  throw std::logic_error("make_task: unknown task");
}

}  // namespace sfa::train
