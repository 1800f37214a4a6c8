// The float conv3d kernels (on AVX-512: Winograd for the 3x3x3 forward and grad input, conv3d_winograd.cpp, and
// the direct register-tiled kernels for grad weight and other kernel sizes, conv3d_direct.cpp) against the double
// kernels (Eigen im2col / implicit GEMM, a separate implementation) on shapes chosen to reach every tail: odd
// output sizes (half-used 2x2 Winograd tiles), widths that are not multiples of 16 or 48, channel counts that split
// into uneven panels (21 -> 7, 7, 7), pad to 32 or 48 lanes, or need several channel groups, padding 0 and 2,
// kernels 1 and 5, batch 2.
// Tolerance: |float - double| <= 1e-5 * (|double| + rms of the tensor) + 1e-6 per element: the grad-weight sums
// of ~8000 float products cancel down to small values whose float rounding follows the terms' size, not the
// result's (measured errors are ~1e-6 of the rms; a wrong tap or lane would be off by about the rms itself).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "nn/kernels/conv3d.h"
#include "nn/kernels/conv3d_direct.h"

namespace {

namespace k = sfa::nn::kernels;

struct Case {
  int64_t batch, cin, cout, d, h, w, kernel, padding;
};

std::vector<double> normal(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  std::vector<double> v(n);
  for (auto& e : v) e = static_cast<float>(nd(rng));  // values exactly representable in float
  return v;
}

std::vector<float> to_float(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

void expect_close(const std::vector<float>& got, const std::vector<double>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  double ss = 0;
  for (double v : want) ss += v * v;
  const double rms = std::sqrt(ss / static_cast<double>(want.size()));
  int reported = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    const double tol = 1e-5 * (std::abs(want[i]) + rms) + 1e-6;
    if (std::abs(got[i] - want[i]) > tol && reported++ < 5)
      ADD_FAILURE() << what << " element " << i << ": float " << got[i] << " vs double " << want[i];
  }
}

void check_case(const Case& c) {
  const auto g = k::Conv3dGeometry::make("test", c.batch, c.cin, c.cout, c.d, c.h, c.w, c.kernel, 1, c.padding);
  const std::string name = "batch " + std::to_string(c.batch) + " " + std::to_string(c.cin) + "->" +
                           std::to_string(c.cout) + " " + std::to_string(c.d) + "x" + std::to_string(c.h) + "x" +
                           std::to_string(c.w) + " k" + std::to_string(c.kernel) + " p" + std::to_string(c.padding);
  const auto x = normal(c.batch * c.cin * g.in_spatial(), 1), w = normal(g.weight_numel(), 2);
  const auto b = normal(c.cout, 3), gy = normal(c.batch * c.cout * g.out_spatial(), 4);
  std::vector<double> y(gy.size()), gx(x.size()), gw(w.size()), gb(b.size());
  k::conv3d_forward(g, x.data(), w.data(), b.data(), y.data());
  k::conv3d_backward_input(g, gy.data(), w.data(), gx.data());
  k::conv3d_backward_weight(g, x.data(), gy.data(), gw.data(), gb.data());
  const auto xf = to_float(x), wf = to_float(w), bf = to_float(b), gyf = to_float(gy);
  std::vector<float> yf(y.size()), gxf(gx.size()), gwf(gw.size()), gbf(gb.size());
  k::conv3d_forward(g, xf.data(), wf.data(), bf.data(), yf.data());
  k::conv3d_backward_input(g, gyf.data(), wf.data(), gxf.data());
  k::conv3d_backward_weight(g, xf.data(), gyf.data(), gwf.data(), gbf.data());
  expect_close(yf, y, name + " output");
  expect_close(gxf, gx, name + " grad input");
  expect_close(gwf, gw, name + " grad weight");
  expect_close(gbf, gb, name + " grad bias");
}

TEST(Conv3dDirect, FloatKernelsMatchDoubleOnEveryTail) {
  SCOPED_TRACE(k::conv3d_direct_available() ? "Winograd and direct AVX-512 kernels" : "Eigen kernels (no AVX-512)");
  const Case cases[] = {
      {2, 5, 21, 4, 5, 37, 3, 1},  // width 37: a 48-voxel tile with 5 live lanes; 21 channels: panels 7,7,7
      {1, 3, 40, 3, 4, 50, 3, 1},  // width 50: 48 + 2; 40 channels: 5 panels, grad weight in one 3-vector group
      {1, 2, 50, 5, 6, 20, 3, 0},  // padding 0 (width 18); 50 channels pad to 64: two 2-vector groups
      {1, 4, 3, 3, 3, 7, 3, 2},    // padding 2: output larger than the input
      {2, 6, 16, 6, 7, 96, 3, 1},  // the networks' 16 channels, two full 48-voxel tiles per row
      {1, 7, 9, 3, 4, 21, 1, 0},   // kernel 1
      {1, 2, 5, 6, 6, 19, 5, 2},   // kernel 5 (forward direct, grad weight on the Eigen path)
  };
  for (const Case& c : cases) check_case(c);
}

TEST(Conv3dDirect, GradWeightOfAConstantInputIsTheWindowedGradientSum) {
  // Hand-computable: x == 1 everywhere, padding 0, so each weight tap sees every output voxel once:
  // gw[co][ci][tap] = sum of gy[co] over all output voxels, for every ci and tap; gb[co] is the same sum.
  const auto g = k::Conv3dGeometry::make("test", 1, 3, 17, 5, 6, 40, 3, 1, 0);
  std::vector<float> x(3 * g.in_spatial(), 1.f), gy(17 * g.out_spatial()), gw(g.weight_numel()), gb(17);
  for (size_t i = 0; i < gy.size(); ++i) gy[i] = static_cast<float>(i % 7) - 3.f;  // small integers: exact sums
  k::conv3d_backward_weight(g, x.data(), gy.data(), gw.data(), gb.data());
  for (int64_t co = 0; co < 17; ++co) {
    double sum = 0;
    for (int64_t q = 0; q < g.out_spatial(); ++q) sum += gy[co * g.out_spatial() + q];
    EXPECT_EQ(gb[co], sum) << co;
    for (int64_t j = 0; j < 3 * 27; ++j) ASSERT_EQ(gw[co * 81 + j], sum) << "co " << co << " j " << j;
  }
}

}  // namespace
