// Elementwise ops: broadcasting binary ops, where, and the unary ops. Each forward is followed by its backward.
#include <cmath>

#include "tensor/autograd.h"
#include "tensor/elementwise.h"
#include "tensor/ops.h"

namespace sfa {

using detail::broadcast_loop;
using detail::map1;
using detail::map2;

namespace {

// Forward of a broadcasting binary op: checks, output shape, kernel.
template <class F>
Tensor binary(const char* op, const Tensor& a, const Tensor& b, F f) {
  check_defined(op, a);
  check_defined(op, b);
  check_same_dtype(op, a, b);
  const Shape os = broadcast_shapes(op, a.shape(), b.shape());
  Tensor out = Tensor::empty(os, a.dtype());
  dispatch_float(a.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    broadcast_loop<T, 2>({a.data<T>(), b.data<T>()}, {a.shape(), b.shape()}, os, out.data<T>(),
                         [&](T x, T y) { return (T)f(x, y); });
  });
  return out;
}

template <class F>
Tensor unary(const char* op, const Tensor& x, F f) {
  check_defined(op, x);
  return dispatch_float(x.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    return map1<T>(x, [&](T v) { return (T)f(v); });
  });
}

// g * f(saved): the common shape of a unary backward.
template <class F>
Tensor grad_map(const char* op, const Tensor& saved, const Tensor& g, F f) {
  return dispatch_float(g.dtype(), op, [&](auto tag) {
    using T = decltype(tag);
    return map2<T>(saved, g, [&](T s, T gv) { return (T)f(s, gv); });
  });
}

}  // namespace

// ---- binary -----------------------------------------------------------------------------------------------

Tensor add(const Tensor& a, const Tensor& b) {
  Tensor out = binary("add", a, b, [](auto x, auto y) { return x + y; });
  Shape sa = a.shape(), sb = b.shape();
  return record_op("add", out, {a, b}, [sa, sb](const Tensor& g) {
    return std::vector<Tensor>{sum_to(g, sa), sum_to(g, sb)};
  });
}

Tensor sub(const Tensor& a, const Tensor& b) {
  Tensor out = binary("sub", a, b, [](auto x, auto y) { return x - y; });
  Shape sa = a.shape(), sb = b.shape();
  return record_op("sub", out, {a, b}, [sa, sb](const Tensor& g) {
    return std::vector<Tensor>{sum_to(g, sa), sum_to(neg(g), sb)};
  });
}

Tensor mul(const Tensor& a, const Tensor& b) {
  Tensor out = binary("mul", a, b, [](auto x, auto y) { return x * y; });
  if (!needs_graph({&a, &b})) return out;
  // Each gradient needs the *other* input only.
  Tensor sa = b.requires_grad() ? a.detach() : Tensor(), sb = a.requires_grad() ? b.detach() : Tensor();
  Shape sha = a.shape(), shb = b.shape();
  return record_op("mul", out, {a, b}, [sa, sb, sha, shb](const Tensor& g) {
    return std::vector<Tensor>{sb.defined() ? sum_to(mul(g, sb), sha) : Tensor(),
                               sa.defined() ? sum_to(mul(g, sa), shb) : Tensor()};
  });
}

Tensor div(const Tensor& a, const Tensor& b) {
  Tensor out = binary("div", a, b, [](auto x, auto y) { return x / y; });
  if (!needs_graph({&a, &b})) return out;
  Tensor bd = b.detach(), od = b.requires_grad() ? out.detach() : Tensor();
  Shape sha = a.shape(), shb = b.shape();
  return record_op("div", out, {a, b}, [bd, od, sha, shb](const Tensor& g) {
    Tensor ga = div(g, bd);  // d/da (a/b) = 1/b ; d/db = -a/b^2 = -(a/b)/b
    return std::vector<Tensor>{sum_to(ga, sha), od.defined() ? sum_to(neg(mul(ga, od)), shb) : Tensor()};
  });
}

Tensor pow(const Tensor& a, const Tensor& b) {
  Tensor out = binary("pow", a, b, [](auto x, auto y) { return std::pow(x, y); });
  if (!needs_graph({&a, &b})) return out;
  Tensor ad = a.detach(), bd = b.detach(), od = out.detach();
  Shape sha = a.shape(), shb = b.shape();
  return record_op("pow", out, {a, b}, [ad, bd, od, sha, shb](const Tensor& g) {
    Tensor ga = mul(g, mul(bd, pow(ad, sub(bd, Tensor::scalar(1.0, bd.dtype())))));
    Tensor gb = mul(g, mul(od, log(ad)));
    return std::vector<Tensor>{sum_to(ga, sha), sum_to(gb, shb)};
  });
}

