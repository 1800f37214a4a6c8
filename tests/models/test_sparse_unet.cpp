// The sparse U-Net (models/sparse_unet3d.h) against the dense UNet3d with the same weights on a fully active input,
// and the volume nets with backend: sparse (sites, off-site outputs, overfitting, checkpoint round trip).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "models/model_io.h"
#include "models/sparse_sites.h"
#include "models/sparse_unet3d.h"
#include "nn/loss.h"
#include "nn/optim.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tensor/storage_bytes.h"
#include "tests/common/op_check.h"
#include "tests/nn_point/module_dtype.h"

using namespace sfa;
using namespace sfa::models;

namespace {

sfa::Tensor rnd(const sfa::Shape& s, unsigned seed, sfa::DType dt = sfa::DType::F64) {
  return sfa::testing::uniform_tensor(s, seed, dt);
}

// Copies every parameter and buffer of the dense net into the sparse one (conv weights permuted to [k³, in, out]).
void copy_weights(const UNet3d& dense, const SparseUNet3d& sparse) {
  auto params = dense.named_parameters();
  for (auto& b : dense.named_buffers()) params.push_back(b);
  auto target = sparse.named_parameters();
  for (auto& b : sparse.named_buffers()) target.push_back(b);
  ASSERT_EQ(params.size(), target.size());
  for (size_t i = 0; i < params.size(); ++i) {
    ASSERT_EQ(params[i].first, target[i].first);
    Tensor src = params[i].second.detach();
    if (src.dim() == 5) src = nn::to_sparse_weight(src, params[i].first.find("up.") != std::string::npos);
    Tensor dst = target[i].second;
    ASSERT_EQ(src.shape(), dst.shape()) << params[i].first;
    const std::vector<double> v = src.to_vector<double>();
    std::copy(v.begin(), v.end(), dst.data<double>());
  }
}

TEST(SparseUNet3d, FullyActiveInputEqualsDenseUNet) {
  for (Norm norm : {Norm::Batch, Norm::None}) {
    UNet3dConfig c;
    c.in_channels = 2;
    c.out_channels = 3;
    c.backbone.widths = {3, 4, 5};
    c.backbone.norm = norm;
    nn::Rng r1(1), r2(2);
    UNet3d dense(c, r1);
    SparseUNet3d sparse(c, r2);
    sfa::testing::module_to_double(dense);
    sfa::testing::module_to_double(sparse);
    copy_weights(dense, sparse);
    const auto level = nn::SparseLevel::from_mask(Tensor::ones({2, 8, 8, 4}));
    const Tensor x0 = rnd({2, 2, 8, 8, 4}, 3), R = rnd({2, 3, 8, 8, 4}, 4);
    Tensor xd = x0.clone().detach().set_requires_grad(true), xs = x0.clone().detach().set_requires_grad(true);
    const Tensor yd = dense.forward(xd);
    const Tensor ys = nn::to_dense(sparse.forward(nn::to_sparse(xs, level)));
    EXPECT_LT(sfa::testing::max_rel_error(ys, yd), 1e-10) << norm_name(norm);
    sum(mul(yd, R)).backward();
    sum(mul(ys, R)).backward();
    EXPECT_LT(sfa::testing::max_rel_error(xs.grad(), xd.grad()), 1e-10);
    const auto pd = dense.named_parameters(), ps = sparse.named_parameters();
    for (size_t i = 0; i < pd.size(); ++i) {
      Tensor g = pd[i].second.grad();
      if (g.dim() == 5) g = nn::to_sparse_weight(g, pd[i].first.find("up.") != std::string::npos);
      EXPECT_LT(sfa::testing::max_rel_error(ps[i].second.grad(), g), 1e-10) << pd[i].first;
    }
    if (norm == Norm::Batch) {  // running statistics moved identically
      const auto bd = dense.named_buffers(), bs = sparse.named_buffers();
      for (size_t i = 0; i < bd.size(); ++i)
        EXPECT_LT(sfa::testing::max_rel_error(bs[i].second, bd[i].second), 1e-12) << bd[i].first;
    }
  }
}

TEST(SparseSites, OccupancyFreeSpaceAndMargin) {
  Tensor x = Tensor::zeros({1, 3, 1, 1, 7});
  float* p = x.data<float>();
  for (int k = 0; k < 7; ++k) p[2 * 7 + k] = 1.0f;  // channel 2 = P(free) = 1 everywhere ...
  p[1] = 1.0f;                                       // occupancy channel 0 at k = 1
  p[7 + 5] = 0.9f;                                   // occupancy channel 1 at k = 5
  p[2 * 7 + 3] = 0.2f;                               // ... but not free at k = 3
  auto keys = [&](SiteRule r) { return active_sites(x, r)->keys(); };
  EXPECT_EQ(keys({{0, 1}, -1, 0}), (std::vector<int64_t>{1, 5}));
  EXPECT_EQ(keys({{0, 1}, 2, 0}), (std::vector<int64_t>{1, 3, 5}));
  EXPECT_EQ(keys({{0}, -1, 1}), (std::vector<int64_t>{0, 1, 2}));
  EXPECT_EQ(keys({{1}, -1, 2}), (std::vector<int64_t>{3, 4, 5, 6}));
}

ModelConfig sparse_config(NetKind kind) {
  ModelConfig c;
  c.kind = kind;
  c.grid.resolution = 8;
  c.unet.widths = {8, 16};
  c.unet.backend = Backend::Sparse;
  return c;
}

Tensor random_volumes(unsigned seed, int64_t N, int64_t C, std::vector<int64_t> occupancy) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  std::bernoulli_distribution on(0.3);
  Tensor t = Tensor::empty({N, C, 8, 8, 8});
  float* p = t.data<float>();
  for (int64_t b = 0; b < N; ++b)
    for (int64_t c = 0; c < C; ++c)
      for (int64_t e = 0; e < 512; ++e) {
        const bool occ = std::find(occupancy.begin(), occupancy.end(), c) != occupancy.end();
        p[(b * C + c) * 512 + e] = occ ? (on(g) ? 1.0f : 0.0f) : u(g);
      }
  return t;
}

