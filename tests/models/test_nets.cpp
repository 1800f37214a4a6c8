// The four SfA nets on a shrunk test config (v = 16, 256 points per cloud): output shapes, gradient flow to every
// parameter, overfitting 4 samples, and the checkpoint round trip.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "models/model_io.h"
#include "models/point_input.h"
#include "models/voxel_volume.h"
#include "nn/checkpoint.h"
#include "nn/loss.h"
#include "nn/optim.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/helpers.h"

using namespace sfa;
using namespace sfa::models;
namespace fs = std::filesystem;

namespace {

constexpr int64_t kV = 8;  // voxel grid of the volume nets' tests (two U-Net levels: 8^3 -> 4^3)
constexpr int64_t kPoints = 256;

ModelConfig test_config(NetKind kind) {
  ModelConfig c;
  c.kind = kind;
  c.grid.resolution = kV;
  c.point.planes = {16, 32};
  c.point.blocks = {1, 1};
  c.point.strides = {1, 4};
  c.point.nsample = {8, 8};
  c.point.share_planes = 8;
  c.unet.widths = {8, 16};
  c.unet.norm = Norm::Batch;
  return c;
}

// A synthetic scene: points uniform in [-1, 1]^3 with unit normals and colours; the history labels the half x >= 0
// as discovered part 2 and the rest as the base (1).
struct Cloud {
  Tensor points;   // [n, 9]
  Tensor history;  // [n, 7] one-hot, sampled from the label volume
};

Tensor label_volume() {
  Tensor labels = Tensor::zeros({kV, kV, kV}, DType::I64);
  int64_t* l = labels.data<int64_t>();
  for (int64_t i = 0; i < kV; ++i)
    for (int64_t jk = 0; jk < kV * kV; ++jk) l[i * kV * kV + jk] = i >= kV / 2 ? 2 : 1;
  return labels;
}

Cloud make_cloud(uint64_t seed, int64_t n = kPoints) {
  nn::Rng rng(seed);
  std::vector<float> p(n * 9);
  for (int64_t r = 0; r < n; ++r) {
    float* q = &p[r * 9];
    for (int a = 0; a < 3; ++a) q[a] = static_cast<float>(rng.uniform(-1, 1));
    double nx = rng.normal(), ny = rng.normal(), nz = rng.normal(), len = std::sqrt(nx * nx + ny * ny + nz * nz);
    q[3] = static_cast<float>(nx / len), q[4] = static_cast<float>(ny / len), q[5] = static_cast<float>(nz / len);
    for (int a = 6; a < 9; ++a) q[a] = static_cast<float>(rng.uniform());
  }
  Cloud c;
  c.points = Tensor::from_vector<float>(p, {n, 9});
  c.history = sample_history(label_volume(), c.points, test_config(NetKind::Hold).grid);
  return c;
}

// Hold target: points of the base half (x < 0). Push target: the half x >= 0 turns about the z axis.
Tensor hold_target(const Cloud& c) {
  const int64_t n = c.points.size(0);
  std::vector<float> t(n);
  for (int64_t r = 0; r < n; ++r) t[r] = c.points.at({r, 0}) < 0 ? 1.0f : 0.0f;
  return Tensor::from_vector<float>(t, {n});
}

Tensor push_target(const Cloud& c) {
  const int64_t n = c.points.size(0);
  std::vector<float> t(n * 3, 0.0f);
  for (int64_t r = 0; r < n; ++r)
    if (c.points.at({r, 0}) >= 0) {
      t[3 * r] = -0.5f * static_cast<float>(c.points.at({r, 1}));
      t[3 * r + 1] = 0.5f * static_cast<float>(c.points.at({r, 0}));
    }
  return Tensor::from_vector<float>(t, {n, 3});
}

std::array<float, 3> hold_point(const Cloud& c) {
  for (int64_t r = 0;; ++r)
    if (c.points.at({r, 0}) < 0)
      return {static_cast<float>(c.points.at({r, 0})), static_cast<float>(c.points.at({r, 1})),
              static_cast<float>(c.points.at({r, 2}))};
}

PointBatch hold_batch(const std::vector<Cloud>& clouds) {
  std::vector<PointInput> in;
  for (const Cloud& c : clouds) in.push_back(make_hold_input(c.points, c.history));
  return batch_points(in);
}

PointBatch push_batch(const std::vector<Cloud>& clouds) {
  std::vector<PointInput> in;
  for (const Cloud& c : clouds) in.push_back(make_push_input(c.points, c.history, hold_point(c)));
  return batch_points(in);
}

Tensor concat_targets(const std::vector<Cloud>& clouds, Tensor (*target)(const Cloud&)) {
  std::vector<Tensor> t;
  for (const Cloud& c : clouds) t.push_back(target(c));
  return concat(t, 0);
}

// Random volumes [N, C, v, v, v]: occupancy 0/1 in channel 0, the rest uniform in [-1, 1].
Tensor random_voxels(uint64_t seed, int64_t N, int64_t C) {
  nn::Rng rng(seed);
  const int64_t vol = kV * kV * kV;
  std::vector<float> x(N * C * vol);
  for (int64_t b = 0; b < N; ++b)
    for (int64_t c = 0; c < C; ++c)
      for (int64_t e = 0; e < vol; ++e)
        x[(b * C + c) * vol + e] = c == 0 ? (rng.uniform() < 0.3 ? 1.0f : 0.0f) : static_cast<float>(rng.uniform(-1, 1));
  return Tensor::from_vector<float>(x, {N, C, kV, kV, kV});
}

// Aggregation sample: H_{t-1} one-hot of random labels; the target keeps the old label where V_t is occupied and
// is free space elsewhere (a local rule a U-Net can fit).
struct AggregationData {
  Tensor input;   // [N, 21, v, v, v]
  Tensor target;  // int64 [N, v, v, v]
};

AggregationData aggregation_data(uint64_t seed, int64_t N) {
  nn::Rng rng(seed);
  const int64_t vol = kV * kV * kV;
  Tensor labels = Tensor::empty({N, kV, kV, kV}, DType::I64), target = Tensor::empty({N, kV, kV, kV}, DType::I64);
  for (int64_t e = 0; e < N * vol; ++e) labels.data<int64_t>()[e] = rng.randint(kHistoryChannels);
  const Tensor v_prev = random_voxels(seed + 1, N, 7), v_now = random_voxels(seed + 2, N, 7);
  for (int64_t b = 0; b < N; ++b)
    for (int64_t e = 0; e < vol; ++e) {
      const bool occupied = v_now.data<float>()[b * 7 * vol + e] > 0.5f;
      target.data<int64_t>()[b * vol + e] = occupied ? labels.data<int64_t>()[b * vol + e] : 0;
    }
  return {make_aggregation_input(one_hot_labels(labels), v_prev, v_now), target};
}

// Joint loss on the voxels of the "moved part" (occupied in V_t): type = sign of V_t's normal x, axis = V_t's
// normal, pivot distance = V_t's red channel. BCE + cosine + MSE as in the paper.
Tensor joint_loss(const Tensor& out, const Tensor& input) {
  const int64_t N = out.size(0), vol = kV * kV * kV;
  std::vector<int64_t> rows;
  std::vector<float> type, axis, pivot;
  const float* x = input.data<float>();
  for (int64_t b = 0; b < N; ++b)
    for (int64_t e = 0; e < vol; ++e) {
      auto at = [&](int c) { return x[(b * 14 + 7 + c) * vol + e]; };  // V_t channel c
      if (at(0) < 0.5f) continue;
      rows.push_back(b * vol + e);
      type.push_back(at(1) > 0 ? 1.0f : 0.0f);
      for (int c = 1; c <= 3; ++c) axis.push_back(at(c));
      pivot.push_back(at(4));
    }
  const int64_t m = static_cast<int64_t>(rows.size());
  const Tensor flat = reshape(permute(out, {0, 2, 3, 4, 1}), {N * vol, kJointOutputChannels});
  const Tensor sel = index_select(flat, 0, Tensor::from_vector<int64_t>(rows, {m}));
  const Tensor t = reshape(narrow(sel, 1, 0, 1), {m}), a = narrow(sel, 1, 1, 3), d = reshape(narrow(sel, 1, 4, 1), {m});
  return nn::bce_with_logits(t, Tensor::from_vector<float>(type, {m})) +
         nn::cosine_loss(a, Tensor::from_vector<float>(axis, {m, 3}), 1) +
         nn::mse_loss(d, Tensor::from_vector<float>(pivot, {m}));
}

// Fixed random weights so every output element takes part in the gradient check's scalar.
Tensor weighted_sum(const Tensor& y, uint64_t seed) {
  nn::Rng rng(seed);
  std::vector<float> w(y.numel());
  for (float& x : w) x = static_cast<float>(rng.uniform(-1, 1));
  return sum(y * Tensor::from_vector<float>(w, y.shape()));
}

// Every parameter has a defined, finite, non-zero gradient; returns the names of those that do not.
std::vector<std::string> parameters_without_gradient(const nn::Module& m) {
  std::vector<std::string> bad;
  for (const auto& [name, p] : m.named_parameters()) {
    const Tensor g = p.grad();
    double norm = 0;
    bool finite = g.defined();
    if (g.defined())
      for (float x : g.to_vector<float>()) {
        finite = finite && std::isfinite(x);
        norm += double(x) * x;
      }
    if (!finite || !(norm > 0)) bad.push_back(name);
  }
  return bad;
}

// Adam until the loss is at most 10 % of the first one; returns {first loss, best loss, steps taken}.
struct FitResult {
  double first = 0, last = 0;
  int steps = 0;
};
FitResult overfit(nn::Module& net, const std::function<Tensor()>& loss_fn, double lr, int max_steps) {
  nn::Adam adam(net.named_parameters(), nn::AdamOptions{lr});
  FitResult r;
  for (r.steps = 0; r.steps < max_steps; ++r.steps) {
    adam.zero_grad();
    Tensor loss = loss_fn();
    const double value = loss.item();
    if (r.steps == 0) r.first = value;
    r.last = value;
    if (value <= 0.1 * r.first) break;
    loss.backward();
    adam.step();
  }
  return r;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sfa_models_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

using sfa::testing::error_of;

}  // namespace

TEST(Nets, OutputShapes) {
  nn::Rng rng(1);
  const std::vector<Cloud> clouds{make_cloud(1), make_cloud(2, 200)};
  HoldNet hold(test_config(NetKind::Hold), rng);
  EXPECT_EQ(hold.forward(hold_batch(clouds)).shape(), (Shape{456}));
  EXPECT_EQ(hold.forward(make_hold_input(clouds[1].points, clouds[1].history)).shape(), (Shape{200}));
  PushNet push(test_config(NetKind::Push), rng);
  EXPECT_EQ(push.forward(push_batch(clouds)).shape(), (Shape{456, 3}));
  ModelConfig scored = test_config(NetKind::Push);
  scored.push_head = PushHead::ScoreFlow;
  PushNet push4(scored, rng);
  const Tensor out4 = push4.forward(push_batch(clouds));
  ASSERT_EQ(out4.shape(), (Shape{456, 4}));
  const PushOutput parts = split_push_output(out4, PushHead::ScoreFlow);
  EXPECT_EQ(parts.logit.shape(), (Shape{456, 1}));
  EXPECT_FLOAT_EQ(parts.flow.at({7, 2}), out4.at({7, 3}));
  EXPECT_THROW(split_push_output(out4, PushHead::Flow), std::invalid_argument);

  AggregationNet agg(test_config(NetKind::Aggregation), rng);
  EXPECT_EQ(agg.forward(random_voxels(3, 2, 21)).shape(), (Shape{2, 7, kV, kV, kV}));
  JointNet joint(test_config(NetKind::Joint), rng);
  const Tensor out = joint.forward(random_voxels(4, 2, 14));
  ASSERT_EQ(out.shape(), (Shape{2, 5, kV, kV, kV}));
  const JointPrediction jp = split_joint_output(out);
  EXPECT_EQ(jp.type_logit.shape(), (Shape{2, 1, kV, kV, kV}));
  EXPECT_EQ(jp.pivot_distance.shape(), (Shape{2, 1, kV, kV, kV}));
  ASSERT_EQ(jp.axis.shape(), (Shape{2, 3, kV, kV, kV}));
  const Tensor len = sum(jp.axis * jp.axis, {1});
  for (float l : len.to_vector<float>()) ASSERT_NEAR(l, 1.0f, 1e-5f);
  EXPECT_FLOAT_EQ(jp.type_logit.at({1, 0, 3, 4, 5}), out.at({1, 0, 3, 4, 5}));
  EXPECT_FLOAT_EQ(jp.pivot_distance.at({1, 0, 3, 4, 5}), out.at({1, 4, 3, 4, 5}));

  // Wrong channels or a grid other than the config's v are errors naming the net.
  EXPECT_EQ(error_of([&] { agg.forward(random_voxels(3, 1, 14)); }),
            "AggregationNet: expected input [N, 21, 8, 8, 8] (the config's grid), got [1, 14, 8, 8, 8]");
  EXPECT_EQ(error_of([&] { hold.forward(push_batch(clouds)); }),
            "HoldNet: expected 16 input channels (xyz + 13 features), got 17");
  EXPECT_EQ(error_of([&] { HoldNet bad(test_config(NetKind::Joint), rng); }),
            "cannot build a hold net from a joint config");
}

TEST(Nets, PushScoresAreTheFlowNormOrItTimesTheMovability) {
  // Row 0: logit 0 (sigmoid 1/2), flow (3, 4, 0); row 1: logit ln 3 (sigmoid 3/4), flow (0, 0, 2).
  const Tensor four = Tensor::from_vector<float>({0, 3, 4, 0, static_cast<float>(std::log(3.0)), 0, 0, 2}, {2, 4});
  const std::vector<double> s = push_scores(four, PushHead::ScoreFlow);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0], 2.5, 1e-6);
  EXPECT_NEAR(s[1], 1.5, 1e-6);
  const std::vector<double> m = push_scores(Tensor::from_vector<float>({3, 4, 0, 0, 0, 2}, {2, 3}), PushHead::Flow);
  EXPECT_NEAR(m[0], 5.0, 1e-6);
  EXPECT_NEAR(m[1], 2.0, 1e-6);
  EXPECT_THROW(push_scores(four, PushHead::Flow), std::invalid_argument);
}

