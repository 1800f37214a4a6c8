// Optimizers, LR schedules and gradient clipping against PyTorch 1.13 (tests/data/nn_core_optim.txt from
// tests/fixtures/make_nn_core_fixtures.py): three steps with given gradients must give PyTorch's parameters
// (float32, |a − b| ≤ 2e-6·(1 + |b|)); schedule values agree to 1e-12 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "nn/optim.h"
#include "nn/schedule.h"
#include "tests/common/op_check.h"

using namespace sfa;
using namespace sfa::nn;
using sfa::testing::Fixtures;
using sfa::testing::max_rel_error;
using sfa::testing::to_tensor;

namespace {
const Fixtures& fx() {
  static Fixtures f(sfa::testing::test_data("nn_core_optim.txt"));
  return f;
}
Tensor get(const std::string& name) { return to_tensor(fx().get(name), DType::F32); }

NamedTensors fresh_params() {
  return {{"w", get("init.0").set_requires_grad(true)}, {"b", get("init.1").set_requires_grad(true)}};
}

using MakeOpt = std::function<std::unique_ptr<Optimizer>(NamedTensors)>;

// Runs the fixture's three gradient steps and compares every parameter after every step.
void check_three_steps(const std::string& name, const MakeOpt& make) {
  SCOPED_TRACE(name);
  NamedTensors ps = fresh_params();
  auto opt = make(ps);
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i < 2; ++i) ps[i].second.set_grad(get("grad" + std::to_string(s) + "." + std::to_string(i)));
    opt->step();
    for (int i = 0; i < 2; ++i) {
      const std::string key = name + ".step" + std::to_string(s) + "." + std::to_string(i);
      EXPECT_LE(max_rel_error(ps[i].second, get(key)), 2e-6) << key << "\n got  " << ps[i].second.str();
    }
  }
  if (fx().has(name + ".exp_avg.0")) {
    const NamedTensors st = opt->state();  // w.step, w.exp_avg, w.exp_avg_sq, b.step, ...
    ASSERT_EQ(st.size(), 6u);
    EXPECT_EQ(st[0].first, "w.step");
    EXPECT_EQ(st[0].second.data<int64_t>()[0], 3);
    EXPECT_EQ(st[1].first, "w.exp_avg");
    EXPECT_LE(max_rel_error(st[1].second, get(name + ".exp_avg.0")), 2e-6);
    EXPECT_LE(max_rel_error(st[2].second, get(name + ".exp_avg_sq.0")), 2e-6);
    EXPECT_LE(max_rel_error(st[4].second, get(name + ".exp_avg.1")), 2e-6);
    EXPECT_LE(max_rel_error(st[5].second, get(name + ".exp_avg_sq.1")), 2e-6);
  }
}
}  // namespace

TEST(Optimizers, SgdMomentumMatchesPyTorch) {
  check_three_steps("sgd_momentum", [](NamedTensors p) {
    SGDOptions o;
    o.lr = 0.1, o.momentum = 0.9, o.dampening = 0.1, o.weight_decay = 0.01;
    return std::make_unique<SGD>(p, o);
  });
  check_three_steps("sgd_nesterov", [](NamedTensors p) {
    SGDOptions o;
    o.lr = 0.05, o.momentum = 0.8, o.nesterov = true, o.weight_decay = 0.02;
    return std::make_unique<SGD>(p, o);
  });
  check_three_steps("sgd_plain", [](NamedTensors p) {
    SGDOptions o;
    o.lr = 0.1;
    return std::make_unique<SGD>(p, o);
  });
}

TEST(Optimizers, AdamMatchesPyTorch) {
  check_three_steps("adam", [](NamedTensors p) {
    AdamOptions o;
    o.lr = 0.01, o.beta1 = 0.9, o.beta2 = 0.99, o.eps = 1e-6, o.weight_decay = 0.1;
    return std::make_unique<Adam>(p, o);
  });
  check_three_steps("adam_big_eps", [](NamedTensors p) {
    AdamOptions o;
    o.lr = 0.05, o.eps = 0.1;
    return std::make_unique<Adam>(p, o);
  });
}

TEST(Optimizers, AdamWMatchesPyTorch) {
  check_three_steps("adamw", [](NamedTensors p) {
    AdamOptions o;
    o.lr = 0.01, o.beta1 = 0.8, o.beta2 = 0.95, o.eps = 1e-8, o.weight_decay = 0.1;
    return std::make_unique<AdamW>(p, o);
  });
}