TEST(SparseVolumeNets, OffSiteOutputs) {
  nn::Rng rng(3);
  JointNet joint(sparse_config(NetKind::Joint), rng);
  const Tensor x = random_volumes(5, 2, 14, {0, 7});
  const Tensor y = joint.forward(x);
  ASSERT_EQ(y.shape(), (Shape{2, 5, 8, 8, 8}));
  const float* px = x.data<float>();
  const float* py = y.data<float>();
  int on = 0, off = 0;
  for (int64_t b = 0; b < 2; ++b)
    for (int64_t e = 0; e < 512; ++e) {
      const bool site = px[(b * 14) * 512 + e] > 0.5f || px[(b * 14 + 7) * 512 + e] > 0.5f;
      for (int64_t c = 0; c < 5; ++c) {
        const float v = py[(b * 5 + c) * 512 + e];
        if (site) on += v != 0.0f; else off += v != 0.0f;
      }
    }
  EXPECT_GT(on, 0);
  EXPECT_EQ(off, 0);
  AggregationNet agg(sparse_config(NetKind::Aggregation), rng);
  Tensor xa = random_volumes(6, 1, 21, {7, 14});
  for (int64_t e = 0; e < 512; ++e) xa.data<float>()[e] = 1.0f;  // H_{t-1} all free space
  const Tensor ya = agg.forward(xa);
  const float* pa = xa.data<float>();
  for (int64_t e = 0; e < 512; ++e)
    if (pa[7 * 512 + e] < 0.5f && pa[14 * 512 + e] < 0.5f) {
      ASSERT_EQ(ya.data<float>()[e], kInactiveFreeLogit);  // channel 0
      ASSERT_EQ(ya.data<float>()[3 * 512 + e], 0.0f);
    }
}