namespace {
// maximum/minimum: the gradient goes to a where `pick_a(a, b)`, else to b.
template <class Pick>
Tensor extremum(const char* op, const Tensor& a, const Tensor& b, Pick pick_a) {
  Tensor out = binary(op, a, b, [&](auto x, auto y) { return pick_a(x, y) ? x : y; });
  if (!needs_graph({&a, &b})) return out;
  Tensor mask = binary(op, a, b, [&](auto x, auto y) { return pick_a(x, y) ? 1.0 : 0.0; });
  Shape sha = a.shape(), shb = b.shape();
  return record_op(op, out, {a, b}, [mask, sha, shb](const Tensor& g) {
    Tensor ga = mul(g, mask);
    return std::vector<Tensor>{sum_to(ga, sha), sum_to(sub(g, ga), shb)};
  });
}
}  // namespace

Tensor maximum(const Tensor& a, const Tensor& b) {
  return extremum("maximum", a, b, [](auto x, auto y) { return x >= y; });
}
Tensor minimum(const Tensor& a, const Tensor& b) {
  return extremum("minimum", a, b, [](auto x, auto y) { return x <= y; });
}

Tensor where(const Tensor& cond, const Tensor& a, const Tensor& b) {
  check_defined("where", cond);
  check_defined("where", a);
  check_defined("where", b);
  check_same_dtype("where", a, b);
  const Shape os = broadcast_shapes("where", broadcast_shapes("where", cond.shape(), a.shape()), b.shape());
  // The condition as a 0/1 mask of the value dtype, so one broadcasting loop serves all three.
  Tensor mask = dispatch_all(cond.dtype(), [&](auto ctag) {
    using C = decltype(ctag);
    Tensor m = Tensor::empty(cond.shape(), a.dtype());
    const C* pc = cond.data<C>();
    dispatch_float(a.dtype(), "where", [&](auto tag) {
      using T = decltype(tag);
      T* pm = m.data<T>();
      for (int64_t i = 0; i < cond.numel(); ++i) pm[i] = pc[i] != C(0) ? T(1) : T(0);
    });
    return m;
  });
  Tensor out = Tensor::empty(os, a.dtype());
  dispatch_float(a.dtype(), "where", [&](auto tag) {
    using T = decltype(tag);
    broadcast_loop<T, 3>({mask.data<T>(), a.data<T>(), b.data<T>()}, {mask.shape(), a.shape(), b.shape()}, os,
                         out.data<T>(), [](T m, T x, T y) { return m != T(0) ? x : y; });
  });
  Shape sha = a.shape(), shb = b.shape();
  return record_op("where", out, {a, b}, [mask, sha, shb](const Tensor& g) {
    Tensor ga = mul(g, mask);
    return std::vector<Tensor>{sum_to(ga, sha), sum_to(sub(g, ga), shb)};
  });
}

// ---- scalar right-hand sides ------------------------------------------------------------------------------

Tensor add(const Tensor& a, double s) {
  Tensor out = unary("add", a, [s](auto x) { return x + s; });
  return record_op("add_scalar", out, {a}, [](const Tensor& g) { return std::vector<Tensor>{g}; });
}

Tensor mul(const Tensor& a, double s) {
  Tensor out = unary("mul", a, [s](auto x) { return x * s; });
  return record_op("mul_scalar", out, {a}, [s](const Tensor& g) { return std::vector<Tensor>{mul(g, s)}; });
}

Tensor pow(const Tensor& a, double p) {
  Tensor out = unary("pow", a, [p](auto x) { return std::pow(x, p); });
  if (!needs_graph({&a})) return out;
  Tensor ad = a.detach();
  return record_op("pow_scalar", out, {a}, [ad, p](const Tensor& g) {
    return std::vector<Tensor>{grad_map("pow", ad, g, [p](auto x, auto gv) { return gv * p * std::pow(x, p - 1); })};
  });
}

// ---- unary ------------------------------------------------------------------------------------------------
// Backward lambdas save the input or the output, whichever the derivative is cheaper in.

Tensor neg(const Tensor& x) {
  Tensor out = unary("neg", x, [](auto v) { return -v; });
  return record_op("neg", out, {x}, [](const Tensor& g) { return std::vector<Tensor>{neg(g)}; });
}

Tensor exp(const Tensor& x) {
  Tensor out = unary("exp", x, [](auto v) { return std::exp(v); });
  if (!needs_graph({&x})) return out;
  Tensor od = out.detach();
  return record_op("exp", out, {x}, [od](const Tensor& g) { return std::vector<Tensor>{mul(g, od)}; });
}

Tensor log(const Tensor& x) {
  Tensor out = unary("log", x, [](auto v) { return std::log(v); });
  if (!needs_graph({&x})) return out;
  Tensor xd = x.detach();
  return record_op("log", out, {x}, [xd](const Tensor& g) { return std::vector<Tensor>{div(g, xd)}; });
}

