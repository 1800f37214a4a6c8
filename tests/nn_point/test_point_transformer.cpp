// Point Transformer layers (nn/point_transformer.h) against PyTorch golden fixtures written by
// tests/fixtures/make_point_fixtures.py: same weights (loaded by the reference's parameter names), same inputs;
// forward output, gradients of the input and of every parameter, and the BatchNorm running statistics.
// Every check runs twice: in float64 (the module's tensors converted in place) against the float64 references
// with |got - want| <= 1e-8 * (1 + |want|), which pins the semantics down, and in float32 (the product) with
// 2e-4 (5e-3 for the whole network, where train-mode BatchNorm over a 4-point level amplifies float32 rounding).
#include <gtest/gtest.h>

#include <omp.h>

#include <set>

#include "nn/point_transformer.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/fixtures.h"
#include "tests/common/op_check.h"
#include "tests/nn_point/module_dtype.h"

using namespace sfa;
using namespace sfa::nn;
using sfa::testing::Fixtures;
using sfa::testing::max_rel_error;
using sfa::testing::test_data;
using sfa::testing::to_tensor;

namespace {

struct Precision {
  DType dtype;
  double tol;
};
const Precision kDouble{DType::F64, 1e-8}, kFloat{DType::F32, 2e-4};

bool is_counter(const std::string& name) { return name.find("num_batches_tracked") != std::string::npos; }

// Copies every fixture tensor `<prefix>param.<name>` into the module's parameter/buffer <name>, and checks that the
// two name sets are the same (so sfa's names are the reference's).
void load_reference(const Module& m, const Fixtures& fx, const std::string& prefix = "") {
  const std::string head = prefix + "param.";
  std::set<std::string> want, have;
  for (const auto& n : fx.names_with_prefix(head)) want.insert(n.substr(head.size()));
  auto all = m.named_parameters();
  for (auto& nb : m.named_buffers()) all.push_back(nb);
  for (auto& [name, t] : all) {
    if (is_counter(name)) continue;
    have.insert(name);
    if (!fx.has(head + name)) continue;
    const auto& f = fx.get(head + name);
    ASSERT_EQ(shape_str(f.shape), shape_str(t.shape())) << name;
    dispatch_float(t.dtype(), "load_reference", [&](auto tag) {
      using T = decltype(tag);
      T* d = t.template data<T>();
      for (size_t i = 0; i < f.values.size(); ++i) d[i] = T(f.values[i]);
    });
  }
  EXPECT_EQ(have, want) << "parameter names differ from the reference's";
}

void expect_close(const Tensor& got, const Fixtures& fx, const std::string& name, double tol) {
  ASSERT_TRUE(got.defined()) << name << " is undefined";
  const Tensor want = to_tensor(fx.get(name), got.dtype());
  EXPECT_LE(max_rel_error(got, want), tol) << name << "\n got  " << got.str() << "\n want " << want.str();
}

void expect_param_grads(const Module& m, const Fixtures& fx, double tol, const std::string& prefix = "") {
  for (auto& [name, t] : m.named_parameters()) expect_close(t.grad(), fx, prefix + "grad." + name, tol);
}

void expect_running_stats(const Module& m, const Fixtures& fx, double tol, const std::string& prefix = "") {
  int checked = 0;
  for (auto& [name, t] : m.named_buffers()) {
    if (is_counter(name)) continue;
    expect_close(t, fx, prefix + "after." + name, std::min(tol, 1e-5));
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

Offsets offsets_of(const Fixtures& fx, const std::string& name) {
  const auto& v = fx.get(name).values;
  return Offsets(v.begin(), v.end());
}

}  // namespace

TEST(PointTransformer, LayerMatchesReference) {
  const Fixtures fx(test_data("nn_point_layer.txt"));
  for (const Precision& pr : {kDouble, kFloat}) {
    SCOPED_TRACE(dtype_name(pr.dtype));
    Rng rng(1);
    PointTransformerLayer layer(16, 8, 8, rng);
    if (pr.dtype == DType::F64) sfa::testing::module_to_double(layer);
    load_reference(layer, fx);
    const Tensor p = to_tensor(fx.get("input.p"), pr.dtype);
    Tensor x = to_tensor(fx.get("input.x"), pr.dtype).set_requires_grad(true);
    const Tensor out = layer.forward(p, x, Offsets{p.size(0)});
    expect_close(out, fx, "output", pr.tol);
    sum(mul(out, to_tensor(fx.get("R"), pr.dtype))).backward();
    expect_close(x.grad(), fx, "grad.input.x", pr.tol);
    expect_param_grads(layer, fx, pr.tol);
    expect_running_stats(layer, fx, pr.tol);
  }
}

TEST(PointTransformer, BlockMatchesReferenceInTrainAndEval) {
  const Fixtures fx(test_data("nn_point_block.txt"));
  for (const Precision& pr : {kDouble, kFloat}) {
    SCOPED_TRACE(dtype_name(pr.dtype));
    Rng rng(2);
    PointTransformerBlock block(16, 8, 8, rng);
    if (pr.dtype == DType::F64) sfa::testing::module_to_double(block);
    load_reference(block, fx);
    const Tensor p = to_tensor(fx.get("input.p"), pr.dtype);
    Tensor x = to_tensor(fx.get("input.x"), pr.dtype).set_requires_grad(true);
    const Offsets o{p.size(0)};
    block.eval();
    {
      NoGrad ng;
      expect_close(block.forward(p, x, o), fx, "eval_output", pr.tol);
    }
    block.train();
    const Tensor out = block.forward(p, x, o);
    expect_close(out, fx, "output", pr.tol);
    sum(mul(out, to_tensor(fx.get("R"), pr.dtype))).backward();
    expect_close(x.grad(), fx, "grad.input.x", pr.tol);
    expect_param_grads(block, fx, pr.tol);
    expect_running_stats(block, fx, pr.tol);
  }
}

TEST(PointTransformer, TransitionDownUpPairMatchesReference) {
  const Fixtures fx(test_data("nn_point_transition.txt"));
  for (const Precision& pr : {kDouble, kFloat}) {
    SCOPED_TRACE(dtype_name(pr.dtype));
    Rng rng(3);
    TransitionDown down(8, 16, 4, 8, rng);
    TransitionUp up(16, 8, rng);
    if (pr.dtype == DType::F64) {
      sfa::testing::module_to_double(down);
      sfa::testing::module_to_double(up);
    }
    load_reference(down, fx, "down.");
    load_reference(up, fx, "up.");
    const Tensor p = to_tensor(fx.get("input.p"), pr.dtype);
    Tensor x = to_tensor(fx.get("input.x"), pr.dtype).set_requires_grad(true);
    const PointLevel fine{p, x, offsets_of(fx, "input.offset")};
    const PointLevel coarse = down.forward(fine);
    EXPECT_EQ(coarse.o, (Offsets{12, 20}));
    expect_close(coarse.p, fx, "down_p", 1e-7);
    expect_close(coarse.x, fx, "down_x", pr.tol);
    const Tensor out = up.forward(fine, coarse);
    expect_close(out, fx, "output", pr.tol);
    sum(mul(out, to_tensor(fx.get("R"), pr.dtype))).backward();
    expect_close(x.grad(), fx, "grad.input.x", pr.tol);
    expect_param_grads(down, fx, pr.tol, "down.");
    expect_param_grads(up, fx, pr.tol, "up.");
  }
}

PointTransformerConfig small_seg_config() {
  PointTransformerConfig c;
  c.in_channels = 6;
  c.out_channels = 3;
  c.planes = {8, 8, 16};
  c.blocks = {1, 0, 1};
  c.strides = {1, 4, 4};
  c.nsample = {8, 8, 8};
  return c;
}

// Two clouds (40 + 32 points); the coarsest level has 2 points per cloud, fewer than k = 8 (k' = 2) and fewer than
// the 3 neighbours of the interpolation (k' = 2): the reference semantics with k' = min(k, n) match PyTorch.
TEST(PointTransformer, SegmentationNetworkMatchesReferenceWithFewerPointsThanK) {
  const Fixtures fx(test_data("nn_point_seg.txt"));
  for (const Precision& pr : {kDouble, Precision{DType::F32, 5e-3}}) {
    SCOPED_TRACE(dtype_name(pr.dtype));
    Rng rng(4);
    PointTransformerSeg net(small_seg_config(), rng);
    if (pr.dtype == DType::F64) sfa::testing::module_to_double(net);
    load_reference(net, fx);
    const Tensor p = to_tensor(fx.get("input.p"), pr.dtype);
    Tensor x = to_tensor(fx.get("input.x"), pr.dtype).set_requires_grad(true);
    const Tensor out = net.forward(p, x, offsets_of(fx, "input.offset"));
    expect_close(out, fx, "output", pr.tol);
    sum(mul(out, to_tensor(fx.get("R"), pr.dtype))).backward();
    expect_close(x.grad(), fx, "grad.input.x", pr.tol);
    expect_param_grads(net, fx, pr.tol);
    expect_running_stats(net, fx, pr.tol);
  }
}

TEST(PointTransformer, ListOfCloudsEqualsConcatenatedBatch) {
  const Fixtures fx(test_data("nn_point_seg.txt"));
  Rng rng(5);
  PointTransformerSeg net(small_seg_config(), rng);
  load_reference(net, fx);
  net.eval();  // eval: the two calls must not differ through running-statistic updates
  NoGrad ng;
  const Tensor p = to_tensor(fx.get("input.p"), DType::F32);
  const Tensor x = to_tensor(fx.get("input.x"), DType::F32);
  const Tensor batch = net.forward(p, x, Offsets{40, 72});
  const Tensor listed = net.forward({narrow(p, 0, 0, 40), narrow(p, 0, 40, 32)}, {narrow(x, 0, 0, 40), narrow(x, 0, 40, 32)});
  EXPECT_EQ(max_rel_error(listed, batch), 0.0);
  // Clouds are independent in eval mode: the second cloud alone gives its rows of the batch.
  const Tensor alone = net.forward(narrow(p, 0, 40, 32), narrow(x, 0, 40, 32), Offsets{32});
  EXPECT_LE(max_rel_error(alone, narrow(batch, 0, 40, 32)), 1e-6);
}

TEST(PointTransformer, ReferenceConfigurationHasTheReferenceStructure) {
  const Fixtures fx(test_data("nn_point_seg_structure.txt"));
  PointTransformerConfig c;  // defaults = the reference configuration
  c.in_channels = 6;
  c.out_channels = 13;
  Rng rng(6);
  PointTransformerSeg net(c, rng);
  EXPECT_EQ(net.parameter_count(), int64_t(fx.get("parameter_count").values[0]));
  std::set<std::string> want, have;
  for (const auto& n : fx.names_with_prefix("shape.")) want.insert(n.substr(6));
  auto all = net.named_parameters();
  for (auto& nb : net.named_buffers()) all.push_back(nb);
  for (auto& [name, t] : all) {
    if (is_counter(name)) continue;
    have.insert(name);
    if (!fx.has("shape." + name)) continue;
    const auto& s = fx.get("shape." + name).values;
    EXPECT_EQ(shape_str(Shape(s.begin(), s.end())), shape_str(t.shape())) << name;
  }
  EXPECT_EQ(have, want);
}

TEST(PointTransformer, BadConfigurationAndInputsAreClearErrors) {
  Rng rng(7);
  PointTransformerConfig c = small_seg_config();
  c.planes = {8, 12, 16};  // 12 is not a multiple of share_planes 8
  EXPECT_THROW(PointTransformerSeg(c, rng), std::invalid_argument);
  c = small_seg_config();
  c.blocks = {1, 1};
  EXPECT_THROW(PointTransformerSeg(c, rng), std::invalid_argument);
  PointTransformerSeg net(small_seg_config(), rng);
  const Tensor p = Tensor::zeros({10, 3});
  try {
    net.forward(p, Tensor::zeros({10, 4}), Offsets{10});
    FAIL() << "wrong feature width must be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("features must be [10, 3]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(net.forward(p, Tensor::zeros({10, 3}), Offsets{9}), std::invalid_argument);
}

// Every point kernel reduces in a fixed order (reverse index, row blocks), so a block's forward and backward are
// bit-identical with 1 and 2 threads (SPEC §2: same seed and config give the same outputs on one machine).
TEST(PointTransformer, BlockIsBitIdenticalAcrossThreadCounts) {
  std::vector<std::vector<float>> results[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Rng rng(8);
    PointTransformerBlock block(16, 8, 8, rng);
    Tensor p = Tensor::empty({600, 3}), x = Tensor::empty({600, 16});
    uniform_(p, -1, 1, rng);
    uniform_(x, -1, 1, rng);
    x.set_requires_grad(true);
    const Tensor out = block.forward(p, x, Offsets{600});
    sum(mul(out, out)).backward();
    auto& r = results[threads - 1];
    r.push_back(out.to_vector<float>());
    r.push_back(x.grad().to_vector<float>());
    for (auto& [name, t] : block.named_parameters()) r.push_back(t.grad().to_vector<float>());
  }
  omp_set_num_threads(2);
  ASSERT_EQ(results[0].size(), results[1].size());
  for (size_t i = 0; i < results[0].size(); ++i) EXPECT_EQ(results[0][i], results[1][i]) << "tensor " << i;
}