TEST(Optimizers, ParametersWithoutGradientAreSkipped) {
  NamedTensors ps = fresh_params();
  Adam opt(ps, AdamOptions{});
  const auto before = ps[1].second.to_vector<float>();
  ps[0].second.set_grad(get("grad0.0"));
  opt.step();
  EXPECT_EQ(ps[1].second.to_vector<float>(), before);
  EXPECT_EQ(opt.state()[0].second.data<int64_t>()[0], 1);  // w.step
  EXPECT_EQ(opt.state()[3].second.data<int64_t>()[0], 0);  // b.step
  // zero_grad drops the gradients; the next step is a no-op.
  opt.zero_grad();
  EXPECT_FALSE(ps[0].second.grad().defined());
  const auto w = ps[0].second.to_vector<float>();
  opt.step();
  EXPECT_EQ(ps[0].second.to_vector<float>(), w);
}

TEST(Optimizers, LoadStateListsEveryMismatch) {
  NamedTensors ps = fresh_params();
  Adam opt(ps, AdamOptions{});
  NamedTensors saved = opt.state();
  saved.erase(saved.begin() + 1);                           // w.exp_avg missing
  saved[3].second = Tensor::zeros({7});                     // b.exp_avg wrong shape
  saved.emplace_back("extra.exp_avg", Tensor::zeros({1}));  // unexpected
  try {
    opt.load_state(saved, "test state");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test state"), std::string::npos) << msg;
    EXPECT_NE(msg.find("missing 'w.exp_avg'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'b.exp_avg' is float32 [7], expected float32 [5]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unexpected 'extra.exp_avg'"), std::string::npos) << msg;
  }
  EXPECT_THROW(SGD(ps, SGDOptions{0.1, 0.0, 0.0, 0.0, true}), std::invalid_argument);  // nesterov w/o momentum
  EXPECT_THROW(SGD(NamedTensors{ps[0], ps[0]}, SGDOptions{}), std::invalid_argument);   // duplicate name
}

TEST(Schedules, StepLRMatchesPyTorch) {
  NamedTensors ps = fresh_params();
  SGD opt(ps, SGDOptions{0.1});
  StepLR sched(opt, 3, 0.5);
  const auto want = to_tensor(fx().get("steplr"), DType::F64).to_vector<double>();
  for (size_t e = 0; e < want.size(); ++e) {
    EXPECT_NEAR(opt.lr(), want[e], 1e-12 * want[e]) << "epoch " << e;
    sched.step();
  }
}

TEST(Schedules, CosineMatchesPyTorchAndResumes) {
  NamedTensors ps = fresh_params();
  SGD opt(ps, SGDOptions{0.1});
  CosineAnnealingLR sched(opt, 5, 0.001);
  const auto want = to_tensor(fx().get("cosine"), DType::F64).to_vector<double>();  // 14 epochs: past T_max
  for (size_t e = 0; e < want.size(); ++e) {
    EXPECT_NEAR(opt.lr(), want[e], 1e-12 * want[e]) << "epoch " << e;
    sched.step();
  }
  // Resume: a new schedule with the same base lr, set to the saved epoch, gives the same lr.
  SGD opt2(fresh_params(), SGDOptions{0.1});
  CosineAnnealingLR again(opt2, 5, 0.001);
  again.set_epoch(7);
  EXPECT_NEAR(opt2.lr(), want[7], 1e-12 * want[7]);
  EXPECT_THROW(CosineAnnealingLR(opt2, 0), std::invalid_argument);
}

TEST(Clipping, ClipGradNormMatchesPyTorch) {
  for (auto [name, max_norm] : {std::pair<const char*, double>{"clip", 1.0}, {"noclip", 100.0}}) {
    SCOPED_TRACE(name);
    NamedTensors ps = fresh_params();
    for (int i = 0; i < 2; ++i) ps[i].second.set_grad(get("grad0." + std::to_string(i)));
    const double total = clip_grad_norm({ps[0].second, ps[1].second}, max_norm);
    EXPECT_NEAR(total, get(std::string(name) + ".total").item(), 1e-5);
    for (int i = 0; i < 2; ++i)
      EXPECT_LE(max_rel_error(ps[i].second.grad(), get(std::string(name) + ".grad." + std::to_string(i))), 1e-6);
  }
}
