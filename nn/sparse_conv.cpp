#include "nn/sparse_conv.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "nn/kernels/sparse_conv.h"
#include "nn/kernels/sparse_pool.h"
#include "nn/point_ops.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"

namespace sfa::nn {

namespace {

[[noreturn]] void fail(const std::string& layer, const std::string& what) {
  throw std::invalid_argument(layer + ": " + what);
}

void check_input(const std::string& layer, const SparseTensor& x) {
  if (!x.level) fail(layer, "sparse input has no sites");
  if (!x.features.defined() || x.features.dim() != 2 || !x.features.is_floating() ||
      x.features.size(0) != x.level->rows())
    fail(layer, "features must be float [" + std::to_string(x.level->rows()) + ", C], got " +
                    (x.features.defined() ? x.features.str() : std::string("undefined")));
}

int64_t check_weight(const std::string& layer, const SparseTensor& x, const Tensor& w, const Tensor& b,
                     int64_t taps) {
  if (!w.defined() || w.dim() != 3 || w.size(0) != taps || w.size(1) != x.channels())
    fail(layer, "weight must be [" + std::to_string(taps) + ", " + std::to_string(x.channels()) + ", out], got " +
                    (w.defined() ? shape_str(w.shape()) : std::string("undefined")));
  check_same_dtype(layer.c_str(), x.features, w);
  const int64_t cout = w.size(2);
  if (b.defined() && (b.dim() != 1 || b.size(0) != cout || b.dtype() != w.dtype()))
    fail(layer, "bias " + shape_str(b.shape()) + " does not match weight " + shape_str(w.shape()));
  return cout;
}

// One op over `map` (owned by `keep`, captured so it outlives the graph).
Tensor conv_op(const char* name, const KernelMap& map, std::shared_ptr<const SparseLevel> keep, bool transposed,
               const Tensor& x, const Tensor& w, const Tensor& bias) {
  const int64_t cin = w.size(1), cout = w.size(2);
  const int64_t out_rows = transposed ? map.in_rows : map.out_rows;
  Tensor y = Tensor::empty({out_rows, cout}, x.dtype());
  dispatch_float(x.dtype(), name, [&](auto tag) {
    using T = decltype(tag);
    kernels::sparse_conv_forward<T>(map, transposed, x.data<T>(), cin, w.data<T>(),
                                    bias.defined() ? bias.data<T>() : nullptr, cout, y.data<T>());
  });
  std::vector<Tensor> inputs{x, w};
  if (bias.defined()) inputs.push_back(bias);
  if (!needs_graph(inputs)) return y;
  const bool want_x = x.requires_grad(), has_b = bias.defined();
  const Tensor xd = x.detach(), wd = w.detach();
  const KernelMap* mp = &map;
  return record_op(name, y, inputs, [=](const Tensor& gy) {
    (void)keep;
    Tensor gx, gw = Tensor::empty(wd.shape(), wd.dtype()), gb;
    if (has_b) gb = Tensor::empty({cout}, wd.dtype());
    dispatch_float(gy.dtype(), name, [&](auto tag) {
      using T = decltype(tag);
      if (want_x) {
        gx = Tensor::empty(xd.shape(), xd.dtype());
        kernels::sparse_conv_backward_input<T>(*mp, transposed, gy.data<T>(), cout, wd.data<T>(), cin, gx.data<T>());
      }
      kernels::sparse_conv_backward_weight<T>(*mp, transposed, xd.data<T>(), gy.data<T>(), cin, cout,
                                              gw.data<T>(), has_b ? gb.data<T>() : nullptr);
    });
    std::vector<Tensor> grads{gx, gw};
    if (has_b) grads.push_back(gb);
    return grads;
  });
}

void init_weight(Tensor& weight, Tensor& bias, int64_t fan_in, bool with_bias, Rng& rng) {
  kaiming_uniform_(weight, fan_in, std::sqrt(5.0), rng);
  if (!with_bias) return;
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  uniform_(bias, -bound, bound, rng);
}

}  // namespace

SparseTensor submanifold_conv3d(const SparseTensor& x, const Tensor& weight, const Tensor& bias, int64_t kernel,
                                const std::string& layer) {
  check_input(layer, x);
  if (kernel < 1 || kernel % 2 == 0) fail(layer, "kernel must be odd, got " + std::to_string(kernel));
  check_weight(layer, x, weight, bias, kernel * kernel * kernel);
  const KernelMap& map = x.level->submanifold(kernel);
  return {x.level, conv_op("submanifold_conv3d", map, x.level, false, x.features, weight, bias)};
}

SparseTensor sparse_strided_conv3d(const SparseTensor& x, const Tensor& weight, const Tensor& bias,
                                   const std::string& layer) {
  check_input(layer, x);
  check_weight(layer, x, weight, bias, 8);
  const KernelMap& map = x.level->down_map();
  return {x.level->coarser(), conv_op("sparse_strided_conv3d", map, x.level, false, x.features, weight, bias)};
}

SparseTensor sparse_conv_transpose3d(const SparseTensor& coarse, const std::shared_ptr<const SparseLevel>& fine,
                                     const Tensor& weight, const Tensor& bias, const std::string& layer) {
  check_input(layer, coarse);
  if (!fine || fine->coarser() != coarse.level)
    fail(layer, "the coarse input is not on the coarser level of the target sites");
  check_weight(layer, coarse, weight, bias, 8);
  const KernelMap& map = fine->down_map();
  return {fine, conv_op("sparse_conv_transpose3d", map, fine, true, coarse.features, weight, bias)};
}

SparseTensor sparse_max_pool3d(const SparseTensor& x) {
  check_input("sparse_max_pool3d", x);
  const KernelMap& map = x.level->down_map();
  const auto keep = x.level;
  const int64_t C = x.channels();
  Tensor y = Tensor::empty({map.out_rows, C}, x.features.dtype());
  Tensor argmax = Tensor::empty({map.out_rows, C}, DType::I64);
  dispatch_float(y.dtype(), "sparse_max_pool3d", [&](auto tag) {
    using T = decltype(tag);
    kernels::sparse_max_pool_forward<T>(map, x.features.data<T>(), C, y.data<T>(), argmax.data<int64_t>());
  });
  const auto& coarse = x.level->coarser();
  if (!needs_graph({&x.features})) return {coarse, y};
  const DType dt = y.dtype();
  const KernelMap* mp = &map;
  Tensor f = record_op("sparse_max_pool3d", y, {x.features}, [=](const Tensor& gy) {
    (void)keep;
    Tensor gx = Tensor::empty({mp->in_rows, C}, dt);
    dispatch_float(dt, "sparse_max_pool3d backward", [&](auto tag) {
      using T = decltype(tag);
      kernels::sparse_max_pool_backward<T>(*mp, gy.data<T>(), argmax.data<int64_t>(), C, gx.data<T>());
    });
    return std::vector<Tensor>{gx};
  });
  return {coarse, f};
}

SparseTensor sparse_batch_norm_relu(const SparseTensor& x, const BatchNorm1d& bn, bool relu) {
  check_input("sparse_batch_norm_relu", x);
  return x.with(batch_norm_relu(x.features, bn, relu));
}

SparseTensor sparse_relu(const SparseTensor& x) {
  check_input("sparse_relu", x);
  return x.with(relu(x.features));
}

Tensor to_sparse_weight(const Tensor& w, bool transposed) {
  if (!w.defined() || w.dim() != 5 || w.size(2) != w.size(3) || w.size(2) != w.size(4))
    throw std::invalid_argument("to_sparse_weight: expected a cubic dense weight [a, b, k, k, k], got " +
                                (w.defined() ? shape_str(w.shape()) : std::string("undefined")));
  const int64_t a = w.size(0), b = w.size(1), k = w.size(2);
  NoGrad guard;
  Tensor r = reshape(w.detach(), {a, b, k * k * k});
  // Conv3d [out, in, taps] → [taps, in, out]; ConvTranspose3d [in, out, taps] → [taps, in, out].
  return permute(r, transposed ? std::vector<int>{2, 0, 1} : std::vector<int>{2, 1, 0}).clone();
}

SparseConv3d::SparseConv3d(int64_t in, int64_t out, int64_t k, bool with_bias, Rng& rng)
    : in_channels(in), out_channels(out), kernel(k) {
  if (in < 1 || out < 1 || k < 1 || k % 2 == 0) throw std::invalid_argument(name() + ": bad configuration");
  weight = Tensor::empty({k * k * k, in, out});
  if (with_bias) bias = Tensor::empty({out});
  init_weight(weight, bias, in * k * k * k, with_bias, rng);
  register_parameter("weight", weight);
  if (with_bias) register_parameter("bias", bias);
}

std::string SparseConv3d::name() const {
  return "SparseConv3d(" + std::to_string(in_channels) + "->" + std::to_string(out_channels) + ", k" +
         std::to_string(kernel) + ")";
}

SparseTensor SparseConv3d::forward(const SparseTensor& x) const {
  return submanifold_conv3d(x, weight, bias, kernel, name());
}

SparseStridedConv3d::SparseStridedConv3d(int64_t in, int64_t out, bool with_bias, Rng& rng)
    : in_channels(in), out_channels(out) {
  if (in < 1 || out < 1) throw std::invalid_argument(name() + ": bad configuration");
  weight = Tensor::empty({8, in, out});
  if (with_bias) bias = Tensor::empty({out});
  init_weight(weight, bias, in * 8, with_bias, rng);
  register_parameter("weight", weight);
  if (with_bias) register_parameter("bias", bias);
}

std::string SparseStridedConv3d::name() const {
  return "SparseStridedConv3d(" + std::to_string(in_channels) + "->" + std::to_string(out_channels) + ", k2, s2)";
}

SparseTensor SparseStridedConv3d::forward(const SparseTensor& x) const {
  return sparse_strided_conv3d(x, weight, bias, name());
}

SparseConvTranspose3d::SparseConvTranspose3d(int64_t in, int64_t out, bool with_bias, Rng& rng)
    : in_channels(in), out_channels(out) {
  if (in < 1 || out < 1) throw std::invalid_argument(name() + ": bad configuration");
  weight = Tensor::empty({8, in, out});
  if (with_bias) bias = Tensor::empty({out});
  init_weight(weight, bias, out * 8, with_bias, rng);  // fan_in as PyTorch computes it for ConvTranspose3d
  register_parameter("weight", weight);
  if (with_bias) register_parameter("bias", bias);
}

std::string SparseConvTranspose3d::name() const {
  return "SparseConvTranspose3d(" + std::to_string(in_channels) + "->" + std::to_string(out_channels) + ", k2, s2)";
}

SparseTensor SparseConvTranspose3d::forward(const SparseTensor& coarse,
                                            const std::shared_ptr<const SparseLevel>& fine) const {
  return sparse_conv_transpose3d(coarse, fine, weight, bias, name());
}

}  // namespace sfa::nn
