// Hungarian assignment and the IoU part matching (infer/part_matching.h) on hand-computed cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "infer/part_matching.h"

using namespace sfa::infer;

TEST(Hungarian, BeatsGreedyOnTwoByTwo) {
  // Greedy takes 0.9 then 0.1 (total 1.0); the optimum pairs row 0 with column 1 and row 1 with column 0 (1.65).
  const std::vector<double> cost = {-0.9, -0.8, -0.85, -0.1};
  EXPECT_EQ(hungarian_min_cost(cost, 2, 2), (std::vector<int>{1, 0}));
}

TEST(Hungarian, RectangularLeavesExtraRowsUnassigned) {
  // 3 rows, 2 columns: row 1 is the cheapest for column 0, row 2 for column 1; row 0 gets none.
  const std::vector<double> cost = {5, 5, 1, 4, 3, 0};
  EXPECT_EQ(hungarian_min_cost(cost, 3, 2), (std::vector<int>{-1, 0, 1}));
  // Transposed: 2 rows, 3 columns.
  const std::vector<double> t = {5, 1, 3, 5, 4, 0};
  EXPECT_EQ(hungarian_min_cost(t, 2, 3), (std::vector<int>{1, 2}));
}

TEST(Hungarian, MatchesExhaustiveSearchOnRandomMatrices) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 5;
    std::vector<double> cost(n * n);
    for (double& c : cost) c = static_cast<double>(rng() % 1000) / 10.0;
    const std::vector<int> a = hungarian_min_cost(cost, n, n);
    double got = 0;
    for (int r = 0; r < n; ++r) got += cost[r * n + a[r]];
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    double best = 1e300;
    do {
      double s = 0;
      for (int r = 0; r < n; ++r) s += cost[r * n + perm[r]];
      best = std::min(best, s);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(got, best, 1e-9) << "trial " << trial;
  }
}

TEST(PartMatching, SwappedPartOrder) {
  // GT parts 2 and 3 predicted as labels 3 and 2; the base (1) as 1.
  const std::vector<int32_t> truth = {0, 1, 1, 2, 2, 2, 3, 3};
  const std::vector<int32_t> pred = {0, 1, 1, 3, 3, 2, 2, 2};
  const std::vector<PartMatch> m = match_parts(pred, truth);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].truth_id, 1);
  EXPECT_EQ(m[0].predicted_label, 1);
  EXPECT_DOUBLE_EQ(m[0].iou, 1.0);
  EXPECT_EQ(m[1].truth_id, 2);
  EXPECT_EQ(m[1].predicted_label, 3);
  EXPECT_DOUBLE_EQ(m[1].iou, 2.0 / 3.0);  // intersection 2, union 3 + 2 - 2
  EXPECT_EQ(m[1].truth_voxels, 3);
  EXPECT_EQ(m[2].truth_id, 3);
  EXPECT_EQ(m[2].predicted_label, 2);
  EXPECT_DOUBLE_EQ(m[2].iou, 2.0 / 3.0);  // intersection 2, union 2 + 3 - 2
}

TEST(PartMatching, UnmatchedPartHasZeroIou) {
  // One predicted part for two GT movable parts; the predicted label overlaps part 2 only.
  const std::vector<int32_t> truth = {1, 1, 1, 2, 2, 3, 3};
  const std::vector<int32_t> pred = {1, 1, 1, 2, 2, 1, 1};
  const std::vector<PartMatch> m = match_parts(pred, truth);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0].iou, 0.6);  // base: intersection 3, union 3 + 5 - 3 (part 3 would get only 0.4)
  EXPECT_EQ(m[1].predicted_label, 2);
  EXPECT_DOUBLE_EQ(m[1].iou, 1.0);
  EXPECT_EQ(m[2].predicted_label, -1);
  EXPECT_DOUBLE_EQ(m[2].iou, 0.0);
}

TEST(PartMatching, SizeMismatchThrows) {
  EXPECT_THROW(match_parts({1, 1}, {1}), std::invalid_argument);
}