TEST(Nets, UnitVectorsOfZeroStayFinite) {
  Tensor v = Tensor::from_vector<float>({3, 0, 0, 4, 0, 0}, {2, 3});  // columns: (3, 4), (0, 0), (0, 0)
  v.set_requires_grad();
  const Tensor u = unit_vectors(v, 0);
  EXPECT_EQ(u.to_vector<float>(), (std::vector<float>{0.6f, 0, 0, 0.8f, 0, 0}));
  sum(u).backward();
  for (float g : v.grad().to_vector<float>()) EXPECT_TRUE(std::isfinite(g));
  // d/dv of (v0 + v1)/|v| at (3, 4): (|v|^2 - v0 (v0 + v1)) / |v|^3 = (25 - 21) / 125, (25 - 28) / 125
  EXPECT_NEAR(v.grad().at({0, 0}), 4.0 / 125, 1e-7);
  EXPECT_NEAR(v.grad().at({1, 0}), -3.0 / 125, 1e-7);
}

TEST(Nets, GradientReachesEveryParameter) {
  // Checked in eval mode with running statistics warmed up to the data: in training mode a BatchNorm cancels a
  // per-channel constant exactly, so nearly every Linear bias of a Point Transformer (q, k, v, position, weight
  // encoding, transitions) has an analytically zero gradient there; with the BatchNorms' defaults (mean 0, var 1)
  // the narrow attention-weight MLP (planes / share_planes = 2 channels) starts with dead ReLUs instead.
  nn::Rng rng(2);
  const std::vector<Cloud> clouds{make_cloud(5), make_cloud(6)};
  const PointBatch hold_in = hold_batch(clouds), push_in = push_batch(clouds);
  const Tensor agg_in = random_voxels(7, 2, 21), joint_in = random_voxels(8, 2, 14);
  HoldNet hold(test_config(NetKind::Hold), rng);
  PushNet push(test_config(NetKind::Push), rng);
  AggregationNet agg(test_config(NetKind::Aggregation), rng);
  JointNet joint(test_config(NetKind::Joint), rng);
  const std::vector<std::pair<Net*, std::function<Tensor()>>> nets{
      {&hold, [&] { return hold.forward(hold_in); }},
      {&push, [&] { return push.forward(push_in); }},
      {&agg, [&] { return agg.forward(agg_in); }},
      {&joint, [&] { return joint.forward(joint_in); }}};
  for (const auto& [net, forward] : nets) {
    {
      NoGrad no_graph;
      for (int i = 0; i < 10; ++i) forward();  // running statistics -> 0.9^10 = 35 % of their defaults
    }
    net->eval();
    weighted_sum(forward(), static_cast<uint64_t>(net->kind())).backward();
    std::vector<std::string> missing;
    for (const std::string& name : parameters_without_gradient(*net))
      // The last Linear of the attention weights adds the same value to the logits of every neighbour: the
      // softmax over the neighbours ignores it, so its bias alone has no gradient (checked to be ~0 below).
      if (!ends_with(name, "linear_w.5.bias")) missing.push_back(name);
    EXPECT_EQ(missing, std::vector<std::string>{}) << net_kind_name(net->kind());
  }
  double total = 0, softmax_shift = 0;
  for (const auto& [name, p] : hold.named_parameters())
    for (float g : p.grad().to_vector<float>()) {
      total += double(g) * g;
      if (name.find("linear_w.5.bias") != std::string::npos) softmax_shift += double(g) * g;
    }
  EXPECT_LT(std::sqrt(softmax_shift), 1e-4 * std::sqrt(total));
  EXPECT_GT(push.parameters().size(), 50u);
}

