// H_t^gt keeps every surface seen so far, re-posed: the inside of a drawer stays after the drawer closes.
#include <gtest/gtest.h>

#include "datagen/episodes/episode.h"
#include "datagen/observe/voxelize.h"
#include "test_objects.h"

namespace sfa::datagen {
namespace {

using testing::three_part_cabinet;

// Voxels of `vol` (with label `label`, or any label when < 0) whose centre lies in the box [lo, hi].
int count_in_box(const dataset::SparseVolume& vol, const core::VoxelGrid& grid, const Eigen::Vector3f& lo,
                 const Eigen::Vector3f& hi, int label) {
  int n = 0;
  for (size_t m = 0; m < vol.size(); ++m) {
    const Eigen::Vector3f c = grid.centre(vol.ijk[3 * m], vol.ijk[3 * m + 1], vol.ijk[3 * m + 2]);
    if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all() &&
        (label < 0 || (!vol.labels.empty() && vol.labels[m] == label)))
      ++n;
  }
  return n;
}

TEST(EpisodeHistory, ClosedDrawerKeepsItsSeenInsideLabelledAsTheDrawer) {
  const ArticulatedObject obj = three_part_cabinet();
  DatagenConfig config = testing::tiny_config(2);
  config.cameras.width = config.cameras.height = 128;
  config.observation.downsample.leaf_size = 0.02f;
  config.observation.downsample.target_points = 10000;
  config.history_leaf = 0.01f;
  config.grid.resolution = 48;  // voxel 0.0625: the drawer floor (top z = 0.12) and the shelf (top z = 0.04) apart
  const core::VoxelGrid& grid = config.grid;
  // Open the drawer fully (its inside faces the cameras above), then close it again.
  EpisodePlan plan{{0.0, 0.0}, {{0, 0.8}, {0, 0.0}}};
  const dataset::EpisodeRecord ep = simulate_episode(obj, plan, config, 5);
  ASSERT_EQ(ep.steps.size(), 3u);
  // The drawer's interior bottom at the closed pose: behind the front panel, inside the carcass, just above
  // the drawer floor. Nothing there is visible from outside when the drawer is closed.
  const float v = grid.voxel_size();
  const Eigen::Vector3f lo(-0.45f, -0.65f, testing::kDrawerBottomZ), hi(0.45f, 0.65f, testing::kDrawerBottomZ + v);
  // In front of the closed cabinet (x > 0.7, beyond the handle): empty once the drawer is back in.
  const Eigen::Vector3f front_lo(0.7f, -0.65f, testing::kDrawerBottomZ), front_hi(1.3f, 0.65f, testing::kDrawerBottomZ + v);
  const Eigen::Vector3f shift(0.8f, 0.0f, 0.0f);

  EXPECT_EQ(count_in_box(ep.steps[0].history, grid, lo, hi, 2), 0);  // not discovered, not seen
  EXPECT_EQ(count_in_box(ep.steps[0].history, grid, lo, hi, -1), 0);
  const int open_seen = count_in_box(ep.steps[1].history, grid, lo + shift, hi + shift, 2);
  EXPECT_GT(open_seen, 20) << "the open drawer's floor is seen and labelled 2";

  const dataset::StepRecord& closed = ep.steps[2];
  EXPECT_LE(count_in_box(closed.voxels, grid, lo, hi, -1), 2) << "closed: V_t does not see the inside";
  const int kept = count_in_box(closed.history, grid, lo, hi, 2);
  EXPECT_GT(kept, 20) << "closed: H_t^gt still holds the inside, as the drawer, at the closed pose";
  EXPECT_EQ(count_in_box(closed.history, grid, front_lo, front_hi, -1), 0) << "nothing left at the open pose";
  // Every drawer voxel of H_2 lies in the drawer's closed-pose box (one voxel of margin).
  const Eigen::Vector3f dlo = Eigen::Vector3f(-0.5f, -0.76f, 0.06f).array() - v;
  const Eigen::Vector3f dhi = Eigen::Vector3f(0.66f, 0.76f, 0.94f).array() + v;
  int drawer_voxels = 0;
  for (uint8_t l : closed.history.labels) drawer_voxels += l == 2;
  EXPECT_EQ(count_in_box(closed.history, grid, dlo, dhi, 2), drawer_voxels);
}

}  // namespace
}  // namespace sfa::datagen
