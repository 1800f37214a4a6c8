// Autograd semantics: hand-computed gradients, fan-out accumulation, graph freeing, NoGrad, views, errors,
// and thread-count independence of the kernels.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/op_check.h"

using namespace sfa;

namespace {
Tensor vec(std::vector<float> v, Shape s) { return Tensor::from_vector(v, s); }
Tensor randn(Shape s, uint64_t seed, DType dt = DType::F32) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  std::vector<double> v(numel_of(s));
  for (double& e : v) e = nd(rng);
  return Tensor::from_vector(v, s).to(dt);
}
}  // namespace

TEST(Autograd, HandComputedChain) {
  // y = sum((a * b + a)^2), a = [1, 2], b = [3, -1]:  u = a*b + a = [4, 0];  dy/da = 2u(b + 1) = [32, 0],
  // dy/db = 2u·a = [8, 0]
  Tensor a = vec({1, 2}, {2}).set_requires_grad();
  Tensor b = vec({3, -1}, {2}).set_requires_grad();
  Tensor y = sum(pow(a * b + a, 2.0));
  EXPECT_DOUBLE_EQ(y.item(), 16.0);
  y.backward();
  EXPECT_EQ(a.grad().to_vector<float>(), (std::vector<float>{32, 0}));
  EXPECT_EQ(b.grad().to_vector<float>(), (std::vector<float>{8, 0}));
}

TEST(Autograd, FanOutAccumulates) {
  // x used three times: y = x*x + x  → dy/dx = 2x + 1
  Tensor x = vec({0.5f, -2.f, 3.f}, {3}).set_requires_grad();
  Tensor y = sum(x * x + x);
  y.backward();
  EXPECT_EQ(x.grad().to_vector<float>(), (std::vector<float>{2.f, -3.f, 7.f}));
  // A second graph accumulates into the same leaf gradient.
  sum(x * 2.0).backward();
  EXPECT_EQ(x.grad().to_vector<float>(), (std::vector<float>{4.f, -1.f, 9.f}));
  x.zero_grad();
  EXPECT_FALSE(x.grad().defined());
}

TEST(Autograd, DeepChainHasNoRecursionLimit) {
  Tensor x = Tensor::full({4}, 1.0).set_requires_grad();
  Tensor y = x;
  for (int i = 0; i < 200000; ++i) y = y + 0.0;  // a 200k-node chain
  sum(y).backward();
  EXPECT_EQ(x.grad().to_vector<float>(), (std::vector<float>{1, 1, 1, 1}));
}

TEST(Autograd, SecondBackwardOnFreedGraphIsAnError) {
  Tensor x = vec({1, 2}, {2}).set_requires_grad();
  Tensor y = sum(exp(x));
  y.backward();
  try {
    y.backward();
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("already freed"), std::string::npos) << e.what();
  }
}

TEST(Autograd, GraphFreedDuringBackwardReleasesSavedTensors) {
  Tensor x = randn({64}, 1).set_requires_grad();
  std::weak_ptr<TensorImpl> saved;
  Tensor y;
  {
    Tensor e = exp(x);  // exp saves its output for the backward
    saved = e.impl_ptr();
    y = sum(e * 3.0);
  }
  // e's handle is gone; its storage is still referenced by the saved detach inside exp's node
  y.backward();
  EXPECT_TRUE(y.grad_fn()->freed);
  EXPECT_TRUE(y.grad_fn()->next.empty());
  EXPECT_FALSE(y.grad_fn()->backward);
}

TEST(Autograd, UnneededInputsAreNotKeptAlive) {
  // add's backward needs no values: neither input's storage may be held by the graph.
  std::weak_ptr<Storage> sa, sb;
  Tensor y;
  Tensor a = randn({8}, 2).set_requires_grad();
  {
    Tensor b = randn({8}, 3);
    Tensor c = a * 2.0;
    sb = b.impl()->storage;
    sa = c.impl()->storage;
    y = sum(add(c, b));
  }
  EXPECT_TRUE(sa.expired());
  EXPECT_TRUE(sb.expired());
  y.backward();
  EXPECT_EQ(a.grad().to_vector<float>(), std::vector<float>(8, 2.f));
}

