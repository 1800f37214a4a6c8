// The raw point kernels (nn/kernels/point_*.h): kNN and FPS against hand-worked and brute-force results, the
// gather/interpolation/attention backward kernels against central finite differences in double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

#include "nn/kernels/point_attention.h"
#include "nn/kernels/point_group.h"
#include "nn/kernels/point_interp.h"
#include "nn/kernels/point_knn.h"

namespace k = sfa::nn::kernels;

namespace {

std::vector<double> random_vector(size_t n, unsigned seed, double lo = -1, double hi = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

// Points on the x axis at 0, 1, 3, 6, 10.
std::vector<double> line_points() {
  std::vector<double> p;
  for (double x : {0.0, 1.0, 3.0, 6.0, 10.0}) p.insert(p.end(), {x, 0.0, 0.0});
  return p;
}

// Central finite differences of f at x (in place), against an analytic gradient; f is a scalar function.
void expect_gradient(std::vector<double>& x, const std::function<double()>& f, const std::vector<double>& grad,
                     double tol = 1e-7) {
  ASSERT_EQ(x.size(), grad.size());
  const double h = 1e-6;
  for (size_t i = 0; i < x.size(); ++i) {
    const double keep = x[i];
    x[i] = keep + h;
    const double fp = f();
    x[i] = keep - h;
    const double fm = f();
    x[i] = keep;
    EXPECT_NEAR(grad[i], (fp - fm) / (2 * h), tol) << "element " << i;
  }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return std::inner_product(a.begin(), a.end(), b.begin(), 0.0);
}

}  // namespace

TEST(PointKnn, LineNeighboursSortedWithTiesByIndex) {
  const auto p = line_points();
  std::vector<int64_t> idx(5 * 3);
  std::vector<double> dist(5 * 3);
  k::knn_query(p.data(), 5, p.data(), 5, 3, idx.data(), dist.data());
  // x = 3 has x = 0 and x = 6 both at distance 3: the lower index (0) wins the tie.
  const std::vector<int64_t> want = {0, 1, 2, /**/ 1, 0, 2, /**/ 2, 1, 0, /**/ 3, 2, 4, /**/ 4, 3, 2};
  EXPECT_EQ(idx, want);
  const std::vector<double> want_d = {0, 1, 3, 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 7};
  for (size_t i = 0; i < want_d.size(); ++i) EXPECT_DOUBLE_EQ(dist[i], want_d[i]) << i;
}

TEST(PointKnn, MatchesFullSortOnRandomCloud) {
  const int64_t n_ref = 700, n_query = 300;  // more than one 256-point block
  const int kk = 16;
  const auto ref = random_vector(3 * n_ref, 1);
  const auto query = random_vector(3 * n_query, 2);
  std::vector<float> reff(ref.begin(), ref.end()), queryf(query.begin(), query.end());
  std::vector<int64_t> idx(n_query * kk);
  std::vector<float> dist(n_query * kk);
  k::knn_query(reff.data(), n_ref, queryf.data(), n_query, kk, idx.data(), dist.data());
  for (int64_t q = 0; q < n_query; ++q) {
    std::vector<std::pair<double, int64_t>> all;
    for (int64_t r = 0; r < n_ref; ++r) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) d2 += std::pow(ref[3 * r + c] - query[3 * q + c], 2);
      all.push_back({d2, r});
    }
    std::sort(all.begin(), all.end());
    for (int j = 0; j < kk; ++j) {
      EXPECT_EQ(idx[q * kk + j], all[j].second) << "query " << q << " rank " << j;
      EXPECT_NEAR(dist[q * kk + j], std::sqrt(all[j].first), 1e-6);
    }
  }
}

TEST(PointKnn, RejectsKLargerThanCloud) {
  const auto p = line_points();
  std::vector<int64_t> idx(5 * 6);
  EXPECT_THROW(k::knn_query(p.data(), 5, p.data(), 5, 6, idx.data(), static_cast<double*>(nullptr)),
               std::invalid_argument);
}

TEST(PointFps, LineAndSquareByHand) {
  const auto p = line_points();
  std::vector<int64_t> idx(3);
  k::farthest_point_sampling(p.data(), 5, 3, idx.data());
  // start 0; farthest is x = 10; then x = 6 (min distance 4 beats 3 and 1).
  EXPECT_EQ(idx, (std::vector<int64_t>{0, 4, 3}));

  // Unit square corners: after 0 and its opposite corner 3, corners 1 and 2 tie; the lower index wins.
  const std::vector<float> sq = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  std::vector<int64_t> sidx(4);
  k::farthest_point_sampling(sq.data(), 4, 4, sidx.data());
  EXPECT_EQ(sidx, (std::vector<int64_t>{0, 3, 1, 2}));
}