TEST(Nets, HoldNetOverfitsFourClouds) {
  nn::Rng rng(3);
  const std::vector<Cloud> clouds{make_cloud(11), make_cloud(12), make_cloud(13), make_cloud(14)};
  const PointBatch batch = hold_batch(clouds);
  const Tensor target = concat_targets(clouds, hold_target);
  HoldNet net(test_config(NetKind::Hold), rng);
  const FitResult r = overfit(net, [&] { return nn::bce_with_logits(net.forward(batch), target); }, 1e-2, 150);
  EXPECT_LE(r.last, 0.1 * r.first) << "first " << r.first << " last " << r.last << " after " << r.steps;
}

TEST(Nets, PushNetOverfitsFourClouds) {
  nn::Rng rng(4);
  const std::vector<Cloud> clouds{make_cloud(21), make_cloud(22), make_cloud(23), make_cloud(24)};
  const PointBatch batch = push_batch(clouds);
  const Tensor target = concat_targets(clouds, push_target);
  PushNet net(test_config(NetKind::Push), rng);
  const FitResult r = overfit(net, [&] { return nn::mse_loss(net.forward(batch), target); }, 1e-2, 200);
  EXPECT_LE(r.last, 0.1 * r.first) << "first " << r.first << " last " << r.last << " after " << r.steps;
}