TEST(Autograd, NoGradRecordsNothing) {
  Tensor x = vec({1, 2}, {2}).set_requires_grad();
  {
    NoGrad ng;
    Tensor y = x * 3.0;
    EXPECT_FALSE(y.requires_grad());
    EXPECT_FALSE(y.grad_fn());
  }
  Tensor z = x * 3.0;
  EXPECT_TRUE(z.requires_grad());
  EXPECT_THROW(sum(vec({1}, {1}) * 2.0).backward(), std::invalid_argument);  // no input requires grad
}

TEST(Autograd, NonScalarBackwardNeedsAGradient) {
  Tensor x = vec({1, 2}, {2}).set_requires_grad();
  Tensor y = x * 2.0;
  EXPECT_THROW(y.backward(), std::invalid_argument);
  EXPECT_THROW(y.backward(Tensor::ones({3})), std::invalid_argument);
  y.backward(vec({1, 10}, {2}));
  EXPECT_EQ(x.grad().to_vector<float>(), (std::vector<float>{2, 20}));
}

TEST(Autograd, OnlyLeavesAcceptRequiresGrad) {
  Tensor x = vec({1}, {1}).set_requires_grad();
  Tensor y = x * 2.0;
  EXPECT_THROW(y.set_requires_grad(false), std::invalid_argument);
  EXPECT_THROW(Tensor::arange(3).set_requires_grad(), std::invalid_argument);
  EXPECT_FALSE(y.detach().requires_grad());
}

TEST(Views, ReshapeAndOuterNarrowShareStorage) {
  Tensor x = Tensor::arange(12, DType::F32);
  Tensor r = reshape(x, {3, 4});
  EXPECT_TRUE(r.shares_storage_with(x));
  Tensor n = narrow(r, 0, 1, 2);
  EXPECT_TRUE(n.shares_storage_with(x));
  EXPECT_EQ(n.at({0, 0}), 4.0);
  Tensor inner = narrow(r, 1, 1, 2);  // not contiguous in memory → a copy
  EXPECT_FALSE(inner.shares_storage_with(x));
  EXPECT_EQ(inner.to_vector<float>(), (std::vector<float>{1, 2, 5, 6, 9, 10}));
  r.data<float>()[0] = 42;  // writes through the view
  EXPECT_EQ(x.data<float>()[0], 42);
}

TEST(Broadcasting, EveryBinaryOpBroadcastsBothWays) {
  const Tensor a = randn({3, 1, 4}, 4), b = randn({5, 1}, 5);
  using Fn = Tensor (*)(const Tensor&, const Tensor&);
  for (Fn f : {static_cast<Fn>(add), static_cast<Fn>(sub), static_cast<Fn>(mul), static_cast<Fn>(div),
               static_cast<Fn>(maximum), static_cast<Fn>(minimum)}) {
    const Tensor y = f(a, b);
    ASSERT_EQ(y.shape(), (Shape{3, 5, 4}));
    const Tensor yt = f(b, a);  // the other order broadcasts the same way
    ASSERT_EQ(yt.shape(), (Shape{3, 5, 4}));
    for (int64_t i : {0, 1, 2})
      for (int64_t j : {0, 4})
        for (int64_t k : {0, 3}) {
          const Tensor ai = vec({(float)a.at({i, 0, k})}, {1}), bj = vec({(float)b.at({j, 0})}, {1});
          EXPECT_FLOAT_EQ(y.at({i, j, k}), f(ai, bj).item());
          EXPECT_FLOAT_EQ(yt.at({i, j, k}), f(bj, ai).item());
        }
  }
  // and their gradients sum back to each input's shape, checked by finite differences
  for (auto op : {0, 1, 2, 3}) {
    sfa::testing::check_finite_differences(
        [op](const std::vector<Tensor>& x) {
          switch (op) {
            case 0: return x[0] + x[1];
            case 1: return x[0] - x[1];
            case 2: return x[0] * x[1];
            default: return x[0] / (x[1] * x[1] + 1.0);
          }
        },
        {a.to(DType::F64), b.to(DType::F64)}, {}, {}, Tensor(), "broadcast op " + std::to_string(op));
  }
}

