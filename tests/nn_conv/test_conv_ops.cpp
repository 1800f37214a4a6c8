// Conv3d, ConvTranspose3d and MaxPool3d ops against PyTorch golden fixtures (tests/fixtures/make_conv_fixtures.py)
// and central finite differences in double, through the shared harness (tests/common/op_check.h).
// Tolerance: |sfa - torch| <= 1e-5 * (1 + |torch|) in float32; 1e-6 (same form) analytic vs numeric in double.
#include <gtest/gtest.h>

#include <omp.h>

#include <random>

#include "nn/conv.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tests/common/op_check.h"

namespace {

using sfa::Tensor;
using sfa::testing::check_op;
using sfa::testing::Fixtures;
using sfa::testing::test_data;

const Fixtures& conv_fixtures() {
  static const Fixtures fx(test_data("nn_conv_layers.txt"));
  return fx;
}
const Fixtures& transpose_pool_fixtures() {
  static const Fixtures fx(test_data("nn_conv_transpose_pool.txt"));
  return fx;
}

sfa::testing::OpFn conv(int64_t stride, int64_t padding) {
  return [=](const std::vector<Tensor>& in) {
    return sfa::nn::conv3d(in[0], in[1], in.size() > 2 ? in[2] : Tensor(), stride, padding, "Conv3d");
  };
}
sfa::testing::OpFn conv_t(int64_t stride, int64_t padding, int64_t output_padding) {
  return [=](const std::vector<Tensor>& in) {
    return sfa::nn::conv_transpose3d(in[0], in[1], in[2], stride, padding, output_padding, "ConvTranspose3d");
  };
}

TEST(Conv3d, Kernel3Stride1Pad1MatchesTorch) { check_op(conv_fixtures(), "conv_k3s1p1", conv(1, 1)); }
TEST(Conv3d, Kernel3Stride2Pad1MatchesTorch) { check_op(conv_fixtures(), "conv_k3s2p1", conv(2, 1)); }
TEST(Conv3d, Kernel3Stride2Pad0MatchesTorch) { check_op(conv_fixtures(), "conv_k3s2p0", conv(2, 0)); }
TEST(Conv3d, Kernel1MatchesTorch) { check_op(conv_fixtures(), "conv_k1", conv(1, 0)); }
TEST(Conv3d, NoBiasMatchesTorch) { check_op(conv_fixtures(), "conv_k3s1p0_nobias", conv(1, 0)); }

TEST(ConvTranspose3d, Kernel2Stride2MatchesTorch) {
  check_op(transpose_pool_fixtures(), "convT_k2s2", conv_t(2, 0, 0));
}
TEST(ConvTranspose3d, Kernel3Stride2OutputPaddingMatchesTorch) {
  check_op(transpose_pool_fixtures(), "convT_k3s2p1op1", conv_t(2, 1, 1));
}
TEST(ConvTranspose3d, Kernel3Stride1MatchesTorch) {
  check_op(transpose_pool_fixtures(), "convT_k3s1p1", conv_t(1, 1, 0));
}

TEST(MaxPool3d, Kernel2FloorModeMatchesTorch) {
  check_op(transpose_pool_fixtures(), "maxpool_k2",
           [](const std::vector<Tensor>& in) { return sfa::nn::max_pool3d(in[0], 2, 2, "MaxPool3d"); });
}
TEST(MaxPool3d, OverlappingWindowsMatchTorch) {
  check_op(transpose_pool_fixtures(), "maxpool_k3s2",
           [](const std::vector<Tensor>& in) { return sfa::nn::max_pool3d(in[0], 3, 2, "MaxPool3d"); });
}

// Finite differences only (double), for geometries without a PyTorch case: padding > k - 1 takes the gather
// path for the input gradient; batch 2 with stride 2; a transposed conv with padding; non-overlapping windows
// (the patch path) with sizes not divisible by the stride.
Tensor random_double(sfa::Shape s, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  std::vector<double> v(sfa::numel_of(s));
  for (auto& e : v) e = nd(rng);
  return Tensor::from_vector(v, s);
}

TEST(Conv3d, FiniteDifferencesOnOtherGeometries) {
  using sfa::testing::check_finite_differences;
  check_finite_differences(conv(1, 1), {random_double({1, 2, 3, 2, 3}, 1), random_double({3, 2, 1, 1, 1}, 2),
                                        random_double({3}, 3)}, {}, {}, Tensor(), "k1 p1");
  check_finite_differences(conv(1, 2), {random_double({1, 1, 3, 3, 2}, 4), random_double({2, 1, 3, 3, 3}, 5),
                                        random_double({2}, 6)}, {}, {}, Tensor(), "k3 p2");
  check_finite_differences(conv(2, 1), {random_double({2, 2, 4, 3, 5}, 7), random_double({2, 2, 3, 3, 3}, 8),
                                        random_double({2}, 9)}, {}, {}, Tensor(), "k3 s2 p1 batch 2");
  check_finite_differences(conv_t(2, 1, 0), {random_double({2, 2, 2, 3, 2}, 10), random_double({2, 3, 3, 3, 3}, 11),
                                             random_double({3}, 12)}, {}, {}, Tensor(), "transposed k3 s2 p1");
  // Non-overlapping windows (k == s, p 0): the patch path for the input gradient, with odd sizes leaving voxels
  // that no window reads (their gradient must be 0), and batch 2.
  check_finite_differences(conv(2, 0), {random_double({2, 2, 5, 4, 3}, 13), random_double({3, 2, 2, 2, 2}, 14),
                                        random_double({3}, 15)}, {}, {}, Tensor(), "k2 s2 p0 odd sizes");
  check_finite_differences(conv_t(2, 0, 1), {random_double({1, 2, 2, 3, 2}, 16), random_double({2, 3, 2, 2, 2}, 17),
                                             random_double({3}, 18)}, {}, {}, Tensor(), "transposed k2 s2 op1");
}

TEST(MaxPool3d, HandComputedWindow) {
  // One 2x2x2 window holding 0..7 with the maximum 7 at the last voxel: output 7, gradient only there.
  std::vector<float> v{3, 1, 4, 0, 5, 2, 6, 7};
  Tensor x = Tensor::from_vector(v, {1, 1, 2, 2, 2}).set_requires_grad(true);
  Tensor y = sfa::nn::max_pool3d(x, 2, 2);
  ASSERT_EQ(y.numel(), 1);
  EXPECT_EQ(y.item(), 7.0);
  y.backward(Tensor::full({1, 1, 1, 1, 1}, 2.5));
  const auto g = x.grad().to_vector<float>();
  for (int i = 0; i < 8; ++i) EXPECT_EQ(g[i], i == 7 ? 2.5f : 0.f) << i;
}

TEST(Conv3d, IdentityKernelCopiesInput) {
  // A 3x3x3 kernel that is 1 at its centre, padding 1: output == input exactly; grad input == grad output.
  std::vector<float> xv(2 * 3 * 4 * 5);
  for (size_t i = 0; i < xv.size(); ++i) xv[i] = static_cast<float>(i) * 0.25f - 7;
  Tensor x = Tensor::from_vector(xv, {1, 1, 2 * 3, 4, 5}).set_requires_grad(true);
  std::vector<float> wv(27, 0.f);
  wv[13] = 1.f;
  Tensor w = Tensor::from_vector(wv, {1, 1, 3, 3, 3});
  Tensor y = sfa::nn::conv3d(x, w, Tensor(), 1, 1);
  EXPECT_EQ(y.to_vector<float>(), xv);
}

TEST(Conv3d, ResultsIdenticalForAnyThreadCount) {
  // 20^3 with 8 channels spans many tiles and grad-weight chunks: 1 and 2 threads must agree bit for bit, on the
  // stride-1 (implicit GEMM) and the stride-2 (im2col / gather) paths.
  std::mt19937 rng(3);
  std::normal_distribution<float> nd;
  auto rnd = [&](sfa::Shape s) {
    std::vector<float> v(sfa::numel_of(s));
    for (auto& e : v) e = nd(rng);
    return Tensor::from_vector(v, s);
  };
  const Tensor x0 = rnd({2, 8, 20, 20, 20}), w0 = rnd({8, 8, 3, 3, 3}), b0 = rnd({8});
  for (int64_t stride : {1, 2}) {
    const int64_t out = stride == 1 ? 20 : 10;
    const Tensor gy = rnd({2, 8, out, out, out});
    auto run = [&](int threads) {
      omp_set_num_threads(threads);
      Tensor x = x0.clone().detach().set_requires_grad(true), w = w0.clone().detach().set_requires_grad(true);
      Tensor b = b0.clone().detach().set_requires_grad(true);
      Tensor y = sfa::nn::conv3d(x, w, b, stride, 1);
      y.backward(gy);
      return std::vector<std::vector<float>>{y.to_vector<float>(), x.grad().to_vector<float>(),
                                             w.grad().to_vector<float>(), b.grad().to_vector<float>()};
    };
    const int keep = omp_get_max_threads();
    const auto one = run(1), two = run(2);
    omp_set_num_threads(keep);
    for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], two[i]) << "stride " << stride << " output " << i;
  }
}

