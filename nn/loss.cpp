#include "nn/loss.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tensor/parallel.h"

namespace sfa::nn {

namespace {

Tensor reduce(const Tensor& per_element, Reduction r) {
  return r == Reduction::Mean ? mean(per_element) : sum(per_element);
}

template <class T>
std::vector<T> mask_values(const Tensor& mask);

// Sum or mean of `per_element` over the elements where `mask` (broadcast to its shape) is nonzero. Broadcasting
// repeats every mask element numel(x)/numel(mask) times, so the count is Σ mask · that factor.
Tensor masked_reduce(const char* op, const Tensor& per_element, const Tensor& mask, Reduction r) {
  if (!mask.defined()) return reduce(per_element, r);
  bool fits = mask.dim() <= per_element.dim();
  for (int i = 1; fits && i <= mask.dim(); ++i) {
    const int64_t m = mask.shape()[mask.dim() - i], x = per_element.shape()[per_element.dim() - i];
    fits = m == x || m == 1;
  }
  if (!fits)
    throw std::invalid_argument(std::string(op) + ": mask " + shape_str(mask.shape()) + " does not broadcast to " +
                                shape_str(per_element.shape()));
  return dispatch_float(per_element.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    const std::vector<T> m = mask_values<T>(mask);
    double count = 0;
    for (T v : m) count += v;
    count *= (double)per_element.numel() / (double)std::max<int64_t>(mask.numel(), 1);
    const Tensor total = sum(per_element * Tensor::from_vector(m, mask.shape()));
    if (r == Reduction::Sum) return total;
    return total * (1.0 / std::max(count, 1.0));  // nothing counted: total is 0 with zero gradient
  });
}

void check_same_shape(const char* op, const char* an, const Tensor& a, const char* bn, const Tensor& b) {
  if (a.shape() != b.shape())
    throw std::invalid_argument(std::string(op) + ": " + an + " " + shape_str(a.shape()) + " and " + bn + " " +
                                shape_str(b.shape()) + " must have the same shape");
}

// Nonzero-ness of a mask of any dtype, as 0/1 in T.
template <class T>
std::vector<T> mask_values(const Tensor& mask) {
  std::vector<T> out(mask.numel());
  dispatch_all(mask.dtype(), [&](auto tag) {
    using M = decltype(tag);
    const M* pm = mask.data<M>();
    for (int64_t i = 0; i < mask.numel(); ++i) out[i] = pm[i] != M(0) ? T(1) : T(0);
  });
  return out;
}

// log(1 + exp(z)) without overflow.
template <class T>
T softplus_stable(T z) {
  return std::max(z, T(0)) + std::log1p(std::exp(-std::abs(z)));
}
template <class T>
T sigmoid_stable(T z) {
  if (z >= 0) return T(1) / (T(1) + std::exp(-z));
  const T e = std::exp(z);
  return e / (T(1) + e);
}

// Per-element BCE with logits; x, y, pw (optional, already expanded to x's shape) have the same shape.
Tensor bce_elementwise(const Tensor& x, const Tensor& y, const Tensor& pw) {
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  dispatch_float(x.dtype(), "bce_with_logits", [&](auto tag) {
    using T = decltype(tag);
    const T* px = x.data<T>();
    const T* py = y.data<T>();
    const T* pp = pw.defined() ? pw.data<T>() : nullptr;
    T* po = out.data<T>();
    parallel_for(x.numel(), kGrainSize, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) {
        const T lw = pp ? T(1) + (pp[i] - T(1)) * py[i] : T(1);
        po[i] = (T(1) - py[i]) * px[i] + lw * (std::log1p(std::exp(-std::abs(px[i]))) + std::max(-px[i], T(0)));
      }
    });
  });
  std::vector<Tensor> inputs{x, y};
  if (pw.defined()) inputs.push_back(pw);
  if (!needs_graph(inputs)) return out;
  Tensor xd = x.detach(), yd = y.detach(), pd = pw.defined() ? pw.detach() : Tensor();
  return record_op("bce_with_logits", out, inputs, [xd, yd, pd](const Tensor& g) {
    // d/dx = (1 − y) − lw·σ(−x);  d/dy = −x + (pw − 1)·softplus(−x);  d/dpw = y·softplus(−x)
    Tensor gx = Tensor::empty(xd.shape(), g.dtype()), gy = Tensor::empty(xd.shape(), g.dtype());
    Tensor gp = pd.defined() ? Tensor::empty(xd.shape(), g.dtype()) : Tensor();
    dispatch_float(g.dtype(), "bce_with_logits backward", [&](auto tag) {
      using T = decltype(tag);
      const T *px = xd.data<T>(), *py = yd.data<T>(), *pg = g.data<T>();
      const T* pp = pd.defined() ? pd.data<T>() : nullptr;
      T *ox = gx.data<T>(), *oy = gy.data<T>();
      T* op = gp.defined() ? gp.data<T>() : nullptr;
      parallel_for(xd.numel(), kGrainSize, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) {
          const T w = pp ? pp[i] : T(1);
          const T lw = T(1) + (w - T(1)) * py[i];
          const T sp = softplus_stable(-px[i]);
          ox[i] = pg[i] * ((T(1) - py[i]) - lw * sigmoid_stable(-px[i]));
          oy[i] = pg[i] * (-px[i] + (w - T(1)) * sp);
          if (op) op[i] = pg[i] * py[i] * sp;
        }
      });
    });
    std::vector<Tensor> grads{gx, gy};
    if (pd.defined()) grads.push_back(gp);
    return grads;
  });
}

