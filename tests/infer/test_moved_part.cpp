// The moved-part rule of the learned perception (infer/learned_perception.h split_new_part): when the
// aggregation net gives a moving part the label of a known part that stayed where it was, the moving part gets
// the first unused label; when the known part itself moved, or the rule is off, the net's label stays.
#include <gtest/gtest.h>

#include <vector>

#include "infer/learned_perception.h"
#include "models/voxel_volume.h"
#include "tensor/ops.h"

using namespace sfa;
using namespace sfa::infer;

namespace {

constexpr int64_t kV = 6, kVol = kV * kV * kV;
constexpr int64_t kChannels = models::kHistoryChannels;

int64_t at(int i, int j, int k) { return (i * kV + j) * kV + k; }

// One-hot history [7, v, v, v] of `labels` (0 free).
Tensor history_of(const std::vector<int>& labels) {
  Tensor h = Tensor::zeros({kChannels, kV, kV, kV});
  float* p = h.data<float>();
  for (int64_t x = 0; x < kVol; ++x) p[labels[x] * kVol + x] = 1.0f;
  return h;
}

// A frame whose V has channel 0 = 1 where `occupied`.
Frame frame_of(const std::vector<int64_t>& occupied) {
  Frame f;
  f.points = Tensor::zeros({1, 9});
  f.voxels = Tensor::zeros({7, kV, kV, kV});
  for (int64_t x : occupied) f.voxels.data<float>()[x] = 1.0f;
  return f;
}

// The scene: a base row (k = 0), a known part 2 (i = 1, k = 2, j = 0..4) and another part (i = 4, k = 2,
// j = 0..4, labelled `other_label` at t-1: base = undiscovered). `known_moves`: part 2 leaves for k = 3 at t;
// otherwise the other part does (to k = 3).
struct Scene {
  Tensor history_prev, history, labels;
  Frame prev, cur;
};

Scene scene(bool known_moves, int other_label = 1) {
  std::vector<int> before(kVol, 0), after(kVol, 0);
  std::vector<int64_t> occ_prev, occ_cur;
  for (int i = 0; i < kV; ++i)
    for (int j = 0; j < kV; ++j) before[at(i, j, 0)] = after[at(i, j, 0)] = 1, occ_prev.push_back(at(i, j, 0)),
                                 occ_cur.push_back(at(i, j, 0));
  for (int j = 0; j < 5; ++j) {
    before[at(1, j, 2)] = 2;
    before[at(4, j, 2)] = other_label;
    occ_prev.push_back(at(1, j, 2));
    occ_prev.push_back(at(4, j, 2));
    const int moving_i = known_moves ? 1 : 4, still_i = known_moves ? 4 : 1;
    occ_cur.push_back(at(moving_i, j, 3));
    occ_cur.push_back(at(still_i, j, 2));
    // The net as shipped: the moving part is labelled 2 where it arrived; the rest as before.
    after[at(still_i, j, 2)] = before[at(still_i, j, 2)];
    after[at(moving_i, j, 3)] = 2;
  }
  Scene s;
  s.history_prev = history_of(before);
  s.history = history_of(after);
  s.labels = argmax(s.history, 0);
  s.prev = frame_of(occ_prev);
  s.cur = frame_of(occ_cur);
  return s;
}

}  // namespace

TEST(MovedPart, AKnownPartThatStayedMeansANewPart) {
  Scene s = scene(/*known_moves=*/false);
  const int label = split_new_part(s.history_prev, s.prev, s.cur, 2, 4, s.history, s.labels);
  EXPECT_EQ(label, 3);
  const Tensor argmax_now = argmax(s.history, 0);
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(s.labels.data<int64_t>()[at(4, j, 3)], 3) << j;  // the mover, in labels and in the history
    EXPECT_EQ(argmax_now.data<int64_t>()[at(4, j, 3)], 3) << j;
    EXPECT_FLOAT_EQ(s.history.data<float>()[3 * kVol + at(4, j, 3)], 1.0f);
    EXPECT_FLOAT_EQ(s.history.data<float>()[2 * kVol + at(4, j, 3)], 0.0f);
    EXPECT_EQ(argmax_now.data<int64_t>()[at(1, j, 2)], 2) << j;  // the known part keeps its label
  }
}