TEST(PointFps, EveryPickIsTheFarthestFromThoseBefore) {
  const int64_t n = 500, m = 64;
  const auto p = random_vector(3 * n, 3);
  std::vector<int64_t> idx(m);
  k::farthest_point_sampling(p.data(), n, m, idx.data());
  EXPECT_EQ(idx[0], 0);
  for (int64_t s = 1; s < m; ++s) {
    auto min_d2 = [&](int64_t i) {
      double best = 1e10;
      for (int64_t t = 0; t < s; ++t) {
        double d2 = 0;
        for (int c = 0; c < 3; ++c) d2 += std::pow(p[3 * i + c] - p[3 * idx[t] + c], 2);
        best = std::min(best, d2);
      }
      return best;
    };
    const double picked = min_d2(idx[s]);
    for (int64_t i = 0; i < n; ++i) ASSERT_LE(min_d2(i), picked) << "pick " << s << " is not the farthest";
  }
  EXPECT_THROW(k::farthest_point_sampling(p.data(), n, n + 1, idx.data()), std::invalid_argument);
}

TEST(PointGroup, ReverseIndexListsEveryUseInOrder) {
  const std::vector<int64_t> idx = {2, 0, 2, 2, 1, 0};  // n = 3, k = 2, m = 4
  const auto rev = k::build_reverse_index(idx.data(), 3, 2, 4);
  EXPECT_EQ(rev.offsets, (std::vector<int64_t>{0, 2, 3, 6, 6}));
  EXPECT_EQ(rev.entries, (std::vector<int64_t>{1, 5, 4, 0, 2, 3}));
  const std::vector<int64_t> bad = {0, 4};
  EXPECT_THROW(k::build_reverse_index(bad.data(), 1, 2, 4), std::out_of_range);
}

TEST(PointGroup, GroupAndGroupedSubtractGradientsMatchFiniteDifferences) {
  const int64_t m = 7, n = 5, kk = 3, C = 4;
  std::vector<int64_t> idx(n * kk);
  std::mt19937 rng(4);
  for (auto& v : idx) v = rng() % m;
  const auto rev = k::build_reverse_index(idx.data(), n, kk, m);
  auto key = random_vector(m * C, 5), query = random_vector(n * C, 6), pos = random_vector(n * kk * C, 7);
  const auto R = random_vector(n * kk * C, 8);  // loss = sum(out * R)
  std::vector<double> out(n * kk * C);

  auto loss_group = [&] {
    k::group_forward(key.data(), C, idx.data(), n, kk, out.data());
    return dot(out, R);
  };
  std::vector<double> g_key(m * C);
  k::group_backward(R.data(), C, rev, m, g_key.data());
  expect_gradient(key, loss_group, g_key);

  auto loss_sub = [&] {
    k::grouped_subtract_forward(key.data(), query.data(), pos.data(), C, idx.data(), n, kk, out.data());
    return dot(out, R);
  };
  std::vector<double> g_query(n * C);
  k::grouped_subtract_backward(R.data(), C, rev, n, kk, m, g_key.data(), g_query.data());
  expect_gradient(key, loss_sub, g_key);
  expect_gradient(query, loss_sub, g_query);
  expect_gradient(pos, loss_sub, R);  // d out / d pos is the identity
}

TEST(PointGroup, RelativeXyzAndNeighbourMax) {
  const auto p = line_points();
  const std::vector<int64_t> idx = {1, 4};  // one centre (point 2, x = 3), two neighbours
  std::vector<double> rel(6);
  k::relative_xyz_forward(p.data(), p.data() + 6, idx.data(), 1, 2, rel.data());
  EXPECT_EQ(rel, (std::vector<double>{-2, 0, 0, 7, 0, 0}));

  // x [1, 3, 2]: channel 0 max at j = 1; channel 1 has a tie (5, 5) and keeps the first.
  const std::vector<double> x = {1, 5, 4, 5, 2, -1};
  std::vector<double> mx(2), g(6);
  std::vector<int32_t> am(2);
  k::neighbour_max_forward(x.data(), 1, 3, 2, mx.data(), am.data());
  EXPECT_EQ(mx, (std::vector<double>{4, 5}));
  EXPECT_EQ(am, (std::vector<int32_t>{1, 0}));
  const std::vector<double> go = {10, 20};
  k::neighbour_max_backward(go.data(), am.data(), 1, 3, 2, g.data());
  EXPECT_EQ(g, (std::vector<double>{0, 20, 10, 0, 0, 0}));
}

