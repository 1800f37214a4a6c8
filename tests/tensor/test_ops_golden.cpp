// Every tensor op through the shared harness: float32 forward/backward vs PyTorch, float64 backward vs finite
// differences. Fixtures: tests/data/tensor_ops.txt from tests/fixtures/make_tensor_fixtures.py.
#include <gtest/gtest.h>

#include "tensor/ops.h"
#include "tests/common/op_check.h"

using namespace sfa;
using sfa::testing::check_op;
using sfa::testing::Fixtures;
using X = std::vector<Tensor>;

namespace {
const Fixtures& fx() {
  static Fixtures f(sfa::testing::test_data("tensor_ops.txt"));
  return f;
}
}  // namespace

#define OP_CASE(name, ...) \
  TEST(TensorOpsGolden, name) { check_op(fx(), #name, __VA_ARGS__); }

OP_CASE(add_same, [](const X& x) { return add(x[0], x[1]); })
OP_CASE(add_bcast, [](const X& x) { return x[0] + x[1]; })
OP_CASE(add_bcast2, [](const X& x) { return x[0] + x[1]; })
OP_CASE(sub_bcast, [](const X& x) { return x[0] - x[1]; })
OP_CASE(mul_bcast, [](const X& x) { return x[0] * x[1]; })
OP_CASE(div_bcast, [](const X& x) { return x[0] / x[1]; })
OP_CASE(pow_tt, [](const X& x) { return pow(x[0], x[1]); })
OP_CASE(maximum, [](const X& x) { return maximum(x[0], x[1]); })
OP_CASE(minimum, [](const X& x) { return minimum(x[0], x[1]); })
OP_CASE(where, [](const X& x) { return where(x[0], x[1], x[2]); }, {0})
OP_CASE(add_scalar, [](const X& x) { return x[0] + 1.5; })
OP_CASE(mul_scalar, [](const X& x) { return x[0] * -2.5; })
OP_CASE(pow_scalar, [](const X& x) { return pow(x[0], 3.0); })
OP_CASE(pow_scalar_frac, [](const X& x) { return pow(x[0], 0.5); })

OP_CASE(neg, [](const X& x) { return -x[0]; })
OP_CASE(exp, [](const X& x) { return exp(x[0]); })
OP_CASE(log, [](const X& x) { return log(x[0]); })
OP_CASE(sqrt, [](const X& x) { return sqrt(x[0]); })
OP_CASE(abs, [](const X& x) { return abs(x[0]); })
OP_CASE(clamp, [](const X& x) { return clamp(x[0], -1.0, 0.5); })
OP_CASE(relu, [](const X& x) { return relu(x[0]); })
OP_CASE(leaky_relu, [](const X& x) { return leaky_relu(x[0], 0.1); })
OP_CASE(sigmoid, [](const X& x) { return sigmoid(x[0]); })
OP_CASE(tanh, [](const X& x) { return tanh(x[0]); })
OP_CASE(softplus, [](const X& x) { return softplus(x[0]); })
OP_CASE(softplus_beta, [](const X& x) { return softplus(x[0], 2.0, 10.0); })

OP_CASE(sum_all, [](const X& x) { return sum(x[0]); })
OP_CASE(sum_02_keep, [](const X& x) { return sum(x[0], {0, 2}, true); })
OP_CASE(sum_1, [](const X& x) { return sum(x[0], {1}); })
OP_CASE(sum_0, [](const X& x) { return sum(x[0], {0}); })
OP_CASE(sum_last, [](const X& x) { return sum(x[0], {-1}); })
OP_CASE(mean_12, [](const X& x) { return mean(x[0], {1, 2}); })
OP_CASE(max_1, [](const X& x) { return max(x[0], 1); })
OP_CASE(min_0_keep, [](const X& x) { return min(x[0], 0, true); })
OP_CASE(softmax_1, [](const X& x) { return softmax(x[0], 1); })
OP_CASE(log_softmax_last, [](const X& x) { return log_softmax(x[0], -1); })

OP_CASE(matmul_2d, [](const X& x) { return matmul(x[0], x[1]); })
OP_CASE(matmul_batched, [](const X& x) { return matmul(x[0], x[1]); })
OP_CASE(matmul_fold, [](const X& x) { return matmul(x[0], x[1]); })
OP_CASE(matmul_lhs2d, [](const X& x) { return matmul(x[0], x[1]); })
OP_CASE(matmul_bcast, [](const X& x) { return matmul(x[0], x[1]); })

OP_CASE(reshape, [](const X& x) { return reshape(x[0], {4, -1}); })
OP_CASE(permute, [](const X& x) { return permute(x[0], {2, 0, 1}); })
OP_CASE(transpose, [](const X& x) { return transpose(x[0], 0, 2); })
OP_CASE(concat_1, [](const X& x) { return concat({x[0], x[1]}, 1); })
OP_CASE(stack_0, [](const X& x) { return stack({x[0], x[1]}, 0); })
OP_CASE(stack_last, [](const X& x) { return stack({x[0], x[1]}, -1); })
OP_CASE(narrow_1, [](const X& x) { return narrow(x[0], 1, 1, 2); })
OP_CASE(narrow_0, [](const X& x) { return narrow(x[0], 0, 1, 2); })
OP_CASE(expand, [](const X& x) { return expand(x[0], {2, 3, 4}); })

OP_CASE(index_select_0, [](const X& x) { return index_select(x[0], 0, x[1]); }, {1})
OP_CASE(index_select_1, [](const X& x) { return index_select(x[0], 1, x[1]); }, {1})
OP_CASE(gather_1, [](const X& x) { return gather(x[0], 1, x[1]); }, {1})
OP_CASE(gather_0, [](const X& x) { return gather(x[0], 0, x[1]); }, {1})
OP_CASE(scatter_add_0, [](const X& x) { return scatter_add(x[0], 0, x[1], x[2]); }, {1})

// Every case in the fixture file has a test above (a new fixture without a test fails here).
TEST(TensorOpsGolden, EveryFixtureCaseIsTested) {
  const auto* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
  std::set<std::string> tested;
  for (int i = 0; i < suite->total_test_count(); ++i) tested.insert(suite->GetTestInfo(i)->name());
  for (const std::string& n : fx().names_with_prefix("")) {
    const std::string c = n.substr(0, n.find('.'));
    EXPECT_TRUE(tested.count(c)) << "fixture case " << c << " has no test";
  }
}