// One element of the class dim: max m, e_c = exp(x_c − m) (written to `e`), returns Σ e_c. Exps in T precision
// (expf for float32, the hot path), the sum in double.
template <class T>
double class_exps(const T* px, int64_t base, int64_t stride, int64_t C, T* e, T& m) {
  m = px[base];
  for (int64_t c = 1; c < C; ++c) m = std::max(m, px[base + c * stride]);
  double s = 0;
  for (int64_t c = 0; c < C; ++c) s += (e[c] = std::exp(px[base + c * stride] - m));
  return s;
}

struct RowLayout {
  int64_t outer = 1, D = 1, inner = 1;
};
RowLayout layout_around(const Shape& s, int dim) {
  RowLayout l;
  for (int i = 0; i < (int)s.size(); ++i) {
    if (i < dim) l.outer *= s[i];
    else if (i == dim) l.D = s[i];
    else l.inner *= s[i];
  }
  return l;
}

}  // namespace

Tensor bce_with_logits(const Tensor& logits, const Tensor& target, Reduction reduction, const Tensor& pos_weight,
                       const Tensor& mask) {
  check_defined("bce_with_logits", logits);
  check_defined("bce_with_logits", target);
  check_same_shape("bce_with_logits", "logits", logits, "target", target);
  check_same_dtype("bce_with_logits", logits, target);
  Tensor pw;
  if (pos_weight.defined()) {
    check_same_dtype("bce_with_logits", logits, pos_weight);
    pw = pos_weight.shape() == logits.shape() ? pos_weight : expand(pos_weight, logits.shape());
  }
  return masked_reduce("bce_with_logits", bce_elementwise(logits, target, pw), mask, reduction);
}

Tensor mse_loss(const Tensor& input, const Tensor& target, Reduction reduction, const Tensor& mask) {
  check_defined("mse_loss", input);
  check_defined("mse_loss", target);
  check_same_shape("mse_loss", "input", input, "target", target);
  const Tensor d = input - target;
  return masked_reduce("mse_loss", d * d, mask, reduction);
}

