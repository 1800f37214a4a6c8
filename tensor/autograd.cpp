#include "tensor/autograd.h"

#include <unordered_map>
#include <unordered_set>

#include "tensor/ops.h"

namespace sfa {

namespace {
thread_local bool g_grad_enabled = true;

std::shared_ptr<Node> edge_of(const Tensor& t) {
  TensorImpl* impl = t.impl();
  if (impl->grad_fn) return impl->grad_fn;
  if (!impl->accumulate) {
    auto acc = std::make_shared<Node>();
    acc->name = "accumulate_grad";
    acc->is_accumulator = true;
    acc->leaf = t.impl_ptr();
    impl->accumulate = std::move(acc);
  }
  return impl->accumulate;
}

void accumulate_into_leaf(Node* acc, const Tensor& g) {
  auto leaf = acc->leaf.lock();
  if (!leaf) return;  // the leaf died; nobody can read its gradient
  Tensor& slot = leaf->grad;
  slot = slot.defined() ? add(slot, g) : g.clone();
}
}  // namespace

bool grad_enabled() { return g_grad_enabled; }
void set_grad_enabled(bool on) { g_grad_enabled = on; }

bool needs_graph(std::initializer_list<const Tensor*> inputs) {
  if (!g_grad_enabled) return false;
  for (const Tensor* t : inputs)
    if (t->requires_grad()) return true;
  return false;
}
bool needs_graph(const std::vector<Tensor>& inputs) {
  if (!g_grad_enabled) return false;
  for (const Tensor& t : inputs)
    if (t.requires_grad()) return true;
  return false;
}

Tensor record_op(const char* name, Tensor out, const std::vector<Tensor>& inputs, BackwardFn backward) {
  if (!needs_graph(inputs)) return out;
  auto node = std::make_shared<Node>();
  node->name = name;
  node->next.reserve(inputs.size());
  for (const Tensor& in : inputs) {
    node->next.push_back(in.requires_grad() ? edge_of(in) : nullptr);
    node->input_shapes.push_back(in.shape());
  }
  node->backward = std::move(backward);
  out.impl()->grad_fn = std::move(node);
  out.impl()->requires_grad = true;
  return out;
}

void Tensor::backward(const Tensor& grad_in) const {
  check_defined("backward");
  if (!requires_grad())
    throw std::invalid_argument("backward: tensor " + shape_str(shape()) +
                                " does not require grad (no input on its path has requires_grad)");
  Tensor g = grad_in;
  if (!g.defined()) {
    if (numel() != 1)
      throw std::invalid_argument("backward: a gradient must be given for a non-scalar output of shape " +
                                  shape_str(shape()));
    g = Tensor::ones(shape(), dtype());
  } else if (g.shape() != shape() || g.dtype() != dtype()) {
    throw std::invalid_argument("backward: gradient " + g.str() + " does not match output " + str());
  }
  NoGrad no_grad;  // the sweep itself records nothing
  if (!impl_->grad_fn) {
    accumulate_into_leaf(edge_of(*this).get(), g);
    return;
  }
  const std::shared_ptr<Node> root = impl_->grad_fn;
  if (root->freed)
    throw std::runtime_error(std::string("backward: the graph through '") + root->name +
                             "' was already freed by an earlier backward(); run the forward pass again");

  // Iterative post-order DFS → topological order (inputs before the nodes that use them). `order` also keeps
  // every node alive until the sweep ends, since freeing a node drops its edges.
  std::vector<std::shared_ptr<Node>> order;
  std::unordered_set<Node*> seen{root.get()};
  std::vector<std::pair<std::shared_ptr<Node>, size_t>> stack;
  stack.emplace_back(root, 0);
  while (!stack.empty()) {
    auto& top = stack.back();
    if (top.second < top.first->next.size()) {
      std::shared_ptr<Node> nx = top.first->next[top.second++];
      if (nx && seen.insert(nx.get()).second) stack.emplace_back(std::move(nx), 0);
    } else {
      order.push_back(std::move(top.first));
      stack.pop_back();
    }
  }

  std::unordered_map<Node*, Tensor> pending;
  pending[root.get()] = g;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    Node* node = it->get();
    auto found = pending.find(node);
    if (found == pending.end()) continue;
    Tensor gout = std::move(found->second);
    pending.erase(found);
    if (node->is_accumulator) {
      accumulate_into_leaf(node, gout);
      continue;
    }
    if (node->freed)
      throw std::runtime_error(std::string("backward: the graph through '") + node->name +
                               "' was already freed by an earlier backward(); run the forward pass again");
    std::vector<Tensor> gin = node->backward(gout);
    if (gin.size() != node->next.size())
      throw std::logic_error(std::string(node->name) + " backward returned " + std::to_string(gin.size()) +
                             " gradients for " + std::to_string(node->next.size()) + " inputs");
    for (size_t i = 0; i < gin.size(); ++i) {
      if (!node->next[i] || !gin[i].defined()) continue;
      if (gin[i].shape() != node->input_shapes[i])
        throw std::logic_error(std::string(node->name) + " backward gave gradient " + shape_str(gin[i].shape()) +
                               " for input " + shape_str(node->input_shapes[i]));
      Tensor& slot = pending[node->next[i].get()];
      slot = slot.defined() ? add(slot, gin[i]) : gin[i];
    }
    // Free this node: its saved tensors and edges go now, not when the output tensor dies.
    node->backward = nullptr;
    node->next.clear();
    node->freed = true;
  }
}

}  // namespace sfa