Tensor sqrt(const Tensor& x) {
  Tensor out = unary("sqrt", x, [](auto v) { return std::sqrt(v); });
  if (!needs_graph({&x})) return out;
  Tensor od = out.detach();
  return record_op("sqrt", out, {x}, [od](const Tensor& g) {
    return std::vector<Tensor>{grad_map("sqrt", od, g, [](auto o, auto gv) { return gv / (2 * o); })};
  });
}

Tensor abs(const Tensor& x) {
  Tensor out = unary("abs", x, [](auto v) { return std::abs(v); });
  if (!needs_graph({&x})) return out;
  Tensor xd = x.detach();
  return record_op("abs", out, {x}, [xd](const Tensor& g) {
    return std::vector<Tensor>{grad_map("abs", xd, g, [](auto v, auto gv) {
      return v > 0 ? gv : (v < 0 ? -gv : decltype(gv)(0));
    })};
  });
}

Tensor clamp(const Tensor& x, double lo, double hi) {
  if (lo > hi) throw std::invalid_argument("clamp: lo " + std::to_string(lo) + " > hi " + std::to_string(hi));
  Tensor out = unary("clamp", x, [lo, hi](auto v) { return v < lo ? lo : (v > hi ? hi : v); });
  if (!needs_graph({&x})) return out;
  Tensor xd = x.detach();
  return record_op("clamp", out, {x}, [xd, lo, hi](const Tensor& g) {
    return std::vector<Tensor>{grad_map("clamp", xd, g, [lo, hi](auto v, auto gv) {
      return (v >= lo && v <= hi) ? gv : decltype(gv)(0);
    })};
  });
}

Tensor relu(const Tensor& x) {
  Tensor out = unary("relu", x, [](auto v) { return v > 0 ? v : decltype(v)(0); });
  if (!needs_graph({&x})) return out;
  Tensor od = out.detach();
  return record_op("relu", out, {x}, [od](const Tensor& g) {
    return std::vector<Tensor>{grad_map("relu", od, g, [](auto o, auto gv) { return o > 0 ? gv : decltype(gv)(0); })};
  });
}

Tensor leaky_relu(const Tensor& x, double slope) {
  Tensor out = unary("leaky_relu", x, [slope](auto v) { return v > 0 ? v : v * slope; });
  if (!needs_graph({&x})) return out;
  Tensor xd = x.detach();
  return record_op("leaky_relu", out, {x}, [xd, slope](const Tensor& g) {
    return std::vector<Tensor>{grad_map("leaky_relu", xd, g, [slope](auto v, auto gv) {
      return v > 0 ? gv : decltype(gv)(gv * slope);
    })};
  });
}

Tensor sigmoid(const Tensor& x) {
  // Stable in both tails: exp of a non-positive number only.
  Tensor out = unary("sigmoid", x, [](auto v) {
    using T = decltype(v);
    if (v >= 0) return T(1) / (T(1) + std::exp(-v));
    const T e = std::exp(v);
    return e / (T(1) + e);
  });
  if (!needs_graph({&x})) return out;
  Tensor od = out.detach();
  return record_op("sigmoid", out, {x}, [od](const Tensor& g) {
    return std::vector<Tensor>{grad_map("sigmoid", od, g, [](auto o, auto gv) { return gv * o * (1 - o); })};
  });
}

Tensor tanh(const Tensor& x) {
  Tensor out = unary("tanh", x, [](auto v) { return std::tanh(v); });
  if (!needs_graph({&x})) return out;
  Tensor od = out.detach();
  return record_op("tanh", out, {x}, [od](const Tensor& g) {
    return std::vector<Tensor>{grad_map("tanh", od, g, [](auto o, auto gv) { return gv * (1 - o * o); })};
  });
}

Tensor softplus(const Tensor& x, double beta, double threshold) {
  // PyTorch: x if beta*x > threshold else log1p(exp(beta*x)) / beta.
  Tensor out = unary("softplus", x, [beta, threshold](auto v) {
    using T = decltype(v);
    return v * beta > threshold ? v : T(std::log1p(std::exp(v * beta)) / beta);
  });
  if (!needs_graph({&x})) return out;
  Tensor xd = x.detach();
  return record_op("softplus", out, {x}, [xd, beta, threshold](const Tensor& g) {
    return std::vector<Tensor>{grad_map("softplus", xd, g, [beta, threshold](auto v, auto gv) {
      using T = decltype(gv);
      if (v * beta > threshold) return gv;
      const T z = std::exp(v * beta);
      return T(gv * z / (z + 1));
    })};
  });
}

}  // namespace sfa