Tensor cosine_similarity(const Tensor& a, const Tensor& b, int dim_in, double eps) {
  check_defined("cosine_similarity", a);
  check_defined("cosine_similarity", b);
  check_same_shape("cosine_similarity", "a", a, "b", b);
  check_same_dtype("cosine_similarity", a, b);
  const int dim = normalize_dim("cosine_similarity", dim_in, a.dim());
  const RowLayout l = layout_around(a.shape(), dim);
  Shape os = a.shape();
  os.erase(os.begin() + dim);
  Tensor out = Tensor::empty(os, a.dtype());
  // Per row: dot, ‖a‖, ‖b‖ in double; cos = dot / (max(‖a‖, eps)·max(‖b‖, eps)) as PyTorch 1.13.
  auto row = [l, eps](auto* pa, auto* pb, int64_t r, double& dot, double& na, double& nb) {
    const int64_t base = (r / l.inner) * l.D * l.inner + r % l.inner;
    double s1 = 0, s2 = 0, s12 = 0;
    for (int64_t d = 0; d < l.D; ++d) {
      const double x = pa[base + d * l.inner], y = pb[base + d * l.inner];
      s1 += x * x, s2 += y * y, s12 += x * y;
    }
    dot = s12, na = std::sqrt(s1), nb = std::sqrt(s2);
    return base;
  };
  dispatch_float(a.dtype(), "cosine_similarity", [&](auto tag) {
    using T = decltype(tag);
    const T *pa = a.data<T>(), *pb = b.data<T>();
    T* po = out.data<T>();
    parallel_for(l.outer * l.inner, 4096, [&](int64_t rb, int64_t re) {
      for (int64_t r = rb; r < re; ++r) {
        double dot, na, nb;
        row(pa, pb, r, dot, na, nb);
        po[r] = (T)(dot / (std::max(na, eps) * std::max(nb, eps)));
      }
    });
  });
  if (!needs_graph({&a, &b})) return out;
  Tensor ad = a.detach(), bd = b.detach();
  return record_op("cosine_similarity", out, {a, b}, [ad, bd, l, eps, row](const Tensor& g) {
    // d cos/da = b/(Na·Nb) − [‖a‖ > eps]·cos·a/‖a‖²  (the clamped norm is a constant), symmetric for b.
    Tensor ga = Tensor::empty(ad.shape(), g.dtype()), gb = Tensor::empty(ad.shape(), g.dtype());
    dispatch_float(g.dtype(), "cosine_similarity backward", [&](auto tag) {
      using T = decltype(tag);
      const T *pa = ad.data<T>(), *pb = bd.data<T>(), *pg = g.data<T>();
      T *oa = ga.data<T>(), *ob = gb.data<T>();
      parallel_for(l.outer * l.inner, 4096, [&](int64_t rb, int64_t re) {
        for (int64_t r = rb; r < re; ++r) {
          double dot, na, nb;
          const int64_t base = row(pa, pb, r, dot, na, nb);
          const double Na = std::max(na, eps), Nb = std::max(nb, eps), c = dot / (Na * Nb), gr = pg[r];
          const double ka = na > eps ? c / (na * na) : 0.0, kb = nb > eps ? c / (nb * nb) : 0.0;
          for (int64_t d = 0; d < l.D; ++d) {
            const int64_t i = base + d * l.inner;
            oa[i] = (T)(gr * (pb[i] / (Na * Nb) - ka * pa[i]));
            ob[i] = (T)(gr * (pa[i] / (Na * Nb) - kb * pb[i]));
          }
        }
      });
    });
    return std::vector<Tensor>{ga, gb};
  });
}

Tensor cosine_loss(const Tensor& a, const Tensor& b, int dim, const Tensor& mask, Reduction reduction, double eps) {
  const Tensor per_row = 1.0 - cosine_similarity(a, b, dim, eps);
  return masked_reduce("cosine_loss", per_row, mask, reduction);
}

