// The generative decoder (models/sparse_unet3d.h, `decoder: generative`): creating nothing is the input_sites
// decoder, creating everything fills the children's blocks, teacher forcing creates the target's voxels; finite
// differences in double through created sites (w.r.t. the input; the weights' are nn_sparse's); 1-vs-2-thread bit identity; the config key and checkpoints.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>

#include "models/model_io.h"
#include "models/sparse_unet3d.h"
#include "models/volume_nets.h"
#include "nn/sparse_generative.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/helpers.h"
#include "tests/common/op_check.h"
#include "tests/nn_point/module_dtype.h"

using namespace sfa;
using namespace sfa::models;

namespace {

sfa::Tensor rnd(const sfa::Shape& s, unsigned seed, sfa::DType dt = sfa::DType::F64) {
  return sfa::testing::uniform_tensor(s, seed, dt);
}

std::shared_ptr<const nn::SparseLevel> random_level(const nn::SiteGrid& g, double p, unsigned seed) {
  std::mt19937 r(seed);
  std::bernoulli_distribution on(p);
  std::vector<int64_t> keys;
  for (int64_t k = 0; k < g.cells(); ++k)
    if (on(r)) keys.push_back(k);
  return std::make_shared<const nn::SparseLevel>(g, keys);
}

UNet3dConfig unet(std::vector<int64_t> widths, Decoder decoder, Norm norm = Norm::Batch) {
  UNet3dConfig c;
  c.in_channels = 3;
  c.out_channels = 4;
  c.backbone.widths = std::move(widths);
  c.backbone.norm = norm;
  c.backbone.backend = Backend::Sparse;
  c.backbone.decoder = decoder;
  return c;
}

// Occupancy heads that predict every child occupied (+) or none (−).
void set_occupancy(const SparseUNet3d& u, double bias) {
  for (const auto& o : u.occ)
    dispatch_float(o->weight.dtype(), "set_occupancy", [&](auto tag) {
      using T = decltype(tag);
      std::fill(o->weight.data<T>(), o->weight.data<T>() + o->weight.numel(), T(0));
      std::fill(o->bias.data<T>(), o->bias.data<T>() + o->bias.numel(), static_cast<T>(bias));
    });
}

TEST(GenerativeDecoder, CreatingNothingIsTheInputSitesDecoder) {
  nn::Rng r1(5), r2(5);  // occ.* is built after every other layer: the same seed gives the same other weights
  // float32: the engine's own kernels, whose sums do not depend on where a buffer lies (Eigen's float64 products
  // may, by their alignment peeling), so the two decoders must agree bit for bit.
  SparseUNet3d gen(unet({3, 4, 5}, Decoder::Generative), r1), plain(unet({3, 4, 5}, Decoder::InputSites), r2);
  ASSERT_EQ(gen.named_parameters().size(), plain.named_parameters().size() + 2 * 2);
  set_occupancy(gen, -100.0);
  const auto level = random_level({2, 8, 8, 4}, 0.3, 6);
  const Tensor x = rnd({level->rows(), 3}, 7, DType::F32);
  const nn::SparseTensor a = gen.forward({level, x}), b = plain.forward({level, x});
  EXPECT_EQ(a.level->keys(), level->keys());
  EXPECT_EQ(a.features.to_vector<float>(), b.features.to_vector<float>());
}

TEST(GenerativeDecoder, CreatingEverythingFillsTheChildBlocks) {
  nn::Rng rng(8);
  SparseUNet3d gen(unet({3, 4}, Decoder::Generative), rng);
  sfa::testing::module_to_double(gen);
  set_occupancy(gen, 100.0);
  const nn::SiteGrid g{1, 8, 8, 8};
  const auto level = random_level(g, 0.05, 9);
  const nn::SparseTensor y = gen.forward({level, rnd({level->rows(), 3}, 10)});
  std::set<int64_t> blocks;  // every voxel of the 2×2×2 block of an input site
  for (int64_t key : level->keys()) {
    const int64_t i = key / 64, j = key / 8 % 8, k = key % 8;
    for (int64_t o = 0; o < 8; ++o) blocks.insert(((i / 2 * 2 + o / 4) * 8 + j / 2 * 2 + o / 2 % 2) * 8 + k / 2 * 2 + o % 2);
  }
  EXPECT_EQ(y.level->keys(), std::vector<int64_t>(blocks.begin(), blocks.end()));
  EXPECT_EQ(y.features.size(0), static_cast<int64_t>(blocks.size()));
}

TEST(GenerativeDecoder, TeacherCreatesTheOccupiedVoxelsAndReportsTargets) {
  nn::Rng rng(11);
  SparseUNet3d gen(unet({3, 4, 5}, Decoder::Generative, Norm::None), rng);  // one coarse site: no batch statistics
  sfa::testing::module_to_double(gen);
  set_occupancy(gen, -100.0);
  const nn::SiteGrid g{1, 8, 8, 8};
  // Input (0, 0, 0) and (1, 1, 1): one site at levels 1 and 2. Occupied (2, 3, 3) lies in level 2's 4³ block,
  // (7, 0, 0) does not (its level-2 ancestor is no site).
  const std::vector<int64_t> input{0, 9 * 8 + 1};
  const std::vector<int64_t> occupied{2 * 64 + 3 * 8 + 3, 7 * 64};
  const auto level = std::make_shared<const nn::SparseLevel>(g, input);
  SparseDecoderAux aux;
  const nn::SparseTensor y = gen.forward({level, rnd({2, 3}, 12)}, &occupied, true, &aux);
  EXPECT_EQ(y.level->keys(), (std::vector<int64_t>{0, 9 * 8 + 1, 2 * 64 + 3 * 8 + 3}));
  ASSERT_EQ(aux.child_logits.size(), 2u);
  ASSERT_EQ(aux.child_targets.size(), 2u);
  ASSERT_EQ(aux.child_masks.size(), 2u);
  // Level 1's only site (0, 0, 0) is the encoder's: octant 0 of level 2's site is not creatable.
  EXPECT_EQ(aux.child_masks[0].to_vector<double>(), (std::vector<double>{0, 1, 1, 1, 1, 1, 1, 1}));
  // Level 2 (one 2³ site) → level 1: the child (1, 1, 1) holds (2, 3, 3), octant 7.
  EXPECT_EQ(aux.child_targets[0].shape(), (Shape{1, 8}));
  EXPECT_EQ(aux.child_targets[0].to_vector<double>(), (std::vector<double>{0, 0, 0, 0, 0, 0, 0, 1}));
  // Level 1 sites (0, 0, 0) and (1, 1, 1) → level 0: (2, 3, 3) is octant (0, 1, 1) = 3 of (1, 1, 1).
  EXPECT_EQ(aux.child_targets[1].to_vector<double>(),
            (std::vector<double>{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0}));
  // Without the teacher nothing is created, but the targets are still reported.
  SparseDecoderAux plain;
  EXPECT_EQ(gen.forward({level, rnd({2, 3}, 12)}, &occupied, false, &plain).level->keys(), input);
  EXPECT_EQ(plain.child_targets.size(), 2u);
}

TEST(GenerativeDecoderGrad, FiniteDifferencesThroughCreatedSites) {
  nn::Rng rng(13);
  SparseUNet3d gen(unet({2, 3}, Decoder::Generative, Norm::None), rng);
  sfa::testing::module_to_double(gen);
  const auto level = random_level({1, 4, 4, 4}, 0.2, 14);
  const Tensor x = rnd({level->rows(), 3}, 15);
  ASSERT_GT(gen.forward({level, x}).level->rows(), level->rows());  // some sites created
  sfa::testing::check_finite_differences(
      [&](const std::vector<Tensor>& in) { return gen.forward({level, in[0]}).features; }, {x});
}

TEST(GenerativeDecoder, ThreadCountBitIdentity) {
  nn::Rng rng(16);
  const SparseUNet3d gen(unet({8, 16, 16}, Decoder::Generative), rng);
  const auto level = random_level({2, 16, 16, 16}, 0.08, 17);
  const Tensor x0 = rnd({level->rows(), 3}, 18, DType::F32);
  const std::vector<int64_t> occupied = random_level({2, 16, 16, 16}, 0.1, 19)->keys();  // a copy
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    for (auto& [name, p] : gen.named_parameters()) p.zero_grad();
    Tensor x = x0.clone().detach().set_requires_grad(true);
    SparseDecoderAux aux;
    const nn::SparseTensor y = gen.forward({level, x}, &occupied, true, &aux);
    Tensor loss = sum(mul(y.features, y.features));
    for (const Tensor& z : aux.child_logits) loss = loss + sum(mul(z, z));
    loss.backward();
    std::vector<std::vector<float>> out{y.features.to_vector<float>(), x.grad().to_vector<float>()};
    for (auto& [name, p] : gen.named_parameters()) out.push_back(p.grad().to_vector<float>());
    return out;
  };
  const int keep = omp_get_max_threads();
  const auto one = run(1), two = run(2);
  omp_set_num_threads(keep);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], two[i]) << "tensor " << i;
}

