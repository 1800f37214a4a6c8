// Reductions (sum, mean, max, min, argmax), softmax/log_softmax, and sum_to/expand: broadcasting's reverse.
// Every output element is reduced by one thread in a fixed order, so results do not depend on the thread count.
#include <algorithm>
#include <cmath>
#include <limits>

#include "tensor/autograd.h"
#include "tensor/elementwise.h"
#include "tensor/ops.h"

namespace sfa {

namespace {

// Normalised, sorted, unique reduction dims; empty input = all dims.
std::vector<int> reduction_dims(const char* op, const Tensor& x, std::vector<int> dims) {
  if (dims.empty()) {
    for (int d = 0; d < x.dim(); ++d) dims.push_back(d);
    return dims;
  }
  for (int& d : dims) d = normalize_dim(op, d, x.dim());
  std::sort(dims.begin(), dims.end());
  if (std::adjacent_find(dims.begin(), dims.end()) != dims.end())
    throw std::invalid_argument(std::string(op) + ": repeated dim in reduction of " + shape_str(x.shape()));
  return dims;
}

Shape reduced_shape(const Shape& s, const std::vector<int>& dims, bool keepdim) {
  Shape out;
  for (int d = 0; d < (int)s.size(); ++d) {
    const bool red = std::binary_search(dims.begin(), dims.end(), d);
    if (!red) out.push_back(s[d]);
    else if (keepdim) out.push_back(1);
  }
  return out;
}

// Sum over `dims` into a keepdim-shaped output, accumulating in double.
template <class T>
void sum_kernel(const Tensor& x, const std::vector<int>& dims, T* out) {
  const Shape& s = x.shape();
  const int nd = x.dim();
  const T* px = x.data<T>();
  const int64_t n = x.numel();
  int64_t R = 1;
  for (int d : dims) R *= s[d];
  const int64_t O = R ? n / R : numel_of(reduced_shape(s, dims, true));
  if (n == 0) {
    std::fill(out, out + O, T(0));
    return;
  }
  const bool trailing = !dims.empty() && dims.back() == nd - 1 && dims.front() == nd - (int)dims.size();
  const bool leading = !dims.empty() && dims.front() == 0 && dims.back() == (int)dims.size() - 1;
  if (trailing) {  // each output sums a contiguous run of R values
    parallel_for(O, std::max<int64_t>(1, kGrainSize / R), [&](int64_t b, int64_t e) {
      for (int64_t o = b; o < e; ++o) {
        double acc = 0;
        const T* p = px + o * R;
        for (int64_t r = 0; r < R; ++r) acc += p[r];
        out[o] = (T)acc;
      }
    });
    return;
  }
  if (leading) {  // out[c] = Σ_r x[r, c]: rows outer, columns inner (vectorises, cache friendly)
    parallel_for(O, 4096, [&](int64_t b, int64_t e) {
      std::vector<double> acc(e - b, 0.0);
      for (int64_t r = 0; r < R; ++r) {
        const T* p = px + r * O;
        for (int64_t c = b; c < e; ++c) acc[c - b] += p[c];
      }
      for (int64_t c = b; c < e; ++c) out[c] = (T)acc[c - b];
    });
    return;
  }
  // General: precomputed offsets of the reduced sub-block, one base offset per output.
  const Shape st = contiguous_strides(s);
  std::vector<int64_t> roff(1, 0);
  for (int d : dims) {
    std::vector<int64_t> next;
    next.reserve(roff.size() * s[d]);
    for (int64_t base : roff)
      for (int64_t i = 0; i < s[d]; ++i) next.push_back(base + i * st[d]);
    roff.swap(next);
  }
  std::vector<int> kept;
  for (int d = 0; d < nd; ++d)
    if (!std::binary_search(dims.begin(), dims.end(), d)) kept.push_back(d);
  parallel_for(O, std::max<int64_t>(1, kGrainSize / R), [&](int64_t b, int64_t e) {
    for (int64_t o = b; o < e; ++o) {
      int64_t rem = o, base = 0;
      for (int k = (int)kept.size() - 1; k >= 0; --k) {
        base += (rem % s[kept[k]]) * st[kept[k]];
        rem /= s[kept[k]];
      }
      double acc = 0;
      for (int64_t r : roff) acc += px[base + r];
      out[o] = (T)acc;
    }
  });
}


// max (sign = +1) or min (sign = -1) over one dim: values and the index of the first extremum.
std::pair<Tensor, Tensor> extremum_dim(const char* op, const Tensor& x, int dim, bool keepdim, int sign) {
  check_defined(op, x);
  dim = normalize_dim(op, dim, x.dim());
  if (x.shape()[dim] == 0)
    throw std::invalid_argument(std::string(op) + ": reduction over an empty dim of " + shape_str(x.shape()));
  const Around a = around(x.shape(), dim);
  const Shape os = reduced_shape(x.shape(), {dim}, keepdim);
  Tensor idx = Tensor::empty(os, DType::I64);
  Tensor val = Tensor::empty(os, x.dtype());
  dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    const T* px = x.data<T>();
    T* pv = val.data<T>();
    int64_t* pi = idx.data<int64_t>();
    parallel_for(a.outer * a.inner, 1024, [&](int64_t b, int64_t e) {
      for (int64_t oi = b; oi < e; ++oi) {
        const int64_t o = oi / a.inner, i = oi % a.inner;
        const T* p = px + o * a.D * a.inner + i;
        int64_t best = 0;
        T bv = p[0];
        for (int64_t d = 1; d < a.D; ++d) {
          const T v = p[d * a.inner];
          if (sign > 0 ? v > bv : v < bv) bv = v, best = d;
          if (std::isnan(v) && !std::isnan(bv)) bv = v, best = d;  // NaN propagates, as in PyTorch
        }
        pv[oi] = bv;
        pi[oi] = best;
      }
    });
  });
  return {val, idx};
}

