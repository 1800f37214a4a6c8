#include "nn/conv.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "nn/kernels/conv3d.h"
#include "nn/kernels/conv3d_transpose.h"
#include "nn/kernels/pool3d.h"
#include "tensor/autograd.h"

namespace sfa::nn {

namespace {

[[noreturn]] void fail(const std::string& layer, const std::string& what) {
  throw std::invalid_argument(layer + ": " + what);
}

void check_input5(const std::string& layer, const Tensor& x) {
  if (!x.defined()) fail(layer, "input is undefined");
  if (!x.is_floating()) fail(layer, "input must be float32 or float64, got int64");
  if (x.dim() != 5) fail(layer, "expected input [N, C, D, H, W], got " + shape_str(x.shape()));
}

// Cubic kernel weight whose channel dim `ch_dim` must equal the input's channels; bias (if any) [out].
int64_t check_weight(const std::string& layer, const Tensor& x, const Tensor& w, const Tensor& bias, int ch_dim,
                     int64_t out_channels_dim) {
  if (!w.defined() || w.dim() != 5 || w.size(2) != w.size(3) || w.size(2) != w.size(4))
    fail(layer, "weight must be [C, C, k, k, k], got " + (w.defined() ? shape_str(w.shape()) : "undefined"));
  if (w.dtype() != x.dtype())
    fail(layer, std::string("weight is ") + dtype_name(w.dtype()) + " but input is " + dtype_name(x.dtype()));
  if (w.size(ch_dim) != x.size(1))
    fail(layer, "input " + shape_str(x.shape()) + " has " + std::to_string(x.size(1)) +
                    " channels but weight " + shape_str(w.shape()) + " expects " + std::to_string(w.size(ch_dim)));
  const int64_t cout = w.size(static_cast<int>(out_channels_dim));
  if (bias.defined() && (bias.dim() != 1 || bias.size(0) != cout || bias.dtype() != x.dtype()))
    fail(layer, "bias " + shape_str(bias.shape()) + " does not match weight " + shape_str(w.shape()));
  return cout;
}

// The defined tensors among (x, w, bias), for record_op, and the bias gradient slot.
std::vector<Tensor> op_inputs(const Tensor& x, const Tensor& w, const Tensor& bias) {
  std::vector<Tensor> in{x, w};
  if (bias.defined()) in.push_back(bias);
  return in;
}

// The kernels of one convolution kind: Conv3d and ConvTranspose3d share the op below.
struct ConvKernels {
  template <class T, class G> static void forward(const G& g, const T* x, const T* w, const T* b, T* y) {
    kernels::conv3d_forward<T>(g, x, w, b, y);
  }
  template <class T, class G> static void backward_input(const G& g, const T* gy, const T* w, T* gx) {
    kernels::conv3d_backward_input<T>(g, gy, w, gx);
  }
  template <class T, class G> static void backward_weight(const G& g, const T* x, const T* gy, T* gw, T* gb) {
    kernels::conv3d_backward_weight<T>(g, x, gy, gw, gb);
  }
};
struct ConvTransposeKernels {
  template <class T, class G> static void forward(const G& g, const T* x, const T* w, const T* b, T* y) {
    kernels::conv_transpose3d_forward<T>(g, x, w, b, y);
  }
  template <class T, class G> static void backward_input(const G& g, const T* gy, const T* w, T* gx) {
    kernels::conv_transpose3d_backward_input<T>(g, gy, w, gx);
  }
  template <class T, class G> static void backward_weight(const G& g, const T* x, const T* gy, T* gw, T* gb) {
    kernels::conv_transpose3d_backward_weight<T>(g, x, gy, gw, gb);
  }
};

// Forward through K's kernels, then one node whose backward computes only the gradients that are wanted.
template <class K, class Geometry>
Tensor conv_op(const char* name, const Geometry& g, const Tensor& x, const Tensor& weight, const Tensor& bias) {
  Tensor y = Tensor::empty({g.batch, g.out_channels, g.out_d, g.out_h, g.out_w}, x.dtype());
  dispatch_float(x.dtype(), name, [&](auto tag) {
    using T = decltype(tag);
    K::template forward<T>(g, x.data<T>(), weight.data<T>(), bias.defined() ? bias.data<T>() : nullptr,
                           y.data<T>());
  });
  const bool want_x = x.requires_grad(), want_w = weight.requires_grad(), has_b = bias.defined();
  const bool want_b = has_b && bias.requires_grad();
  return record_op(name, y, op_inputs(x, weight, bias), [=](const Tensor& gy) {
    Tensor gx, gw, gb;
    dispatch_float(gy.dtype(), name, [&](auto tag) {
      using T = decltype(tag);
      if (want_x) {
        gx = Tensor::empty(x.shape(), x.dtype());
        K::template backward_input<T>(g, gy.data<T>(), weight.data<T>(), gx.data<T>());
      }
      if (want_w || want_b) {
        gw = Tensor::empty(weight.shape(), x.dtype());
        if (has_b) gb = Tensor::empty({g.out_channels}, x.dtype());
        K::template backward_weight<T>(g, x.data<T>(), gy.data<T>(), gw.data<T>(), has_b ? gb.data<T>() : nullptr);
      }
    });
    std::vector<Tensor> grads{gx, want_w ? gw : Tensor()};
    if (has_b) grads.push_back(want_b ? gb : Tensor());
    return grads;
  });
}

}  // namespace

Tensor conv3d(const Tensor& x, const Tensor& weight, const Tensor& bias, int64_t stride, int64_t padding,
              const std::string& layer) {
  check_input5(layer, x);
  const int64_t cout = check_weight(layer, x, weight, bias, 1, 0);
  const auto g = kernels::Conv3dGeometry::make(layer, x.size(0), x.size(1), cout, x.size(2), x.size(3), x.size(4),
                                               weight.size(2), stride, padding);
  return conv_op<ConvKernels>("conv3d", g, x, weight, bias);
}

Tensor conv_transpose3d(const Tensor& x, const Tensor& weight, const Tensor& bias, int64_t stride, int64_t padding,
                        int64_t output_padding, const std::string& layer) {
  check_input5(layer, x);
  const int64_t cout = check_weight(layer, x, weight, bias, 0, 1);
  const auto g = kernels::ConvTranspose3dGeometry::make(layer, x.size(0), x.size(1), cout, x.size(2), x.size(3),
                                                        x.size(4), weight.size(2), stride, padding, output_padding);
  return conv_op<ConvTransposeKernels>("conv_transpose3d", g, x, weight, bias);
}

Tensor max_pool3d(const Tensor& x, int64_t kernel, int64_t stride, const std::string& layer) {
  check_input5(layer, x);
  const auto g = kernels::MaxPool3dGeometry::make(layer, x.size(0), x.size(1), x.size(2), x.size(3), x.size(4),
                                                  kernel, stride);
  Tensor y = Tensor::empty({g.batch, g.channels, g.out_d, g.out_h, g.out_w}, x.dtype());
  Tensor argmax = Tensor::empty(y.shape(), DType::I64);
  dispatch_float(x.dtype(), "max_pool3d", [&](auto tag) {
    using T = decltype(tag);
    kernels::max_pool3d_forward<T>(g, x.data<T>(), y.data<T>(), argmax.data<int64_t>());
  });
  const Shape in_shape = x.shape();
  const DType dtype = x.dtype();
  return record_op("max_pool3d", y, {x}, [=](const Tensor& gy) {
    Tensor gx = Tensor::empty(in_shape, dtype);
    dispatch_float(dtype, "max_pool3d backward", [&](auto tag) {
      using T = decltype(tag);
      kernels::max_pool3d_backward<T>(g, gy.data<T>(), argmax.data<int64_t>(), gx.data<T>());
    });
    return std::vector<Tensor>{gx};
  });
}

// ---- layers ----

namespace {

// PyTorch's default initialisation of both conv layers, drawn weight first: kaiming_uniform(a = sqrt 5), then
// the bias U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
Tensor conv_weight(const Shape& shape, int64_t fan_in, Rng& rng) {
  Tensor w = Tensor::empty(shape);
  kaiming_uniform_(w, fan_in, std::sqrt(5.0), rng);
  return w;
}

Tensor conv_bias(int64_t cout, int64_t fan_in, Rng& rng) {
  Tensor b = Tensor::empty({cout});
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  uniform_(b, -bound, bound, rng);
  return b;
}

}  // namespace

Conv3d::Conv3d(int64_t cin, int64_t cout, int64_t k, int64_t s, int64_t p, bool with_bias, Rng& rng)
    : in_channels(cin), out_channels(cout), kernel(k), stride(s), padding(p) {
  if (cin < 1 || cout < 1 || k < 1 || s < 1 || p < 0) throw std::invalid_argument(name() + ": bad configuration");
  weight = conv_weight({cout, cin, k, k, k}, cin * k * k * k, rng);
  register_parameter("weight", weight);
  if (with_bias) register_parameter("bias", bias = conv_bias(cout, cin * k * k * k, rng));
}

std::string Conv3d::name() const {
  return "Conv3d(" + std::to_string(in_channels) + "->" + std::to_string(out_channels) + ", k" +
         std::to_string(kernel) + ", s" + std::to_string(stride) + ", p" + std::to_string(padding) + ")";
}

Tensor Conv3d::forward(const Tensor& x) const { return conv3d(x, weight, bias, stride, padding, name()); }

ConvTranspose3d::ConvTranspose3d(int64_t cin, int64_t cout, int64_t k, int64_t s, int64_t p, int64_t op,
                                 bool with_bias, Rng& rng)
    : in_channels(cin), out_channels(cout), kernel(k), stride(s), padding(p), output_padding(op) {
  if (cin < 1 || cout < 1 || k < 1 || s < 1 || p < 0 || op < 0 || op >= s)
    throw std::invalid_argument(name() + ": bad configuration");
  weight = conv_weight({cin, cout, k, k, k}, cout * k * k * k, rng);  // PyTorch's fan_in of a transposed conv
  register_parameter("weight", weight);
  if (with_bias) register_parameter("bias", bias = conv_bias(cout, cout * k * k * k, rng));
}

std::string ConvTranspose3d::name() const {
  return "ConvTranspose3d(" + std::to_string(in_channels) + "->" + std::to_string(out_channels) + ", k" +
         std::to_string(kernel) + ", s" + std::to_string(stride) + ")";
}

Tensor ConvTranspose3d::forward(const Tensor& x) const {
  return conv_transpose3d(x, weight, bias, stride, padding, output_padding, name());
}

Tensor MaxPool3d::forward(const Tensor& x) const {
  return max_pool3d(x, kernel, stride, "MaxPool3d(" + std::to_string(kernel) + ")");
}

}  // namespace sfa::nn