ModelConfig aggregation_config(Decoder decoder) {
  ModelConfig c;
  c.kind = NetKind::Aggregation;
  c.grid.resolution = 8;
  c.unet.widths = {8, 16};
  c.unet.backend = Backend::Sparse;
  c.unet.decoder = decoder;
  return c;
}

TEST(GenerativeDecoder, AggregationNetTeacherOnlyInTraining) {
  nn::Rng rng(20);
  ModelConfig c = aggregation_config(Decoder::Generative);
  c.unet.norm = Norm::None;  // one coarse site: no batch statistics
  AggregationNet net(c, rng);
  set_occupancy(*net.sparse_unet, -100.0);  // float32 net: set through float
  Tensor x = Tensor::zeros({1, kAggregationInputChannels, 8, 8, 8});
  float* p = x.data<float>();
  for (int64_t e = 0; e < 512; ++e) p[e] = 1.0f;  // H_{t-1} free everywhere
  p[14 * 512 + 0] = 1.0f;                         // V_t occupied at (0, 0, 0)
  Tensor target = Tensor::zeros({1, 8, 8, 8}, DType::I64);
  target.data<int64_t>()[0] = 1;
  target.data<int64_t>()[64 + 8 + 1] = 2;  // (1, 1, 1): a voxel no input occupies
  std::shared_ptr<const nn::SparseLevel> sites;
  SparseDecoderAux aux;
  net.train();
  net.forward(x, target, &aux, &sites);
  EXPECT_EQ(sites->keys(), (std::vector<int64_t>{0, 73}));
  EXPECT_EQ(aux.child_targets.size(), 1u);
  net.eval();
  const Tensor y = net.forward(x, target, nullptr, &sites);
  EXPECT_EQ(sites->keys(), (std::vector<int64_t>{0}));
  EXPECT_EQ(y.data<float>()[73], kInactiveFreeLogit);  // off the sites: free space
}

