#include "nn/norm_ops.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "nn/kernels/norm.h"
#include "tensor/autograd.h"

namespace sfa::nn {

namespace {

[[noreturn]] void fail(const std::string& layer, const std::string& what) {
  throw std::invalid_argument(layer + ": " + what);
}

void check_affine(const std::string& layer, const Tensor& x, const Tensor& p, const char* what, int64_t size) {
  if (!p.defined()) return;
  if (p.dim() != 1 || p.size(0) != size || p.dtype() != x.dtype())
    fail(layer, std::string(what) + " " + shape_str(p.shape()) + " does not match input " + shape_str(x.shape()) +
                    " (expected [" + std::to_string(size) + "], " + dtype_name(x.dtype()) + ")");
}

std::vector<Tensor> defined_of(std::initializer_list<Tensor> ts) {
  std::vector<Tensor> out;
  for (const Tensor& t : ts)
    if (t.defined()) out.push_back(t);
  return out;
}

template <typename T>
const T* ptr_or_null(const Tensor& t) {
  return t.defined() ? t.data<T>() : nullptr;
}

// Gradients in record_op's input order (x, then gamma and beta where defined).
std::vector<Tensor> grads_of(const Tensor& gx, const Tensor& gamma, const Tensor& ggamma, const Tensor& beta,
                             const Tensor& gbeta) {
  std::vector<Tensor> g{gx};
  if (gamma.defined()) g.push_back(gamma.requires_grad() ? ggamma : Tensor());
  if (beta.defined()) g.push_back(beta.requires_grad() ? gbeta : Tensor());
  return g;
}

}  // namespace

Tensor batch_norm(const Tensor& x, const Tensor& gamma, const Tensor& beta, Tensor running_mean, Tensor running_var,
                  bool training, double momentum, double eps, const std::string& layer) {
  if (!x.defined() || !x.is_floating()) fail(layer, "input must be a float32/float64 tensor");
  if (x.dim() < 2) fail(layer, "expected input [N, C, *], got " + shape_str(x.shape()));
  const int64_t N = x.size(0), C = x.size(1), S = x.numel() / std::max<int64_t>(N * C, 1);
  check_affine(layer, x, gamma, "weight", C);
  check_affine(layer, x, beta, "bias", C);
  check_affine(layer, x, running_mean, "running_mean", C);
  check_affine(layer, x, running_var, "running_var", C);
  if (running_mean.defined() != running_var.defined()) fail(layer, "running_mean and running_var go together");
  const bool batch_stats = training || !running_mean.defined();
  if (batch_stats && N * S < 2)
    fail(layer, "expected more than 1 value per channel when training, got input " + shape_str(x.shape()));
  Tensor mean = Tensor::empty({C}, x.dtype()), invstd = Tensor::empty({C}, x.dtype());
  Tensor y = Tensor::empty(x.shape(), x.dtype());
  dispatch_float(x.dtype(), "batch_norm", [&](auto tag) {
    using T = decltype(tag);
    T* m = mean.data<T>();
    T* is = invstd.data<T>();
    if (batch_stats) {
      std::vector<T> var(C);
      kernels::batch_norm_stats<T>(N, C, S, x.data<T>(), m, var.data());
      for (int64_t c = 0; c < C; ++c) is[c] = static_cast<T>(1.0 / std::sqrt(static_cast<double>(var[c]) + eps));
      if (training && running_mean.defined())
        kernels::batch_norm_update_running<T>(C, N * S, m, var.data(), momentum, running_mean.data<T>(),
                                              running_var.data<T>());
    } else {
      const T* rm = running_mean.data<T>();
      const T* rv = running_var.data<T>();
      for (int64_t c = 0; c < C; ++c) {
        m[c] = rm[c];
        is[c] = static_cast<T>(1.0 / std::sqrt(static_cast<double>(rv[c]) + eps));
      }
    }
    kernels::batch_norm_apply<T>(N, C, S, x.data<T>(), m, is, ptr_or_null<T>(gamma), ptr_or_null<T>(beta),
                                 y.data<T>());
  });
  return record_op("batch_norm", y, defined_of({x, gamma, beta}), [=](const Tensor& gy) {
    Tensor gx = Tensor::empty(x.shape(), x.dtype()), ggamma, gbeta;
    if (gamma.defined()) ggamma = Tensor::empty({C}, x.dtype());
    if (beta.defined()) gbeta = Tensor::empty({C}, x.dtype());
    dispatch_float(x.dtype(), "batch_norm backward", [&](auto tag) {
      using T = decltype(tag);
      std::vector<T> scratch_gamma(C), scratch_beta(C);  // outputs for parameters that are absent
      kernels::batch_norm_backward<T>(N, C, S, x.data<T>(), gy.data<T>(), mean.data<T>(), invstd.data<T>(),
                                      ptr_or_null<T>(gamma), batch_stats, gx.data<T>(),
                                      ggamma.defined() ? ggamma.data<T>() : scratch_gamma.data(),
                                      gbeta.defined() ? gbeta.data<T>() : scratch_beta.data());
    });
    return grads_of(gx, gamma, ggamma, beta, gbeta);
  });
}

Tensor layer_norm(const Tensor& x, const Tensor& gamma, const Tensor& beta, double eps, const std::string& layer) {
  if (!x.defined() || !x.is_floating()) fail(layer, "input must be a float32/float64 tensor");
  if (x.dim() < 1 || x.size(-1) < 1) fail(layer, "expected input [..., D], got " + shape_str(x.shape()));
  const int64_t D = x.size(-1), M = x.numel() / D;
  check_affine(layer, x, gamma, "weight", D);
  check_affine(layer, x, beta, "bias", D);
  Tensor mean = Tensor::empty({M}, x.dtype()), invstd = Tensor::empty({M}, x.dtype());
  Tensor y = Tensor::empty(x.shape(), x.dtype());
  dispatch_float(x.dtype(), "layer_norm", [&](auto tag) {
    using T = decltype(tag);
    kernels::layer_norm_forward<T>(M, D, x.data<T>(), ptr_or_null<T>(gamma), ptr_or_null<T>(beta), eps,
                                   y.data<T>(), mean.data<T>(), invstd.data<T>());
  });
  return record_op("layer_norm", y, defined_of({x, gamma, beta}), [=](const Tensor& gy) {
    Tensor gx = Tensor::empty(x.shape(), x.dtype()), ggamma, gbeta;
    if (gamma.defined()) ggamma = Tensor::empty({D}, x.dtype());
    if (beta.defined()) gbeta = Tensor::empty({D}, x.dtype());
    dispatch_float(x.dtype(), "layer_norm backward", [&](auto tag) {
      using T = decltype(tag);
      std::vector<T> scratch(2 * D);
      kernels::layer_norm_backward<T>(M, D, x.data<T>(), gy.data<T>(), mean.data<T>(), invstd.data<T>(),
                                      ptr_or_null<T>(gamma), gx.data<T>(),
                                      ggamma.defined() ? ggamma.data<T>() : scratch.data(),
                                      gbeta.defined() ? gbeta.data<T>() : scratch.data() + D);
    });
    return grads_of(gx, gamma, ggamma, beta, gbeta);
  });
}

Tensor group_norm(const Tensor& x, int64_t groups, const Tensor& gamma, const Tensor& beta, double eps,
                  const std::string& layer) {
  if (!x.defined() || !x.is_floating()) fail(layer, "input must be a float32/float64 tensor");
  if (x.dim() < 2) fail(layer, "expected input [N, C, *], got " + shape_str(x.shape()));
  const int64_t N = x.size(0), C = x.size(1), S = x.numel() / std::max<int64_t>(N * C, 1);
  if (groups < 1 || C % groups != 0)
    fail(layer, std::to_string(groups) + " groups do not divide the " + std::to_string(C) + " channels of input " +
                    shape_str(x.shape()));
  check_affine(layer, x, gamma, "weight", C);
  check_affine(layer, x, beta, "bias", C);
  Tensor mean = Tensor::empty({N * groups}, x.dtype()), invstd = Tensor::empty({N * groups}, x.dtype());
  Tensor y = Tensor::empty(x.shape(), x.dtype());
  dispatch_float(x.dtype(), "group_norm", [&](auto tag) {
    using T = decltype(tag);
    kernels::group_norm_forward<T>(N, C, S, groups, x.data<T>(), ptr_or_null<T>(gamma), ptr_or_null<T>(beta), eps,
                                   y.data<T>(), mean.data<T>(), invstd.data<T>());
  });
  return record_op("group_norm", y, defined_of({x, gamma, beta}), [=](const Tensor& gy) {
    Tensor gx = Tensor::empty(x.shape(), x.dtype()), ggamma, gbeta;
    if (gamma.defined()) ggamma = Tensor::empty({C}, x.dtype());
    if (beta.defined()) gbeta = Tensor::empty({C}, x.dtype());
    dispatch_float(x.dtype(), "group_norm backward", [&](auto tag) {
      using T = decltype(tag);
      std::vector<T> scratch(2 * C);
      kernels::group_norm_backward<T>(N, C, S, groups, x.data<T>(), gy.data<T>(), mean.data<T>(), invstd.data<T>(),
                                      ptr_or_null<T>(gamma), gx.data<T>(),
                                      ggamma.defined() ? ggamma.data<T>() : scratch.data(),
                                      gbeta.defined() ? gbeta.data<T>() : scratch.data() + C);
    });
    return grads_of(gx, gamma, ggamma, beta, gbeta);
  });
}

}  // namespace sfa::nn