TEST(Conv3d, BadChannelCountNamesLayerAndShapes) {
  Tensor x = Tensor::zeros({1, 16, 4, 4, 4}), w = Tensor::zeros({8, 21, 3, 3, 3});
  try {
    sfa::nn::conv3d(x, w, Tensor(), 1, 1, "Conv3d(agg.enc0.conv1)");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Conv3d(agg.enc0.conv1)"), std::string::npos) << m;
    EXPECT_NE(m.find("[1, 16, 4, 4, 4]"), std::string::npos) << m;
    EXPECT_NE(m.find("[8, 21, 3, 3, 3]"), std::string::npos) << m;
  }
}

TEST(Conv3d, FourDimInputIsRejected) {
  EXPECT_THROW(sfa::nn::conv3d(Tensor::zeros({1, 2, 4, 4}), Tensor::zeros({2, 2, 3, 3, 3}), Tensor()),
               std::invalid_argument);
  EXPECT_THROW(sfa::nn::max_pool3d(Tensor::zeros({1, 2, 1, 4, 4})), std::invalid_argument);  // window > depth
}

TEST(ConvTranspose3d, BadChannelCountNamesLayerAndShapes) {
  Tensor x = Tensor::zeros({1, 5, 2, 2, 2}), w = Tensor::zeros({4, 3, 2, 2, 2});
  try {
    sfa::nn::conv_transpose3d(x, w, Tensor(), 2, 0, 0, "ConvTranspose3d(up)");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ConvTranspose3d(up)"), std::string::npos) << m;
    EXPECT_NE(m.find("[1, 5, 2, 2, 2]"), std::string::npos) << m;
    EXPECT_NE(m.find("[4, 3, 2, 2, 2]"), std::string::npos) << m;
  }
}

}  // namespace