TEST(GenerativeDecoder, ConfigKeyAndCheckpoint) {
  ModelConfig c = aggregation_config(Decoder::Generative);
  const std::string text = c.to_yaml();
  EXPECT_NE(text.find("decoder: generative"), std::string::npos);
  EXPECT_EQ(aggregation_config(Decoder::InputSites).to_yaml().find("decoder"), std::string::npos);
  EXPECT_TRUE(parse_model_config(text, "roundtrip") == c);
  const auto error = [](const std::string& net, const std::string& unet) {
    return sfa::testing::error_of([&] {
      parse_model_config("net: " + net + "\ngrid: {resolution: 8, min: [-1.5, -1.5, -1.5], extent: 3}\nunet: " + unet +
                             "\n",
                         "x.yaml");
    });
  };
  const std::string bad = error("aggregation", "{backend: sparse, decoder: generatve}");
  EXPECT_NE(bad.find("x.yaml: key 'unet.decoder'"), std::string::npos) << bad;
  EXPECT_NE(bad.find("expected one of input_sites, generative, got 'generatve'"), std::string::npos) << bad;
  const std::string dense = error("aggregation", "{decoder: generative}");
  EXPECT_NE(dense.find("x.yaml: key 'unet.decoder': generative needs backend sparse"), std::string::npos) << dense;
  const std::string joint = error("joint", "{backend: sparse, decoder: generative}");
  EXPECT_NE(joint.find("generative is for the aggregation net only"), std::string::npos) << joint;
  const std::string one = error("aggregation", "{widths: [8], backend: sparse, decoder: generative}");
  EXPECT_NE(one.find("generative needs at least 2 levels"), std::string::npos) << one;
  nn::Rng rng(21);
  std::shared_ptr<Net> net = build_model(c, rng);
  net->eval();
  Tensor x = rnd({1, kAggregationInputChannels, 8, 8, 8}, 22, DType::F32);
  const std::vector<float> before = static_cast<const AggregationNet&>(*net).forward(x).to_vector<float>();
  const std::string path = ::testing::TempDir() + "generative_aggregation.h5";
  save_model(path, *net);
  const auto back = load_model(path);
  EXPECT_EQ(back->config().unet.decoder, Decoder::Generative);
  EXPECT_EQ(static_cast<const AggregationNet&>(*back).forward(x).to_vector<float>(), before);
}

}  // namespace