TEST(MovedPart, AKnownPartThatMovedKeepsItsLabel) {
  Scene s = scene(/*known_moves=*/true);
  const std::vector<float> before = s.history.to_vector<float>();
  EXPECT_EQ(split_new_part(s.history_prev, s.prev, s.cur, 2, 4, s.history, s.labels), 2);
  EXPECT_EQ(s.history.to_vector<float>(), before);
}

TEST(MovedPart, AFirstPartAndAFullHistoryKeepTheNetsLabel) {
  Scene s = scene(/*known_moves=*/false);
  const std::vector<float> before = s.history.to_vector<float>();
  // Label 3 was never given (its first part): the net's label stands.
  EXPECT_EQ(split_new_part(s.history_prev, s.prev, s.cur, 3, 4, s.history, s.labels), 3);
  // Fewer voxels of label 2 at t-1 than min_voxels: label 2 counts as unused, so this is its first part.
  EXPECT_EQ(split_new_part(s.history_prev, s.prev, s.cur, 2, 6, s.history, s.labels), 2);
  EXPECT_EQ(s.history.to_vector<float>(), before);
  // Every discovered label taken at t-1: nothing to split into.
  std::vector<int> full(kVol, 0);
  const Tensor prev_labels = argmax(s.history_prev, 0);
  for (int64_t x = 0; x < kVol; ++x) full[x] = static_cast<int>(prev_labels.data<int64_t>()[x]);
  for (int l = 3; l < kChannels; ++l)
    for (int j = 0; j < 4; ++j) full[at(l - 3, j, 5)] = l;  // 4 voxels each, in the free layer k = 5
  const Tensor full_prev = history_of(full);
  EXPECT_EQ(split_new_part(full_prev, s.prev, s.cur, 2, 3, s.history, s.labels), 2);
  EXPECT_EQ(s.history.to_vector<float>(), before);
}

TEST(MovedPart, RuleNames) {
  EXPECT_EQ(parse_moved_part("net"), MovedPart::Net);
  EXPECT_EQ(parse_moved_part("vacated"), MovedPart::Vacated);
  EXPECT_STREQ(moved_part_name(MovedPart::Vacated), "vacated");
  EXPECT_THROW(parse_moved_part("votes"), std::invalid_argument);
  LearnedPerceptionConfig c;
  EXPECT_STREQ(history_update_name(c), "geometric");  // the default
  EXPECT_TRUE(c.keep_unmoved_parts);
  set_history_update(c, "carry");
  EXPECT_TRUE(c.keep_history_without_motion && c.carry_part);
  EXPECT_FALSE(c.keep_unmoved_parts);
  EXPECT_STREQ(history_update_name(c), "carry");
  set_history_update(c, "net");
  EXPECT_FALSE(c.keep_history_without_motion);
  EXPECT_FALSE(c.carry_part);
  EXPECT_FALSE(c.keep_unmoved_parts);
  EXPECT_STREQ(history_update_name(c), "net");
  c.carry_part = true;
  EXPECT_STREQ(history_update_name(c), "mixed");
  EXPECT_THROW(set_history_update(c, "kept"), std::invalid_argument);
  EXPECT_EQ(parse_joint_readout("hybrid"), JointReadout::Hybrid);
  EXPECT_STREQ(joint_readout_name(JointReadout::Hybrid), "hybrid");
  EXPECT_EQ(parse_joint_readout("fit"), JointReadout::Fit);
  EXPECT_STREQ(joint_readout_name(JointReadout::Fit), "fit");
  EXPECT_EQ(LearnedPerceptionConfig{}.joint_readout, JointReadout::Fit);  // the default
  EXPECT_THROW(parse_joint_readout("best"), std::invalid_argument);
}

