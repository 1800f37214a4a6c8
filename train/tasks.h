// The three trainers' task-specific parts behind one interface: which nets, the loss of a batch, validation
// metrics, and the inference checkpoints to write. The generic loop (train/trainer.h) does the rest.
//  * action: HoldNet and PushNet trained together, loss = hold BCE + push_loss_weight * (push MSE + the movability
//    BCE of head score_flow);
//  * aggregation: AggregationNet, weighted voxel cross entropy;
//  * joint: JointNet, type BCE + axis cosine + pivot-distance MSE on the moved part.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "models/net.h"
#include "nn/init.h"
#include "nn/module.h"
#include "train/batches.h"
#include "train/metrics.h"
#include "train/train_config.h"

namespace sfa::train {

// The nets of a task as children of one Module, named by net ("hold", "push", "aggregation", "joint"), so one
// optimizer and one training checkpoint cover them all.
class NetGroup : public nn::Module {
 public:
  void add(const std::string& name, std::shared_ptr<models::Net> net);
  const std::vector<std::pair<std::string, std::shared_ptr<models::Net>>>& nets() const { return nets_; }

 private:
  std::vector<std::pair<std::string, std::shared_ptr<models::Net>>> nets_;
};

class TrainTask {
 public:
  virtual ~TrainTask() = default;
  NetGroup& nets() { return group_; }
  const models::VoxelGrid& grid() const { return grid_; }
  // Names of the losses() entries; [0] is "loss", the total that is minimised.
  virtual std::vector<std::string> loss_names() const = 0;
  virtual std::vector<std::string> metric_names() const = 0;
  // Forward pass in the current mode; losses in loss_names() order, [0] differentiable.
  virtual std::vector<Tensor> losses(const Batch& batch) = 0;
  // Under NoGrad in eval mode: adds loss_names() (each weighted once per batch) and metric_names() per sample.
  virtual void evaluate(const Batch& batch, MetricTable& table) = 0;

 protected:
  NetGroup group_;
  models::VoxelGrid grid_;
};

// Nets built from the config's model preset with weights drawn from `rng`.
std::unique_ptr<TrainTask> make_task(const TrainConfig& config, nn::Rng& rng);

}  // namespace sfa::train
