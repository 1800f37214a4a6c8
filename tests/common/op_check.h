// The one harness every op and layer test goes through (ggml's test-backend-ops idea):
//   1. forward in float32 against the PyTorch golden output,
//   2. backward in float32 against PyTorch's input gradients for the same upstream gradient,
//   3. backward in float64 against central finite differences of  L(x) = Σ f(x) ⊙ gout.
#pragma once
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "tensor/tensor.h"
#include "tests/common/fixtures.h"

namespace sfa::testing {

using OpFn = std::function<Tensor(const std::vector<Tensor>&)>;

struct Tolerance {
  double golden = 1e-5;     // |a - b| <= golden * (1 + |b|) for float32 vs PyTorch
  double fd = 1e-6;         // same form for analytic vs numeric in double
  double fd_eps = 1e-6;     // central-difference step
};

Tensor to_tensor(const FixtureTensor& f, DType dtype);

// Uniform in [-1, 1] from std::mt19937(seed), drawn in double and cast to `dtype` (the sparse suites' inputs).
Tensor uniform_tensor(const Shape& shape, unsigned seed, DType dtype = DType::F64);

// Max over elements of |a - b| / (1 + |b|); shapes must match (else +inf).
double max_rel_error(const Tensor& a, const Tensor& b);

// Checks case `name` of fixture file `fx` (inputs name.in0.., out, gout, gin0..). `int_inputs` are int64 (indices).
// Runs all three checks above with gtest assertions; `fd` = false skips step 3 (e.g. for ops with kinks).
void check_op(const Fixtures& fx, const std::string& name, const OpFn& fn, const std::set<int>& int_inputs = {},
              Tolerance tol = {}, bool fd = true);

// Step 3 alone on given float64 inputs (those in `int_inputs` are left alone), upstream gradient `gout`
// (random when undefined). Returns the max relative error, and adds a gtest failure when above tol.fd.
double check_finite_differences(const OpFn& fn, std::vector<Tensor> inputs, const std::set<int>& int_inputs = {},
                                Tolerance tol = {}, Tensor gout = Tensor(), const std::string& what = "");

}  // namespace sfa::testing