Tensor cross_entropy(const Tensor& logits, const Tensor& target, const CrossEntropyOptions& opt) {
  const char* op = "cross_entropy";
  check_defined(op, logits);
  check_defined(op, target);
  if (logits.dim() < 2)
    throw std::invalid_argument(std::string(op) + ": logits " + shape_str(logits.shape()) + " need [N, C, ...]");
  if (target.dtype() != DType::I64)
    throw std::invalid_argument(std::string(op) + ": target must be int64, got " + dtype_name(target.dtype()));
  Shape ts = logits.shape();
  ts.erase(ts.begin() + 1);
  if (target.shape() != ts)
    throw std::invalid_argument(std::string(op) + ": target " + shape_str(target.shape()) + " does not match logits " +
                                shape_str(logits.shape()) + " (expected " + shape_str(ts) + ")");
  const RowLayout l = layout_around(logits.shape(), 1);
  const int64_t C = l.D, n = l.outer * l.inner;
  std::vector<double> w(C, 1.0);
  if (opt.weight.defined()) {
    if (opt.weight.shape() != Shape{C})
      throw std::invalid_argument(std::string(op) + ": weight " + shape_str(opt.weight.shape()) + " must be [" +
                                  std::to_string(C) + "]");
    const Tensor wd = opt.weight.to(DType::F64);
    std::copy(wd.data<double>(), wd.data<double>() + C, w.begin());
  }
  if (opt.mask.defined() && opt.mask.shape() != ts)
    throw std::invalid_argument(std::string(op) + ": mask " + shape_str(opt.mask.shape()) + " must have the target's shape " +
                                shape_str(ts));
  const int64_t* pt = target.data<int64_t>();
  for (int64_t i = 0; i < n; ++i)
    if (pt[i] != opt.ignore_index && (pt[i] < 0 || pt[i] >= C))
      throw std::out_of_range(std::string(op) + ": target value " + std::to_string(pt[i]) + " at flat index " +
                              std::to_string(i) + " is outside [0, " + std::to_string(C) + ") and is not ignore_index " +
                              std::to_string(opt.ignore_index));
  // Per-element weight w[t] (0 when ignored or masked out), stored compactly as the mask decision only.
  std::vector<uint8_t> counted(n, 1);
  if (opt.mask.defined()) {
    const std::vector<uint8_t> m = mask_values<uint8_t>(opt.mask);
    for (int64_t i = 0; i < n; ++i) counted[i] = m[i];
  }
  for (int64_t i = 0; i < n; ++i)
    if (pt[i] == opt.ignore_index) counted[i] = 0;

  // Fixed blocks summed in order: the result does not depend on the thread count.
  constexpr int64_t kBlock = 4096;
  const int64_t nblocks = (n + kBlock - 1) / kBlock;
  std::vector<double> block_loss(nblocks, 0.0), block_w(nblocks, 0.0);
  dispatch_float(logits.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    const T* px = logits.data<T>();
    // blocks are the unit of work: threads only from 8 blocks (32K elements) up
    parallel_for(nblocks, 8, [&](int64_t bb, int64_t be) {
      for (int64_t blk = bb; blk < be; ++blk) {
        double sl = 0, sw = 0;
        std::vector<T> ex(C);
        for (int64_t i = blk * kBlock, e = std::min(n, i + kBlock); i < e; ++i) {
          if (!counted[i]) continue;
          const int64_t base = (i / l.inner) * C * l.inner + i % l.inner;
          T m;
          const double s = class_exps(px, base, l.inner, C, ex.data(), m);
          const double wi = w[pt[i]];
          sl += wi * ((double)m + std::log(s) - (double)px[base + pt[i] * l.inner]);
          sw += wi;
        }
        block_loss[blk] = sl, block_w[blk] = sw;
      }
    });
  });
  double total = 0, wsum = 0;
  for (int64_t b = 0; b < nblocks; ++b) total += block_loss[b], wsum += block_w[b];
  const bool mean_red = opt.reduction == Reduction::Mean;
  const double value = mean_red ? (wsum > 0 ? total / wsum : 0.0) : total;
  Tensor out = Tensor::scalar(value, logits.dtype());
  if (!needs_graph({&logits})) return out;
  const double scale = mean_red ? (wsum > 0 ? 1.0 / wsum : 0.0) : 1.0;
  Tensor xd = logits.detach(), td = target;
  return record_op(op, out, {logits}, [xd, td, w, counted = std::move(counted), scale, l](const Tensor& g) {
    // d/dx_c = g·scale·w[t]·(softmax_c − [c = t]) on counted elements, 0 elsewhere.
    Tensor gx = Tensor::zeros(xd.shape(), g.dtype());
    dispatch_float(g.dtype(), "cross_entropy backward", [&](auto tag) {
      using T = decltype(tag);
      const T* px = xd.data<T>();
      const int64_t* pt = td.data<int64_t>();
      T* po = gx.data<T>();
      const double gs = (double)g.data<T>()[0] * scale;
      const int64_t C = l.D, n = l.outer * l.inner;
      parallel_for(n, 4096, [&](int64_t b, int64_t e) {
        std::vector<T> ex(C);
        for (int64_t i = b; i < e; ++i) {
          if (!counted[i]) continue;
          const int64_t base = (i / l.inner) * C * l.inner + i % l.inner;
          T m;
          const double s = class_exps(px, base, l.inner, C, ex.data(), m);
          const double k = gs * w[pt[i]] / s;
          for (int64_t c = 0; c < C; ++c)
            po[base + c * l.inner] = (T)(k * (double)ex[c] - (c == pt[i] ? gs * w[pt[i]] : 0.0));
        }
      });
    });
    return std::vector<Tensor>{gx};
  });
}

}  // namespace sfa::nn
