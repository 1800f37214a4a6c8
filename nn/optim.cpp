#include "nn/optim.h"

#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include "tensor/autograd.h"

namespace sfa::nn {

NamedTensors number_parameters(const std::vector<Tensor>& params) {
  NamedTensors out;
  for (size_t i = 0; i < params.size(); ++i) out.emplace_back(std::to_string(i), params[i]);
  return out;
}

Optimizer::Optimizer(NamedTensors params, double lr, const std::vector<std::string>& buffers)
    : params_(std::move(params)), buffer_names_(buffers), lr_(lr) {
  std::set<std::string> seen;
  for (auto& [name, p] : params_) {
    if (!p.defined() || !p.is_floating())
      throw std::invalid_argument("optimizer: parameter '" + name + "' must be a defined float tensor");
    if (!seen.insert(name).second)  // names key the saved state
      throw std::invalid_argument("optimizer: parameter name '" + name + "' appears twice");
    Slot s;
    s.param = p;
    s.step = Tensor::zeros({1}, DType::I64);
    for (size_t b = 0; b < buffers.size(); ++b) s.buffers.push_back(Tensor::zeros(p.shape(), p.dtype()));
    slots_.push_back(std::move(s));
  }
}

void Optimizer::zero_grad() {
  for (auto& [name, p] : params_) {
    Tensor h = p;
    h.zero_grad();
  }
}

NamedTensors Optimizer::state() const {
  NamedTensors out;
  for (size_t i = 0; i < slots_.size(); ++i) {
    out.emplace_back(params_[i].first + ".step", slots_[i].step);
    for (size_t b = 0; b < buffer_names_.size(); ++b)
      out.emplace_back(params_[i].first + "." + buffer_names_[b], slots_[i].buffers[b]);
  }
  return out;
}

void Optimizer::load_state(const NamedTensors& saved, const std::string& what) {
  NamedTensors mine = state();
  std::vector<std::string> problems;
  std::vector<const Tensor*> source(mine.size(), nullptr);
  for (size_t i = 0; i < mine.size(); ++i) {
    for (auto& [n, t] : saved)
      if (n == mine[i].first) source[i] = &t;
    if (!source[i]) {
      problems.push_back("missing '" + mine[i].first + "'");
    } else if (source[i]->shape() != mine[i].second.shape() || source[i]->dtype() != mine[i].second.dtype()) {
      problems.push_back("'" + mine[i].first + "' is " + dtype_name(source[i]->dtype()) + " " +
                         shape_str(source[i]->shape()) + ", expected " + dtype_name(mine[i].second.dtype()) + " " +
                         shape_str(mine[i].second.shape()));
    }
  }
  for (auto& [n, t] : saved) {
    bool known = false;
    for (auto& [m, u] : mine) known = known || m == n;
    if (!known) problems.push_back("unexpected '" + n + "'");
  }
  if (!problems.empty()) {
    std::string msg = what + ": does not match this " + kind() + " optimizer (" + std::to_string(problems.size()) +
                      " problems):";
    for (auto& p : problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }
  for (size_t i = 0; i < mine.size(); ++i)
    dispatch_all(mine[i].second.dtype(), [&](auto tag) {
      using T = decltype(tag);
      Tensor dst = mine[i].second;
      std::memcpy(dst.data<T>(), source[i]->data<T>(), dst.numel() * sizeof(T));
    });
}

// ---- SGD --------------------------------------------------------------------------------------------------

SGD::SGD(NamedTensors params, SGDOptions o)
    : Optimizer(std::move(params), o.lr, o.momentum != 0.0 ? std::vector<std::string>{"momentum_buffer"}
                                                            : std::vector<std::string>{}),
      options(o) {
  if (o.lr < 0 || o.momentum < 0 || o.weight_decay < 0)
    throw std::invalid_argument("SGD: lr, momentum and weight_decay must be >= 0");
  if (o.nesterov && (o.momentum <= 0 || o.dampening != 0))
    throw std::invalid_argument("SGD: nesterov momentum requires a momentum and zero dampening");
}

void SGD::step() {
  NoGrad ng;
  for (Slot& s : slots_) {
    Tensor g = s.param.grad();
    if (!g.defined()) continue;
    int64_t& t = s.step.data<int64_t>()[0];
    dispatch_float(s.param.dtype(), "SGD", [&](auto tag) {
      using T = decltype(tag);
      T* p = s.param.data<T>();
      const T* gp = g.data<T>();
      T* buf = s.buffers.empty() ? nullptr : s.buffers[0].data<T>();
      const T wd = (T)options.weight_decay, m = (T)options.momentum, damp = (T)(1.0 - options.dampening);
      const T neg_lr = (T)(-lr_);
      for (int64_t i = 0; i < s.param.numel(); ++i) {
        T d = options.weight_decay != 0 ? gp[i] + wd * p[i] : gp[i];
        if (buf) {
          buf[i] = t == 0 ? d : buf[i] * m + damp * d;  // PyTorch: the first buffer is the gradient itself
          d = options.nesterov ? d + m * buf[i] : buf[i];
        }
        p[i] = p[i] + neg_lr * d;
      }
    });
    ++t;
  }
}

// ---- Adam / AdamW -----------------------------------------------------------------------------------------

Adam::Adam(NamedTensors params, AdamOptions o, bool decoupled)
    : Optimizer(std::move(params), o.lr, {"exp_avg", "exp_avg_sq"}), options(o), decoupled_(decoupled) {
  if (o.lr < 0 || o.eps < 0 || o.weight_decay < 0 || !(o.beta1 >= 0 && o.beta1 < 1) || !(o.beta2 >= 0 && o.beta2 < 1))
    throw std::invalid_argument(std::string(kind()) + ": needs lr, eps, weight_decay >= 0 and betas in [0, 1)");
}

void Adam::step() {
  NoGrad ng;
  for (Slot& s : slots_) {
    Tensor g = s.param.grad();
    if (!g.defined()) continue;
    const int64_t t = ++s.step.data<int64_t>()[0];
    const double bc1 = 1.0 - std::pow(options.beta1, (double)t);
    const double bc2_sqrt = std::sqrt(1.0 - std::pow(options.beta2, (double)t));
    dispatch_float(s.param.dtype(), kind(), [&](auto tag) {
      using T = decltype(tag);
      T* p = s.param.data<T>();
      const T* gp = g.data<T>();
      T* m = s.buffers[0].data<T>();
      T* v = s.buffers[1].data<T>();
      const T b1 = (T)options.beta1, b2 = (T)options.beta2, a1 = (T)(1.0 - options.beta1), a2 = (T)(1.0 - options.beta2);
      const T wd = (T)options.weight_decay, eps = (T)options.eps, bc2s = (T)bc2_sqrt;
      const T neg_step = (T)(-lr_ / bc1), decay = (T)(1.0 - lr_ * options.weight_decay);
      const bool coupled_wd = !decoupled_ && options.weight_decay != 0, decoupled_wd = decoupled_;
      for (int64_t i = 0; i < s.param.numel(); ++i) {
        if (decoupled_wd) p[i] = p[i] * decay;
        const T gi = coupled_wd ? gp[i] + wd * p[i] : gp[i];
        m[i] = m[i] * b1 + a1 * gi;
        v[i] = v[i] * b2 + a2 * gi * gi;
        const T denom = std::sqrt(v[i]) / bc2s + eps;
        p[i] = p[i] + neg_step * m[i] / denom;
      }
    });
  }
}

// ---- clipping ---------------------------------------------------------------------------------------------

double clip_grad_norm(const std::vector<Tensor>& params, double max_norm) {
  NoGrad ng;
  double total_sq = 0;
  std::vector<Tensor> grads;
  for (const Tensor& p : params) {
    Tensor g = p.grad();
    if (!g.defined()) continue;
    grads.push_back(g);
    total_sq += dispatch_float(g.dtype(), "clip_grad_norm", [&](auto tag) {
      using T = decltype(tag);
      const T* gp = g.data<T>();
      double s = 0;
      for (int64_t i = 0; i < g.numel(); ++i) s += (double)gp[i] * gp[i];
      return s;
    });
  }
  const double total = std::sqrt(total_sq);
  const double coef = max_norm / (total + 1e-6);
  if (!(coef < 1.0) && std::isfinite(total)) return total;
  for (Tensor& g : grads)
    dispatch_float(g.dtype(), "clip_grad_norm", [&](auto tag) {
      using T = decltype(tag);
      T* gp = g.data<T>();
      for (int64_t i = 0; i < g.numel(); ++i) gp[i] = gp[i] * (T)coef;
    });
  return total;
}

}  // namespace sfa::nn
