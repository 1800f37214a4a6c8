#include "nn/module.h"

#include <stdexcept>

namespace sfa::nn {

void Module::collect(const std::string& prefix, bool buffers, std::vector<std::pair<std::string, Tensor>>& out) const {
  for (const auto& [name, t] : buffers ? buffers_ : params_) out.emplace_back(prefix + name, t);
  for (const auto& [name, child] : children_) child->collect(prefix + name + ".", buffers, out);
}

std::vector<std::pair<std::string, Tensor>> Module::named_parameters() const {
  std::vector<std::pair<std::string, Tensor>> out;
  collect("", false, out);
  return out;
}

std::vector<std::pair<std::string, Tensor>> Module::named_buffers() const {
  std::vector<std::pair<std::string, Tensor>> out;
  collect("", true, out);
  return out;
}

std::vector<Tensor> Module::parameters() const {
  std::vector<Tensor> out;
  for (auto& [n, t] : named_parameters()) out.push_back(t);
  return out;
}

int64_t Module::parameter_count() const {
  int64_t n = 0;
  for (auto& [name, t] : named_parameters()) n += t.numel();
  return n;
}

void Module::train(bool on) {
  training_ = on;
  for (auto& [name, child] : children_) child->train(on);
}

void Module::zero_grad() {
  for (auto& [name, t] : named_parameters()) {
    Tensor h = t;
    h.zero_grad();
  }
}

void Module::check_child_name(const std::string& name) const {
  for (auto& [n, c] : children_)
    if (n == name) throw std::invalid_argument("register_module: child '" + name + "' registered twice");
}

Tensor Module::register_parameter(const std::string& name, Tensor t) {
  if (!t.defined() || !t.is_floating())
    throw std::invalid_argument("register_parameter: '" + name + "' must be a defined float tensor");
  for (auto& [n, p] : params_)
    if (n == name) throw std::invalid_argument("register_parameter: '" + name + "' registered twice");
  t.set_requires_grad(true);
  params_.emplace_back(name, t);
  return t;
}

Tensor Module::register_buffer(const std::string& name, Tensor t) {
  if (!t.defined()) throw std::invalid_argument("register_buffer: '" + name + "' is undefined");
  buffers_.emplace_back(name, t);
  return t;
}

}  // namespace sfa::nn
