// nn::Module: a tree of named parameters and buffers (PyTorch naming: "enc.1.attn.q.weight"), train/eval mode.
// A layer keeps its tensors as members *and* registers them once; registration stores a handle to the same
// storage, so checkpoint loading and in-place buffer updates (running statistics) must write into the existing
// tensors' data, never rebind the members. Each layer's forward is its own non-virtual function.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tensor/tensor.h"

namespace sfa::nn {

class Module {
 public:
  virtual ~Module() = default;

  std::vector<std::pair<std::string, Tensor>> named_parameters() const;  // recursive, registration order
  std::vector<std::pair<std::string, Tensor>> named_buffers() const;
  std::vector<Tensor> parameters() const;
  int64_t parameter_count() const;

  void train(bool on = true);  // recursive
  void eval() { train(false); }
  bool is_training() const { return training_; }
  void zero_grad();

 protected:
  Tensor register_parameter(const std::string& name, Tensor t);  // marks it requires_grad
  Tensor register_buffer(const std::string& name, Tensor t);
  template <class M>
  std::shared_ptr<M> register_module(const std::string& name, std::shared_ptr<M> m) {
    check_child_name(name);
    children_.emplace_back(name, m);
    return m;
  }

 private:
  void check_child_name(const std::string& name) const;  // throws on a repeated child name
  void collect(const std::string& prefix, bool buffers, std::vector<std::pair<std::string, Tensor>>& out) const;
  std::vector<std::pair<std::string, Tensor>> params_, buffers_;
  std::vector<std::pair<std::string, std::shared_ptr<Module>>> children_;
  bool training_ = true;
};

}  // namespace sfa::nn