TEST(Errors, ShapeMismatchNamesOpAndBothShapes) {
  try {
    add(Tensor::zeros({2, 3}), Tensor::zeros({4}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "add: shapes [2, 3] and [4] are not broadcastable");
  }
  try {
    matmul(Tensor::zeros({2, 3}), Tensor::zeros({4, 5}));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "matmul: inner dims differ, [2, 3] @ [4, 5]");
  }
  try {
    mul(Tensor::zeros({2}), Tensor::zeros({2}, DType::F64));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mul: dtype mismatch, float32 [2] vs float64 [2]");
  }
  EXPECT_THROW(reshape(Tensor::zeros({2, 3}), {4}), std::invalid_argument);
  EXPECT_THROW(concat({Tensor::zeros({2, 3}), Tensor::zeros({3, 3})}, 1), std::invalid_argument);
  EXPECT_THROW(permute(Tensor::zeros({2, 3}), {0, 0}), std::invalid_argument);
  EXPECT_THROW(sum(Tensor::zeros({2, 3}), {2}), std::invalid_argument);
  EXPECT_THROW(Tensor::zeros({1, 1, 1, 1, 1, 1, 1}), std::invalid_argument);  // more than 6 dims
  EXPECT_THROW(exp(Tensor::arange(3)), std::invalid_argument);                 // int64 is not differentiable math
}

TEST(Errors, BadIndicesAreRejectedBeforeAnyRead) {
  const Tensor x = Tensor::zeros({4, 3});
  try {
    index_select(x, 0, Tensor::from_vector<int64_t>({0, 4}, {2}));
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_STREQ(e.what(), "index_select: index 4 out of range [0, 4) for dim 0 of [4, 3]");
  }
  EXPECT_THROW(index_select(x, 0, Tensor::from_vector<int64_t>({-1}, {1})), std::out_of_range);
  EXPECT_THROW(gather(x, 1, Tensor::from_vector<int64_t>({3, 0, 0, 0}, {4, 1})), std::out_of_range);
  EXPECT_THROW(scatter_add(x, 0, Tensor::from_vector<int64_t>({9}, {1, 1}), Tensor::zeros({1, 1})),
               std::out_of_range);
  EXPECT_THROW(index_select(x, 0, Tensor::zeros({2})), std::invalid_argument);  // float index
  EXPECT_THROW(narrow(x, 1, 2, 2), std::out_of_range);
  EXPECT_THROW(x.at({4, 0}), std::out_of_range);
}

TEST(Determinism, ResultsDoNotDependOnThreadCount) {
  // Large enough to cross the parallel grain in every kernel family.
  const Tensor a = randn({300, 700}, 6), b = randn({700, 200}, 7), c = randn({1, 700}, 8);
  const Tensor idx = Tensor::from_vector<int64_t>([] {
    std::vector<int64_t> v(5000);
    for (size_t i = 0; i < v.size(); ++i) v[i] = (i * 7919) % 300;
    return v;
  }(), {5000});
  auto run = [&] {
    Tensor x = a.detach().set_requires_grad();
    Tensor h = softmax(relu(x * c + 0.1), 1);
    Tensor s = index_select(h, 0, idx);
    Tensor y = sum(matmul(s, b) * 0.5) + sum(max(x, 0)) + sum(mean(x, {1}));
    y.backward();
    return std::make_pair(y.item(), x.grad().to_vector<float>());
  };
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = run();
  omp_set_num_threads(2);
  const auto two = run();
  omp_set_num_threads(saved);
  EXPECT_EQ(one.first, two.first);
  EXPECT_TRUE(one.second == two.second) << "gradients differ between 1 and 2 threads";
}