TEST(Nets, AggregationNetOverfitsFourVolumes) {
  nn::Rng rng(5);
  const AggregationData data = aggregation_data(31, 4);
  AggregationNet net(test_config(NetKind::Aggregation), rng);
  const FitResult r =
      overfit(net, [&] { return nn::cross_entropy(net.forward(data.input), data.target); }, 2e-2, 150);
  EXPECT_LE(r.last, 0.1 * r.first) << "first " << r.first << " last " << r.last << " after " << r.steps;
}

TEST(Nets, JointNetOverfitsFourVolumes) {
  nn::Rng rng(6);
  const Tensor input = random_voxels(41, 4, 14);
  JointNet net(test_config(NetKind::Joint), rng);
  const FitResult r = overfit(net, [&] { return joint_loss(net.forward(input), input); }, 2e-2, 150);
  EXPECT_LE(r.last, 0.1 * r.first) << "first " << r.first << " last " << r.last << " after " << r.steps;
}

TEST(Nets, CheckpointRebuildsAnIdenticalModel) {
  const std::vector<Cloud> clouds{make_cloud(51), make_cloud(52, 300)};
  const Tensor volumes21 = random_voxels(53, 2, 21), volumes14 = random_voxels(54, 2, 14);
  auto run = [&](const Net& net) -> Tensor {
    switch (net.kind()) {
      case NetKind::Hold: return static_cast<const HoldNet&>(net).forward(hold_batch(clouds));
      case NetKind::Push: return static_cast<const PushNet&>(net).forward(push_batch(clouds));
      case NetKind::Aggregation: return static_cast<const AggregationNet&>(net).forward(volumes21);
      case NetKind::Joint: return static_cast<const JointNet&>(net).forward(volumes14);
    }
    return Tensor();
  };
  ModelConfig group_norm = test_config(NetKind::Joint);
  group_norm.unet.norm = Norm::Group;
  group_norm.unet.groups = 4;
  for (const ModelConfig& config : {test_config(NetKind::Hold), test_config(NetKind::Push),
                                    test_config(NetKind::Aggregation), group_norm}) {
    nn::Rng rng(7);
    std::shared_ptr<Net> net = build_model(config, rng);
    run(*net);  // one training-mode forward moves the BatchNorm running statistics off their defaults
    net->eval();
    const std::vector<float> before = run(*net).to_vector<float>();
    const std::string path = temp_path(std::string(net_kind_name(config.kind)) + ".h5");
    save_model(path, *net, nullptr, 17);
    EXPECT_EQ(nn::read_checkpoint_meta(path).train_step, 17);
    const std::shared_ptr<Net> back = load_model(path);
    EXPECT_TRUE(back->config() == config);
    EXPECT_FALSE(back->is_training());
    EXPECT_EQ(run(*back).to_vector<float>(), before) << net_kind_name(config.kind);
  }
  EXPECT_NE(load_model_as<PushNet>(temp_path("push.h5")), nullptr);
  const std::string agg_path = temp_path("aggregation.h5");
  EXPECT_EQ(error_of([&] { load_model_as<HoldNet>(agg_path); }),
            agg_path + ": holds a aggregation net, not the one asked for");
}

