// Linear and MLP against PyTorch with the same weights (the weights are harness inputs, put into the layer's
// tensors, so their gradients are checked too); the Module registry (names, counts, train/eval, zero_grad);
// Dropout; activation modules. Fixtures: tests/data/nn_core_layers.txt (tests/fixtures/make_nn_core_fixtures.py).
#include <gtest/gtest.h>

#include <cmath>

#include "nn/activation.h"
#include "nn/dropout.h"
#include "nn/linear.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/op_check.h"

using namespace sfa;
using namespace sfa::nn;
using sfa::testing::check_op;
using sfa::testing::Fixtures;
using X = std::vector<Tensor>;

namespace {
const Fixtures& fx() {
  static Fixtures f(sfa::testing::test_data("nn_core_layers.txt"));
  return f;
}

// A model with nesting, buffers and a repeated child type, to check hierarchical names.
class Block : public Module {
 public:
  explicit Block(Rng& rng) {
    proj = register_module("proj", std::make_shared<Linear>(3, 4, true, rng));
    running = register_buffer("running", Tensor::zeros({4}));
    drop = register_module("drop", std::make_shared<Dropout>(0.5, 1));
  }
  std::shared_ptr<Linear> proj;
  std::shared_ptr<Dropout> drop;
  Tensor running;
};
class Net : public Module {
 public:
  explicit Net(Rng& rng) {
    for (int i = 0; i < 2; ++i) blocks.push_back(register_module("enc." + std::to_string(i), std::make_shared<Block>(rng)));
    head = register_module("head", std::make_shared<Linear>(4, 2, false, rng));
  }
  std::vector<std::shared_ptr<Block>> blocks;
  std::shared_ptr<Linear> head;
};
}  // namespace

TEST(Linear, MatchesPyTorch) {
  Rng rng(0);
  auto with_weights = [&rng](int64_t in, int64_t out, bool bias) {
    return std::make_shared<Linear>(in, out, bias, rng);
  };
  check_op(fx(), "linear", [&](const X& x) {
    auto lin = with_weights(4, 5, true);
    lin->weight = x[1], lin->bias = x[2];
    return lin->forward(x[0]);
  });
  check_op(fx(), "linear_nobias_3d", [&](const X& x) {
    auto lin = with_weights(4, 2, false);
    lin->weight = x[1];
    return lin->forward(x[0]);
  });
  check_op(fx(), "linear_1d", [&](const X& x) {
    auto lin = with_weights(4, 3, true);
    lin->weight = x[1], lin->bias = x[2];
    return lin->forward(x[0]);
  });
}

TEST(Linear, MlpMatchesPyTorch) {
  check_op(fx(), "mlp", [](const X& x) {
    Rng rng(0);
    MLP mlp({4, 6, 5, 3}, rng);
    for (size_t i = 0; i < mlp.layers.size(); ++i) {
      mlp.layers[i]->weight = x[1 + 2 * i];
      mlp.layers[i]->bias = x[2 + 2 * i];
    }
    return mlp.forward(x[0]);
  });
}

TEST(Linear, InitialisationIsSeededAndBounded) {
  Rng a(42), b(42), c(43);
  Linear la(16, 8, true, a), lb(16, 8, true, b), lc(16, 8, true, c);
  EXPECT_EQ(la.weight.to_vector<float>(), lb.weight.to_vector<float>());
  EXPECT_NE(la.weight.to_vector<float>(), lc.weight.to_vector<float>());
  // PyTorch's default: kaiming_uniform(a = √5) → U(±1/√fan_in) for the weight, the same bound for the bias.
  const double bound = 1.0 / std::sqrt(16.0);
  double max_abs = 0;
  for (float v : la.weight.to_vector<float>()) max_abs = std::max(max_abs, (double)std::abs(v));
  EXPECT_LE(max_abs, bound);
  EXPECT_GT(max_abs, 0.8 * bound);  // 128 draws reach close to the bound
  for (float v : la.bias.to_vector<float>()) EXPECT_LE(std::abs(v), bound);
  EXPECT_THROW(la.forward(Tensor::zeros({2, 15})), std::invalid_argument);
}