// keep_history_without_motion (infer/learned_perception.h kept_history): H_{t-1} stays where it knew something;
// the net's H_t fills only the voxels H_{t-1} had free.
TEST(KeptHistory, TheNetFillsOnlyWhatWasFree) {
  std::vector<int> before(kVol, 0), net(kVol, 0);
  before[at(0, 0, 0)] = 1, before[at(1, 0, 2)] = 2;  // base, part 2, the rest free
  net[at(0, 0, 0)] = 2, net[at(1, 0, 2)] = 1;        // the net relabels both known voxels
  net[at(3, 3, 3)] = 1, net[at(4, 4, 4)] = 3;        // and says something about two free ones
  Tensor soft = history_of(net);
  soft.data<float>()[0 * kVol + at(5, 5, 5)] = 0.25f;  // a soft value on a free voxel is taken as it is
  const std::vector<float> out = kept_history(history_of(before), soft).to_vector<float>();
  const std::vector<float> prev = history_of(before).to_vector<float>(), fill = soft.to_vector<float>();
  for (int64_t x = 0; x < kVol; ++x)
    for (int64_t c = 0; c < kChannels; ++c)
      ASSERT_EQ(out[c * kVol + x], before[x] != 0 ? prev[c * kVol + x] : fill[c * kVol + x]) << x << " " << c;
  EXPECT_EQ(out[2 * kVol + at(1, 0, 2)], 1.0f);  // part 2 stays part 2
  EXPECT_EQ(out[3 * kVol + at(4, 4, 4)], 1.0f);  // a free voxel takes the net's label
}

// The Carried rule's first half (carried_part): two known parts, 2 at i = 1 and 3 at i = 4 (k = 2); one leaves for
// k = 3 and the net labels its arrival 2, as the shipped net labels most moving parts.
namespace {
Scene two_known_parts(int moving_label) { return scene(moving_label == 2, 3); }
}  // namespace

TEST(MovedPart, TheKnownPartThatLeftTakesTheNetsVoxels) {
  Scene s = two_known_parts(3);
  EXPECT_EQ(carried_part(s.history_prev, s.prev, s.cur, 2, 4, s.history, s.labels), 3);
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(s.labels.data<int64_t>()[at(4, j, 3)], 3) << j;  // where part 3 arrived
    EXPECT_EQ(s.history.data<float>()[3 * kVol + at(4, j, 3)], 1.0f);
    EXPECT_EQ(s.history.data<float>()[2 * kVol + at(4, j, 3)], 0.0f);
    EXPECT_EQ(s.labels.data<int64_t>()[at(1, j, 2)], 2) << j;  // part 2 stayed and keeps its voxels
  }
  // Part 2 itself left: the net's label stays and nothing is relabelled.
  Scene t = two_known_parts(2);
  const std::vector<float> before = t.history.to_vector<float>();
  EXPECT_EQ(carried_part(t.history_prev, t.prev, t.cur, 2, 4, t.history, t.labels), 2);
  EXPECT_EQ(t.history.to_vector<float>(), before);
  // The net gave the arrival no part label (-1): part 3 still moved, and nothing is relabelled.
  Scene w = two_known_parts(3);
  const std::vector<float> untouched = w.history.to_vector<float>();
  EXPECT_EQ(carried_part(w.history_prev, w.prev, w.cur, -1, 4, w.history, w.labels), 3);
  EXPECT_EQ(w.history.to_vector<float>(), untouched);
  // Only base voxels left (the undiscovered part of `scene`): no known part moved.
  Scene u = scene(false);
  EXPECT_EQ(carried_part(u.history_prev, u.prev, u.cur, 2, 4, u.history, u.labels), -1);
  EXPECT_EQ(parse_moved_part("carried"), MovedPart::Carried);
  EXPECT_STREQ(moved_part_name(MovedPart::Carried), "carried");
}

