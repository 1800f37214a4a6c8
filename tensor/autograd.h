// Reverse-mode autograd. An op computes its result, then `record_op` attaches one Node holding the edges to its
// inputs' nodes and a backward lambda written right beside the forward. The lambda captures only what the
// backward needs (so an input whose value is not needed is not kept alive). `Tensor::backward` walks the graph in
// an iterative topological order (no recursion), accumulates fan-out gradients, and frees every node it passes.
#pragma once
#include <functional>
#include <initializer_list>
#include <memory>
#include <vector>

#include "tensor/tensor.h"

namespace sfa {

// Given d(loss)/d(output), return d(loss)/d(input_i) for every input (an undefined Tensor where none is needed).
using BackwardFn = std::function<std::vector<Tensor>(const Tensor& grad_out)>;

struct Node {
  const char* name = "";
  std::vector<std::shared_ptr<Node>> next;  // per input: its producer or leaf accumulator; null = no gradient
  std::vector<Shape> input_shapes;          // to check what the backward returns
  BackwardFn backward;
  std::weak_ptr<TensorImpl> leaf;           // set on a leaf's accumulator node only
  bool is_accumulator = false;
  bool freed = false;                       // backward already ran through this node
};

// Whether ops record graph nodes (thread-local; on by default).
bool grad_enabled();
void set_grad_enabled(bool on);

// RAII: no graph is recorded while alive (inference, optimizer updates, gradient checks).
class NoGrad {
 public:
  NoGrad() : prev_(grad_enabled()) { set_grad_enabled(false); }
  ~NoGrad() { set_grad_enabled(prev_); }
  NoGrad(const NoGrad&) = delete;
  NoGrad& operator=(const NoGrad&) = delete;

 private:
  bool prev_;
};

// True when recording is on and some input requires grad.
bool needs_graph(std::initializer_list<const Tensor*> inputs);
bool needs_graph(const std::vector<Tensor>& inputs);

// Attach a node to `out` when needs_graph(inputs); returns `out` (now requiring grad) either way.
Tensor record_op(const char* name, Tensor out, const std::vector<Tensor>& inputs, BackwardFn backward);

}  // namespace sfa