TEST(SparseVolumeNets, JointNetOverfitsOnItsSites) {
  nn::Rng rng(7);
  JointNet net(sparse_config(NetKind::Joint), rng);
  const Tensor x = random_volumes(8, 4, 14, {0, 7});
  // Target: the type logit of each V_t-occupied voxel = the sign of V_t's channel 1.
  Tensor target = Tensor::zeros({4, 1, 8, 8, 8}), mask = Tensor::zeros({4, 1, 8, 8, 8});
  for (int64_t b = 0; b < 4; ++b)
    for (int64_t e = 0; e < 512; ++e) {
      mask.data<float>()[b * 512 + e] = x.data<float>()[(b * 14 + 7) * 512 + e];
      target.data<float>()[b * 512 + e] = x.data<float>()[(b * 14 + 8) * 512 + e] > 0 ? 1.0f : 0.0f;
    }
  nn::Adam adam(net.named_parameters(), nn::AdamOptions{2e-2});
  double first = 0, last = 0;
  for (int step = 0; step < 150; ++step) {
    adam.zero_grad();
    Tensor loss = nn::bce_with_logits(narrow(net.forward(x), 1, 0, 1), target, nn::Reduction::Mean, Tensor(), mask);
    last = loss.item();
    if (step == 0) first = last;
    if (last <= 0.1 * first) break;
    loss.backward();
    adam.step();
  }
  EXPECT_LE(last, 0.1 * first) << "first " << first;
}

// A training step must give back every tensor it allocates (graph, kernel maps' tensors, activations): after the
// first step (which creates the gradients and Adam's moments) the live storage bytes return to the same value
// after every step, whatever the number of sites.
TEST(SparseVolumeNets, TrainingStepGivesBackItsTensors) {
  nn::Rng rng(11);
  AggregationNet net(sparse_config(NetKind::Aggregation), rng);
  net.train();
  nn::AdamW adam(net.named_parameters(), nn::AdamOptions{1e-3});
  nn::CrossEntropyOptions o;
  o.weight = Tensor::from_vector(std::vector<float>{0.05f, 1, 1, 1, 1, 1, 1}, {7});
  int64_t after_first = -1;
  for (unsigned step = 0; step < 4; ++step) {
    {
      const Tensor x = random_volumes(20 + step, 2, kAggregationInputChannels, {7, 14});
      std::vector<int64_t> labels(2 * 512);
      for (size_t e = 0; e < labels.size(); ++e) labels[e] = static_cast<int64_t>((e * 7 + step) % 7);
      const Tensor target = Tensor::from_vector(labels, {2, 8, 8, 8});
      adam.zero_grad();
      Tensor loss = nn::cross_entropy(net.forward(x), target, o);
      loss.backward();
      adam.step();
    }
    if (step == 0) after_first = storage_bytes().live;
    EXPECT_EQ(storage_bytes().live, after_first) << "step " << step;
  }
}

TEST(SparseVolumeNets, CheckpointRecordsTheBackend) {
  for (NetKind kind : {NetKind::Joint, NetKind::Aggregation}) {
    ModelConfig c = sparse_config(kind);
    c.unet.site_margin = 1;
    nn::Rng rng(9);
    std::shared_ptr<Net> net = build_model(c, rng);
    const Tensor x = kind == NetKind::Joint ? random_volumes(10, 2, 14, {0, 7}) : random_volumes(11, 2, 21, {0, 7, 14});
    auto run = [&](const Net& n) {
      return kind == NetKind::Joint ? static_cast<const JointNet&>(n).forward(x)
                                    : static_cast<const AggregationNet&>(n).forward(x);
    };
    run(*net);
    net->eval();
    const std::vector<float> before = run(*net).to_vector<float>();
    const std::string path = ::testing::TempDir() + "sparse_" + net_kind_name(kind) + ".h5";
    save_model(path, *net);
    const auto back = load_model(path);
    EXPECT_EQ(back->config().unet.backend, Backend::Sparse);
    EXPECT_EQ(back->config().unet.site_margin, 1);
    EXPECT_EQ(run(*back).to_vector<float>(), before);
    EXPECT_NE(net->config().to_yaml().find("backend: sparse"), std::string::npos);
  }
}

TEST(SparseVolumeNets, GroupNormIsRejected) {
  ModelConfig c = sparse_config(NetKind::Joint);
  c.unet.norm = Norm::Group;
  c.unet.groups = 4;
  EXPECT_THROW(c.validate("x.yaml"), std::runtime_error);
  EXPECT_THROW(parse_model_config("net: joint\nunet: {backend: sparce}\n", "x.yaml"), std::runtime_error);
}

}  // namespace