Tensor extremum_op(const char* op, const Tensor& x, int dim, bool keepdim, int sign) {
  auto [val, idx] = extremum_dim(op, x, dim, keepdim, sign);
  if (!needs_graph({&x})) return val;
  const Shape xs = x.shape();
  const int d = normalize_dim(op, dim, x.dim());
  return record_op(op, val, {x}, [idx, xs, d](const Tensor& g) {
    const Around a = around(xs, d);
    Tensor gx = Tensor::zeros(xs, g.dtype());
    dispatch_float(g.dtype(), "max backward", [&](auto tag) {
      using T = decltype(tag);
      const T* pg = g.data<T>();
      const int64_t* pi = idx.data<int64_t>();
      T* px = gx.data<T>();
      for (int64_t oi = 0; oi < a.outer * a.inner; ++oi) {
        const int64_t o = oi / a.inner, i = oi % a.inner;
        px[(o * a.D + pi[oi]) * a.inner + i] = pg[oi];
      }
    });
    return std::vector<Tensor>{gx};
  });
}

}  // namespace

Tensor sum(const Tensor& x, std::vector<int> dims_in, bool keepdim) {
  check_defined("sum", x);
  const std::vector<int> dims = reduction_dims("sum", x, dims_in);
  const Shape keep = reduced_shape(x.shape(), dims, true);
  Tensor out = Tensor::empty(keep, x.dtype());
  dispatch_float(x.dtype(), "sum", [&](auto tag) {
    using T = decltype(tag);
    sum_kernel<T>(x, dims, out.data<T>());
  });
  if (!keepdim) out = reshape(out, reduced_shape(x.shape(), dims, false));
  const Shape xs = x.shape();
  return record_op("sum", out, {x}, [xs, keep](const Tensor& g) {
    return std::vector<Tensor>{expand(reshape(g, keep), xs)};
  });
}

Tensor mean(const Tensor& x, std::vector<int> dims_in, bool keepdim) {
  check_defined("mean", x);
  const std::vector<int> dims = reduction_dims("mean", x, dims_in);
  int64_t count = 1;
  for (int d : dims) count *= x.shape()[d];
  if (count == 0) throw std::invalid_argument("mean: reduction over an empty dim of " + shape_str(x.shape()));
  return mul(sum(x, dims, keepdim), 1.0 / (double)count);
}

Tensor max(const Tensor& x, int dim, bool keepdim) { return extremum_op("max", x, dim, keepdim, +1); }
Tensor min(const Tensor& x, int dim, bool keepdim) { return extremum_op("min", x, dim, keepdim, -1); }
Tensor argmax(const Tensor& x, int dim, bool keepdim) { return extremum_dim("argmax", x, dim, keepdim, +1).second; }

