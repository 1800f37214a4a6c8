// Learning-rate schedules with PyTorch's StepLR and CosineAnnealingLR values, evaluated in closed form from the
// epoch counter (PyTorch updates recursively; the values agree to rounding, ~1e-16 relative). Construction sets
// the optimizer's lr to the epoch-0 value; `step()` advances one epoch. To resume, build the schedule with the
// same base lr and call `set_epoch(saved_epoch)` (after loading the checkpoint, which also restores the lr).
#pragma once
#include <cstdint>

#include "nn/optim.h"

namespace sfa::nn {

class LRSchedule {
 public:
  virtual ~LRSchedule() = default;
  virtual double lr_at(int64_t epoch) const = 0;
  void step() { set_epoch(epoch_ + 1); }
  void set_epoch(int64_t epoch);
  int64_t epoch() const { return epoch_; }
  double base_lr() const { return base_lr_; }

 protected:
  LRSchedule(Optimizer& opt, double base_lr) : opt_(opt), base_lr_(base_lr) {}
  void start() { set_epoch(0); }  // called by the derived constructor once lr_at is usable
  Optimizer& opt_;
  double base_lr_;
  int64_t epoch_ = 0;
};

// base_lr · gamma^⌊epoch / step_size⌋
class StepLR : public LRSchedule {
 public:
  // base_lr < 0 (default) takes the optimizer's current lr.
  StepLR(Optimizer& opt, int64_t step_size, double gamma = 0.1, double base_lr = -1);
  double lr_at(int64_t epoch) const override;
  int64_t step_size;
  double gamma;
};

// eta_min + (base_lr − eta_min)·(1 + cos(π·epoch / T_max)) / 2 (continues periodically past T_max, as PyTorch)
class CosineAnnealingLR : public LRSchedule {
 public:
  CosineAnnealingLR(Optimizer& opt, int64_t T_max, double eta_min = 0.0, double base_lr = -1);
  double lr_at(int64_t epoch) const override;
  int64_t T_max;
  double eta_min;
};

}  // namespace sfa::nn