TEST(Nets, BadCheckpointsAreClearErrors) {
  nn::Rng rng(8);
  const ModelConfig config = test_config(NetKind::Aggregation);
  AggregationNet net(config, rng);
  const std::string path = temp_path("bad.h5");

  nn::CheckpointMeta meta;
  meta.config = config.to_yaml() + "dropout: 0.5\n";
  nn::save_checkpoint(path, net, meta);
  const int lines = static_cast<int>(std::count(meta.config.begin(), meta.config.end(), '\n'));
  EXPECT_EQ(error_of([&] { load_model(path); }),
            path + ": config attribute: key 'dropout' (line " + std::to_string(lines) + "): unknown key");

  meta.config = "";
  nn::save_checkpoint(path, net, meta);
  EXPECT_EQ(error_of([&] { load_model(path); }), path + ": checkpoint has no model config attribute");

  // Weights of widths [8, 16] under a config that says [8, 32]: the shape mismatch names the file and a tensor.
  ModelConfig wider = config;
  wider.unet.widths = {8, 32};
  meta.config = wider.to_yaml();
  nn::save_checkpoint(path, net, meta);
  const std::string msg = error_of([&] { load_model(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("unet.enc.1.conv1.weight"), std::string::npos) << msg;

  EXPECT_NE(error_of([&] { load_model("/nonexistent/model.h5"); }).find("/nonexistent/model.h5"), std::string::npos);
}

TEST(Nets, PresetNetsBuildWithTheExpectedSizes) {
  const std::string dir = std::string(SFA_TEST_DATA) + "/../../configs/models/";
  for (const char* preset : {"cpu-small", "paper"}) {
    const ModelPreset p = load_model_preset(dir + preset + ".yaml");
    nn::Rng rng(0);
    const auto hold = build_model(p.hold, rng), push = build_model(p.push, rng);
    const auto agg = build_model(p.aggregation, rng), joint = build_model(p.joint, rng);
    // Push differs from hold by one input column of the first Linear (planes[0] weights) and 2 more head outputs
    // (2 * planes[0] weights + 2 biases), 3 more with head score_flow (the movability logit).
    const int64_t extra_outputs = push_output_channels(p.push.push_head) - 1;
    EXPECT_EQ(push->parameter_count() - hold->parameter_count(),
              (1 + extra_outputs) * p.hold.point.planes[0] + extra_outputs)
        << preset;
    // Joint differs from aggregation by 7 fewer input channels of the first conv and 2 fewer head outputs.
    const int64_t w0 = p.aggregation.unet.widths[0];
    EXPECT_EQ(agg->parameter_count() - joint->parameter_count(), 7 * w0 * 27 + 2 * (w0 + 1)) << preset;
  }
  // cpu-small U-Net [16, 32, 64], 21 -> 7, by hand: enc 16048 + 41600 + 166144, up 4112 + 16416,
  // dec 20800 + 83072, head 119.
  const ModelPreset small = load_model_preset(dir + "cpu-small.yaml");
  nn::Rng rng(0);
  EXPECT_EQ(build_model(small.aggregation, rng)->parameter_count(), 348311);
  EXPECT_EQ(build_model(small.joint, rng)->parameter_count(), 345253);
}
