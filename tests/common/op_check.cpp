#include "tests/common/op_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tensor/autograd.h"
#include "tensor/ops.h"

namespace sfa::testing {

Tensor to_tensor(const FixtureTensor& f, DType dtype) {
  Tensor t = Tensor::empty(f.shape, dtype);
  dispatch_all(dtype, [&](auto tag) {
    using T = decltype(tag);
    T* p = t.data<T>();
    for (size_t i = 0; i < f.values.size(); ++i) p[i] = static_cast<T>(f.values[i]);
  });
  return t;
}

Tensor uniform_tensor(const Shape& shape, unsigned seed, DType dtype) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Tensor t = Tensor::empty(shape, DType::F64);
  for (int64_t n = 0; n < t.numel(); ++n) t.data<double>()[n] = u(g);
  return t.to(dtype);
}

double max_rel_error(const Tensor& a, const Tensor& b) {
  if (!a.defined() || !b.defined() || a.shape() != b.shape()) return std::numeric_limits<double>::infinity();
  const Tensor ad = a.to(DType::F64), bd = b.to(DType::F64);
  const double* pa = ad.data<double>();
  const double* pb = bd.data<double>();
  double worst = 0;
  for (int64_t i = 0; i < a.numel(); ++i) {
    const double e = std::abs(pa[i] - pb[i]) / (1 + std::abs(pb[i]));
    if (!(e <= worst)) worst = std::isnan(e) ? std::numeric_limits<double>::infinity() : e;
  }
  return worst;
}

namespace {
// Σ f(x) ⊙ gout, evaluated without a graph.
double weighted_output(const OpFn& fn, const std::vector<Tensor>& xs, const Tensor& gout) {
  NoGrad ng;
  Tensor y = fn(xs);
  return sum(mul(y, gout)).item();
}
}  // namespace

double check_finite_differences(const OpFn& fn, std::vector<Tensor> inputs, const std::set<int>& int_inputs,
                                Tolerance tol, Tensor gout, const std::string& what) {
  for (size_t i = 0; i < inputs.size(); ++i)
    if (!int_inputs.count((int)i)) inputs[i] = inputs[i].to(DType::F64).set_requires_grad(true);
  Tensor y = fn(inputs);
  if (!gout.defined()) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> nd;
    std::vector<double> v(y.numel());
    for (double& e : v) e = nd(rng);
    gout = Tensor::from_vector(v, y.shape());
  } else {
    gout = gout.to(DType::F64);
  }
  y.backward(gout);
  double worst = 0;
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (int_inputs.count((int)i)) continue;
    Tensor analytic = inputs[i].grad();
    Tensor numeric = Tensor::zeros(inputs[i].shape(), DType::F64);
    std::vector<Tensor> probe = inputs;
    for (auto& p : probe) p = p.detach();
    Tensor xi = inputs[i].detach().clone();
    probe[i] = xi;
    double* px = xi.data<double>();
    double* pn = numeric.data<double>();
    for (int64_t e = 0; e < xi.numel(); ++e) {
      const double keep = px[e];
      px[e] = keep + tol.fd_eps;
      const double up = weighted_output(fn, probe, gout);
      px[e] = keep - tol.fd_eps;
      const double down = weighted_output(fn, probe, gout);
      px[e] = keep;
      pn[e] = (up - down) / (2 * tol.fd_eps);
    }
    if (!analytic.defined()) analytic = Tensor::zeros(inputs[i].shape(), DType::F64);
    const double err = max_rel_error(analytic, numeric);
    EXPECT_LE(err, tol.fd) << what << ": input " << i << " analytic vs finite-difference gradient\n analytic "
                           << analytic.str() << "\n numeric  " << numeric.str();
    worst = std::max(worst, err);
  }
  return worst;
}

void check_op(const Fixtures& fx, const std::string& name, const OpFn& fn, const std::set<int>& int_inputs,
              Tolerance tol, bool fd) {
  SCOPED_TRACE(fx.path() + " case " + name);
  std::vector<Tensor> inputs;
  for (int i = 0; fx.has(name + ".in" + std::to_string(i)); ++i)
    inputs.push_back(to_tensor(fx.get(name + ".in" + std::to_string(i)),
                               int_inputs.count(i) ? DType::I64 : DType::F32));
  ASSERT_FALSE(inputs.empty()) << "no inputs for case " << name;
  // 1–2: float32 forward and backward against PyTorch.
  for (size_t i = 0; i < inputs.size(); ++i)
    if (!int_inputs.count((int)i)) inputs[i].set_requires_grad(true);
  Tensor y = fn(inputs);
  const Tensor want = to_tensor(fx.get(name + ".out"), y.dtype());
  ASSERT_EQ(shape_str(y.shape()), shape_str(want.shape())) << name << " output shape";
  EXPECT_LE(max_rel_error(y, want), tol.golden) << name << " forward\n got  " << y.str() << "\n want " << want.str();
  const Tensor gout = to_tensor(fx.get(name + ".gout"), DType::F32);
  y.backward(gout);
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (int_inputs.count((int)i)) continue;
    const Tensor gwant = to_tensor(fx.get(name + ".gin" + std::to_string(i)), DType::F32);
    EXPECT_LE(max_rel_error(inputs[i].grad(), gwant), tol.golden)
        << name << " gradient of input " << i << "\n got  " << inputs[i].grad().str() << "\n want " << gwant.str();
  }
  // 3: float64 analytic backward against finite differences.
  if (fd) {
    std::vector<Tensor> xs;
    for (size_t i = 0; i < inputs.size(); ++i) xs.push_back(inputs[i].detach());
    check_finite_differences(fn, xs, int_inputs, tol, gout, name);
  }
}

}  // namespace sfa::testing