namespace {
// softmax (log_space = false) or log_softmax (true) over `dim`: per row the max, then Σ exp(x − max) in double.
Tensor softmax_forward(const char* op, const Tensor& x, int dim, bool log_space) {
  const Around a = around(x.shape(), dim);
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    parallel_for(a.outer * a.inner, 1024, [&](int64_t b, int64_t e) {
      for (int64_t oi = b; oi < e; ++oi) {
        const int64_t base = (oi / a.inner) * a.D * a.inner + oi % a.inner;
        T m = -std::numeric_limits<T>::infinity();
        for (int64_t d = 0; d < a.D; ++d) m = std::max(m, px[base + d * a.inner]);
        double s = 0;
        for (int64_t d = 0; d < a.D; ++d) {
          const T ex = std::exp(px[base + d * a.inner] - m);
          if (!log_space) po[base + d * a.inner] = ex;
          s += ex;
        }
        if (log_space) {
          const T lse = (T)(m + std::log(s));
          for (int64_t d = 0; d < a.D; ++d) po[base + d * a.inner] = px[base + d * a.inner] - lse;
        } else {
          for (int64_t d = 0; d < a.D; ++d) po[base + d * a.inner] = (T)(po[base + d * a.inner] / s);
        }
      }
    });
  });
  return out;
}
}  // namespace

Tensor softmax(const Tensor& x, int dim_in) {
  check_defined("softmax", x);
  const int dim = normalize_dim("softmax", dim_in, x.dim());
  Tensor out = softmax_forward("softmax", x, dim, false);
  if (!needs_graph({&x})) return out;
  Tensor od = out.detach();
  return record_op("softmax", out, {x}, [od, dim](const Tensor& g) {
    // dx = y ⊙ (g − Σ_d g⊙y)
    Tensor gy = mul(g, od);
    return std::vector<Tensor>{sub(gy, mul(od, sum(gy, {dim}, true)))};
  });
}

Tensor log_softmax(const Tensor& x, int dim_in) {
  check_defined("log_softmax", x);
  const int dim = normalize_dim("log_softmax", dim_in, x.dim());
  Tensor out = softmax_forward("log_softmax", x, dim, true);
  if (!needs_graph({&x})) return out;
  Tensor od = out.detach();
  return record_op("log_softmax", out, {x}, [od, dim](const Tensor& g) {
    // dx = g − softmax ⊙ Σ_d g
    return std::vector<Tensor>{sub(g, mul(exp(od), sum(g, {dim}, true)))};
  });
}

Tensor sum_to(const Tensor& x, const Shape& shape) {
  check_defined("sum_to", x);
  if (x.shape() == shape) return x;
  const Shape& xs = x.shape();
  if (shape.size() > xs.size() || broadcast_shapes("sum_to", shape, xs) != xs)
    throw std::invalid_argument("sum_to: shape " + shape_str(xs) + " cannot be summed down to " + shape_str(shape));
  std::vector<int> dims;
  const size_t lead = xs.size() - shape.size();
  for (size_t d = 0; d < xs.size(); ++d)
    if (d < lead || (shape[d - lead] == 1 && xs[d] != 1)) dims.push_back((int)d);
  if (dims.empty()) return reshape(x, shape);
  return reshape(sum(x, dims, true), shape);
}

Tensor expand(const Tensor& x, const Shape& shape) {
  check_defined("expand", x);
  if (x.shape() == shape) return x;
  if (broadcast_shapes("expand", x.shape(), shape) != shape)
    throw std::invalid_argument("expand: shape " + shape_str(x.shape()) + " does not broadcast to " +
                                shape_str(shape));
  Tensor out = Tensor::empty(shape, x.dtype());
  dispatch_all(x.dtype(), [&](auto tag) {
    using T = decltype(tag);
    detail::broadcast_loop<T, 1>({x.data<T>()}, {x.shape()}, shape, out.data<T>(), [](T v) { return v; });
  });
  const Shape xs = x.shape();
  return record_op("expand", out, {x}, [xs](const Tensor& g) { return std::vector<Tensor>{sum_to(g, xs)}; });
}

}  // namespace sfa