TEST(PointInterp, WeightsAndGradientMatchFiniteDifferences) {
  // Hand case: distances 1, 2, 4 give 1/d normalised = (4, 2, 1) / 7.
  const std::vector<double> d = {1, 2, 4};
  std::vector<double> w(3);
  k::interpolation_weights(d.data(), 1, 3, w.data());
  EXPECT_NEAR(w[0], 4.0 / 7, 1e-8);
  EXPECT_NEAR(w[1], 2.0 / 7, 1e-8);
  EXPECT_NEAR(w[2], 1.0 / 7, 1e-8);
  const std::vector<double> d0 = {0, 1, 1};  // a coincident point takes (almost) all the weight
  k::interpolation_weights(d0.data(), 1, 3, w.data());
  EXPECT_NEAR(w[0], 1.0, 1e-7);

  const int64_t m = 6, n = 9, kk = 3, C = 5;
  const auto coarse = random_vector(3 * m, 9), fine = random_vector(3 * n, 10);
  std::vector<int64_t> idx(n * kk);
  std::vector<double> dist(n * kk), weight(n * kk);
  k::knn_query(coarse.data(), m, fine.data(), n, kk, idx.data(), dist.data());
  k::interpolation_weights(dist.data(), n, kk, weight.data());
  const auto rev = k::build_reverse_index(idx.data(), n, kk, m);
  auto feat = random_vector(m * C, 11);
  const auto R = random_vector(n * C, 12);
  std::vector<double> out(n * C), g(m * C);
  auto loss = [&] {
    k::interpolate_forward(feat.data(), C, idx.data(), weight.data(), n, kk, out.data());
    return dot(out, R);
  };
  loss();
  for (int64_t i = 0; i < n; ++i) {  // each output is a convex combination of its neighbours' features
    double expect = 0;
    for (int64_t j = 0; j < kk; ++j) expect += weight[i * kk + j] * feat[idx[i * kk + j] * C + 2];
    EXPECT_NEAR(out[i * C + 2], expect, 1e-12);
  }
  k::interpolate_backward(R.data(), C, weight.data(), rev, kk, m, g.data());
  expect_gradient(feat, loss, g);
}

TEST(PointAttention, AggregateMatchesNaiveAndFiniteDifferences) {
  const int64_t m = 6, n = 4, kk = 3, Cw = 2, C = 6;  // s = 3 output channels per weight channel
  std::vector<int64_t> idx(n * kk);
  std::mt19937 rng(13);
  for (auto& v : idx) v = rng() % m;
  const auto rev = k::build_reverse_index(idx.data(), n, kk, m);
  auto value = random_vector(m * C, 14), pos = random_vector(n * kk * C, 15), logits = random_vector(n * kk * Cw, 16, -2, 2);
  const auto R = random_vector(n * C, 17);
  std::vector<double> out(n * C), att(n * kk * Cw);
  auto loss = [&] {
    k::attention_aggregate_forward(value.data(), pos.data(), logits.data(), idx.data(), n, kk, C, Cw, out.data(),
                                   att.data());
    return dot(out, R);
  };
  loss();
  for (int64_t i = 0; i < n; ++i)
    for (int64_t c = 0; c < C; ++c) {
      const int64_t b = c % Cw;
      double z = 0, o = 0;
      for (int64_t j = 0; j < kk; ++j) z += std::exp(logits[(i * kk + j) * Cw + b]);
      for (int64_t j = 0; j < kk; ++j)
        o += (value[idx[i * kk + j] * C + c] + pos[(i * kk + j) * C + c]) *
             std::exp(logits[(i * kk + j) * Cw + b]) / z;
      EXPECT_NEAR(out[i * C + c], o, 1e-12);
    }
  std::vector<double> g_value(m * C), g_pos(n * kk * C), g_logits(n * kk * Cw);
  k::attention_aggregate_backward(R.data(), value.data(), pos.data(), att.data(), idx.data(), rev, n, kk, C, Cw, m,
                                  g_value.data(), g_pos.data(), g_logits.data());
  expect_gradient(value, loss, g_value);
  expect_gradient(pos, loss, g_pos);
  expect_gradient(logits, loss, g_logits);
}
