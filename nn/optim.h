// Optimizers with PyTorch 1.13 semantics (torch.optim.SGD / Adam / AdamW, single-tensor path, no amsgrad), and
// gradient-norm clipping. Updates run under NoGrad, in place on the parameters' data (a Module's registry holds
// handles to the same storage). Parameters whose gradient is undefined are skipped and their step does not
// advance, as in PyTorch.
//
// State: per parameter a step counter (int64 [1]) and the method's buffers, all allocated up front (zeros; step
// 0 means "not seen yet", which reproduces PyTorch's lazily created state, e.g. SGD's momentum buffer = the first
// gradient). `state()` returns live handles named "<param name>.step", "<param name>.exp_avg", ...;
// `load_state()` copies saved values into them, so a resumed run continues bit-identically (nn/checkpoint.h).
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tensor/tensor.h"

namespace sfa::nn {

using NamedTensors = std::vector<std::pair<std::string, Tensor>>;

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual void step() = 0;
  virtual const char* kind() const = 0;  // "sgd", "adam", "adamw": checked when a checkpoint is loaded

  void zero_grad();  // drops every parameter's gradient
  double lr() const { return lr_; }
  void set_lr(double lr) { lr_ = lr; }
  const NamedTensors& params() const { return params_; }

  NamedTensors state() const;  // live handles, in parameter order
  // Copies `saved` into the state; every name must be present with the same shape and dtype, and no other name;
  // otherwise throws one std::invalid_argument listing all mismatches (`what` names the source, e.g. a file).
  void load_state(const NamedTensors& saved, const std::string& what = "optimizer state");

 protected:
  // `buffers`: names of the per-parameter buffers of this method (same shape and dtype as the parameter).
  Optimizer(NamedTensors params, double lr, const std::vector<std::string>& buffers);
  struct Slot {
    Tensor param, step;            // step: int64 [1]
    std::vector<Tensor> buffers;   // in the order of buffer_names_
  };
  NamedTensors params_;
  std::vector<std::string> buffer_names_;
  std::vector<Slot> slots_;
  double lr_;
};

// Unnamed parameters get the names "0", "1", ... (their position).
NamedTensors number_parameters(const std::vector<Tensor>& params);

struct SGDOptions {
  double lr = 0.01, momentum = 0.0, dampening = 0.0, weight_decay = 0.0;
  bool nesterov = false;  // needs momentum > 0 and dampening = 0, as PyTorch
};

class SGD : public Optimizer {
 public:
  SGD(NamedTensors params, SGDOptions options);
  void step() override;
  const char* kind() const override { return "sgd"; }
  SGDOptions options;
};

struct AdamOptions {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double weight_decay = 0.0;  // Adam: L2 added to the gradient; AdamW: decoupled (PyTorch's AdamW default 1e-2)
};

// Adam:  g += wd·p;  m = β1·m + (1−β1)·g;  v = β2·v + (1−β2)·g²;  p −= lr/(1−β1^t) · m / (√v/√(1−β2^t) + eps)
// AdamW: p *= 1 − lr·wd first, then the same without the gradient decay.
class Adam : public Optimizer {
 public:
  Adam(NamedTensors params, AdamOptions options, bool decoupled_weight_decay = false);
  void step() override;
  const char* kind() const override { return decoupled_ ? "adamw" : "adam"; }
  AdamOptions options;

 private:
  bool decoupled_;
};

class AdamW : public Adam {
 public:
  AdamW(NamedTensors params, AdamOptions options) : Adam(std::move(params), options, true) {}
};

// PyTorch's clip_grad_norm_ (norm_type 2): total = ‖(‖g_1‖, ..., ‖g_n‖)‖; when total > max_norm every gradient is
// scaled by max_norm / (total + 1e-6). Returns the total norm before clipping (NaN/inf are returned as they are,
// and then propagate into the gradients, as PyTorch's default error_if_nonfinite = false).
double clip_grad_norm(const std::vector<Tensor>& params, double max_norm);

}  // namespace sfa::nn