// carry_part_voxels on a 6^3 grid over [-1.5, 1.5]^3 (0.5 a voxel): part 2's voxels (1, j, 2) moved by one voxel
// along k land on (1, j, 3); those newly occupied at t that H_t calls base take label 2, one occupied at t-1 too,
// one the net gave another part and one not occupied at t stay as they were.
TEST(CarryPart, MovedVoxelsOnBaseOrFreeTakeThePartsLabel) {
  std::vector<int> before(kVol, 0), now(kVol, 0);
  for (int j = 0; j < 5; ++j) before[at(1, j, 2)] = 2;
  std::vector<int64_t> occupied;
  for (int j = 0; j < 4; ++j) now[at(1, j, 3)] = j < 3 ? 1 : 4, occupied.push_back(at(1, j, 3));
  Tensor history = history_of(now);
  const std::vector<float> was = history.to_vector<float>();
  models::VoxelGrid grid;
  grid.resolution = kV;
  RigidMotion up;
  up.translation = Eigen::Vector3d(0, 0, 0.5);
  std::vector<int64_t> was_occupied = {at(1, 2, 3)};  // occupied at t-1 too: not newly occupied, not stamped
  for (int j = 0; j < 5; ++j) was_occupied.push_back(at(1, j, 2));
  carry_part_voxels(history_of(before), frame_of(was_occupied), frame_of(occupied), 2, up, grid, history);
  const Tensor labels = argmax(history, 0);
  for (int j = 0; j < 2; ++j) EXPECT_EQ(labels.data<int64_t>()[at(1, j, 3)], 2) << j;
  EXPECT_EQ(labels.data<int64_t>()[at(1, 2, 3)], 1);  // seen at t-1 already
  EXPECT_EQ(labels.data<int64_t>()[at(1, 3, 3)], 4);
  EXPECT_EQ(labels.data<int64_t>()[at(1, 4, 3)], 0);  // free at t: not stamped
  int changed = 0;
  const std::vector<float> is = history.to_vector<float>();
  for (size_t x = 0; x < is.size(); ++x) changed += is[x] != was[x];
  EXPECT_EQ(changed, 4);  // two voxels, two channels each
}

// keep_unmoved_parts: part 2 moved (i = 1, k = 2 -> 3); part 3 (i = 4, k = 2) stayed, and the net calls it base
// (a closed door in front of a rack that moved reads as base to the shipped net). Part 3's voxels still seen at t
// take back H_{t-1}; the one no longer seen, the moved part's and the base's keep the net's values.
TEST(KeepUnmovedParts, TheKnownPartsThatStayedKeepTheirLabels) {
  Scene s = two_known_parts(2);
  float* h = s.history.data<float>();
  for (int j = 0; j < 5; ++j) h[3 * kVol + at(4, j, 2)] = 0.0f, h[1 * kVol + at(4, j, 2)] = 1.0f;
  h[2 * kVol + at(1, 0, 3)] = 0.0f, h[1 * kVol + at(1, 0, 3)] = 1.0f;  // the net also calls a mover voxel base
  std::vector<int64_t> seen;
  const float* occ = s.cur.voxels.data<float>();
  for (int64_t x = 0; x < kVol; ++x)
    if (occ[x] > 0 && x != at(4, 4, 2)) seen.push_back(x);  // part 3's last voxel hidden at t
  const Frame cur = frame_of(seen);
  const std::vector<float> net = s.history.to_vector<float>(), prev = s.history_prev.to_vector<float>();
  keep_unmoved_parts(s.history_prev, cur, 2, s.history);
  const std::vector<float> out = s.history.to_vector<float>();
  for (int64_t x = 0; x < kVol; ++x) {
    const bool kept = x == at(4, 0, 2) || x == at(4, 1, 2) || x == at(4, 2, 2) || x == at(4, 3, 2);
    for (int64_t c = 0; c < kChannels; ++c)
      ASSERT_EQ(out[c * kVol + x], kept ? prev[c * kVol + x] : net[c * kVol + x]) << x << " " << c;
  }
  const Tensor labels = argmax(s.history, 0);
  EXPECT_EQ(labels.data<int64_t>()[at(4, 0, 2)], 3);
  EXPECT_EQ(labels.data<int64_t>()[at(4, 4, 2)], 1);  // not seen at t: the net's
  EXPECT_EQ(labels.data<int64_t>()[at(1, 0, 3)], 1);  // the moved part: the net's (carry_part's business)
  // Part 3 named as the one that moved: nothing is kept.
  Scene t = two_known_parts(2);
  const std::vector<float> untouched = t.history.to_vector<float>();
  keep_unmoved_parts(t.history_prev, t.cur, 3, t.history);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(argmax(t.history, 0).data<int64_t>()[at(4, j, 2)], 3);
  EXPECT_EQ(t.history.to_vector<float>(), untouched);
}