TEST(Module, HierarchicalNamesAndCounts) {
  Rng rng(1);
  Net net(rng);
  std::vector<std::string> names;
  for (auto& [n, t] : net.named_parameters()) names.push_back(n);
  EXPECT_EQ(names, (std::vector<std::string>{"enc.0.proj.weight", "enc.0.proj.bias", "enc.1.proj.weight",
                                             "enc.1.proj.bias", "head.weight"}));
  std::vector<std::string> buffers;
  for (auto& [n, t] : net.named_buffers()) buffers.push_back(n);
  EXPECT_EQ(buffers, (std::vector<std::string>{"enc.0.running", "enc.1.running"}));
  EXPECT_EQ(net.parameter_count(), 2 * (3 * 4 + 4) + 4 * 2);
  EXPECT_EQ(net.parameters().size(), 5u);
  // The registry holds the members' storage, not copies.
  EXPECT_TRUE(net.named_parameters()[0].second.shares_storage_with(net.blocks[0]->proj->weight));
  for (auto& [n, t] : net.named_parameters()) EXPECT_TRUE(t.requires_grad()) << n;
  for (auto& [n, t] : net.named_buffers()) EXPECT_FALSE(t.requires_grad()) << n;
}

TEST(Module, TrainEvalIsRecursive) {
  Rng rng(1);
  Net net(rng);
  EXPECT_TRUE(net.is_training());
  net.eval();
  EXPECT_FALSE(net.is_training());
  EXPECT_FALSE(net.blocks[1]->is_training());
  EXPECT_FALSE(net.blocks[1]->drop->is_training());
  net.train();
  EXPECT_TRUE(net.blocks[0]->drop->is_training());
}

TEST(Module, ZeroGradDropsEveryGradient) {
  Rng rng(1);
  Net net(rng);
  Tensor x = Tensor::ones({5, 3});
  Tensor y = net.head->forward(relu(net.blocks[0]->proj->forward(x)));
  sum(y).backward();
  EXPECT_TRUE(net.blocks[0]->proj->weight.grad().defined());
  EXPECT_TRUE(net.head->weight.grad().defined());
  // d Σ y / d head.weight[o, j] = Σ_rows relu(h)[j]
  Tensor h;
  {
    NoGrad ng;
    h = sum(relu(net.blocks[0]->proj->forward(x)), {0});
  }
  const auto hs = h.to_vector<float>(), g = net.head->weight.grad().to_vector<float>();
  for (int o = 0; o < 2; ++o)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(g[o * 4 + j], hs[j], 1e-5);
  net.zero_grad();
  for (auto& [n, t] : net.named_parameters()) EXPECT_FALSE(t.grad().defined()) << n;
}

TEST(Dropout, TrainScalesEvalIsIdentity) {
  Dropout d(0.25, 7);
  Tensor x = Tensor::ones({4000}).set_requires_grad(true);
  Tensor y = d.forward(x);
  int64_t zeros = 0;
  for (float v : y.to_vector<float>()) {
    if (v == 0.f) ++zeros;
    else EXPECT_FLOAT_EQ(v, 1.f / 0.75f);
  }
  EXPECT_NEAR(zeros / 4000.0, 0.25, 0.03);
  sum(y).backward();  // gradient = the mask
  EXPECT_EQ(x.grad().to_vector<float>(), y.detach().to_vector<float>());
  // the same seed drops the same elements
  Dropout d2(0.25, 7);
  EXPECT_EQ(d2.forward(Tensor::ones({4000})).to_vector<float>(), y.detach().to_vector<float>());
  d.eval();
  Tensor z = d.forward(x);
  EXPECT_TRUE(z.shares_storage_with(x));
  Dropout all(1.0);
  for (float v : all.forward(Tensor::ones({10})).to_vector<float>()) EXPECT_EQ(v, 0.f);
  EXPECT_THROW(Dropout(1.5), std::invalid_argument);
}

TEST(Activations, Modules) {
  Tensor x = Tensor::from_vector<float>({-2, 0.5f}, {2});
  EXPECT_EQ(ReLU().forward(x).to_vector<float>(), (std::vector<float>{0, 0.5f}));
  EXPECT_EQ(LeakyReLU(0.1).forward(x).to_vector<float>(), (std::vector<float>{-0.2f, 0.5f}));
}
