#include "nn/schedule.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sfa::nn {

void LRSchedule::set_epoch(int64_t epoch) {
  if (epoch < 0) throw std::invalid_argument("LR schedule: epoch " + std::to_string(epoch) + " is negative");
  epoch_ = epoch;
  opt_.set_lr(lr_at(epoch));
}

StepLR::StepLR(Optimizer& opt, int64_t step_size_, double gamma_, double base_lr)
    : LRSchedule(opt, base_lr < 0 ? opt.lr() : base_lr), step_size(step_size_), gamma(gamma_) {
  if (step_size <= 0) throw std::invalid_argument("StepLR: step_size must be positive, got " + std::to_string(step_size));
  start();
}

double StepLR::lr_at(int64_t epoch) const { return base_lr_ * std::pow(gamma, (double)(epoch / step_size)); }

CosineAnnealingLR::CosineAnnealingLR(Optimizer& opt, int64_t T_max_, double eta_min_, double base_lr)
    : LRSchedule(opt, base_lr < 0 ? opt.lr() : base_lr), T_max(T_max_), eta_min(eta_min_) {
  if (T_max <= 0) throw std::invalid_argument("CosineAnnealingLR: T_max must be positive, got " + std::to_string(T_max));
  start();
}

double CosineAnnealingLR::lr_at(int64_t epoch) const {
  return eta_min + (base_lr_ - eta_min) * (1.0 + std::cos(M_PI * (double)epoch / (double)T_max)) / 2.0;
}

}  // namespace sfa::nn
