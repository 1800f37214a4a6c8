// Dataset schema: write/read round trip, damaged / wrong-version files, downsampling, and `check`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "datagen/dataset/downsample.h"
#include "core/h5_file.h"
#include "datagen/dataset/inspect.h"
#include "datagen/dataset/reader.h"
#include "datagen/dataset/writer.h"
#include "small_dataset.h"
#include "tests/common/helpers.h"

namespace sfa::datagen::dataset {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("sfa_test_dataset_" + std::to_string(getpid()) + "_" + name);
}

void write_small(const fs::path& p, int resolution = 8) {
  DatasetWriter w(p, small_header(resolution));
  w.add_episode(episode_group_name(3), small_episode(resolution));
  w.close();
}

using sfa::testing::error_of;

TEST(DatasetRoundTrip, EveryFieldComesBackUnchanged) {
  for (int resolution : {8, 300}) {  // uint8 and uint16 voxel indices on disk
    const fs::path p = temp_file("roundtrip.h5");
    write_small(p, resolution);
    const DatasetReader r(p);
    EXPECT_EQ(r.header().resolution, resolution);
    EXPECT_EQ(r.header().num_points, 4);
    EXPECT_EQ(r.header().config_yaml, "episode: {steps: 1}\n");
    EXPECT_EQ(r.header().git_revision, "abc1234");
    EXPECT_FLOAT_EQ(r.header().grid_min[1], -1.5f);
    ASSERT_EQ(r.num_episodes(), 1u);
    EXPECT_EQ(r.episode_name(0), "000003");
    const EpisodeRecord in = small_episode(resolution), out = r.read_episode(0);
    EXPECT_EQ(out.object_id, in.object_id);
    EXPECT_EQ(out.category, in.category);
    EXPECT_EQ(out.source, in.source);
    EXPECT_EQ(out.split, in.split);
    EXPECT_EQ(out.seed, in.seed);
    EXPECT_EQ(out.joint_type, in.joint_type);
    EXPECT_EQ(out.joint_upper, in.joint_upper);
    EXPECT_EQ(out.q, in.q);
    EXPECT_EQ(out.discovery_order, in.discovery_order);
    ASSERT_EQ(out.steps.size(), 2u);
    for (int t = 0; t < 2; ++t) {
      const StepRecord &a = in.steps[t], &b = out.steps[t];
      EXPECT_EQ(b.points, a.points);
      EXPECT_EQ(b.link, a.link);
      EXPECT_EQ(b.label, a.label);
      EXPECT_EQ(b.voxels.ijk, a.voxels.ijk);
      EXPECT_EQ(b.voxels.features, a.voxels.features);
      EXPECT_EQ(b.history.ijk, a.history.ijk);
      EXPECT_EQ(b.history.labels, a.history.labels);
      EXPECT_EQ(b.has_move, a.has_move);
      EXPECT_EQ(b.flow, a.flow);
      EXPECT_EQ(b.hold, a.hold);
      EXPECT_EQ(b.flow_all, a.flow_all);
      EXPECT_EQ(b.push_flow, a.push_flow);
      EXPECT_EQ(b.push_reversible, a.push_reversible);
    }
    const MoveRecord& m = out.steps[0].move;
    EXPECT_EQ(m.joint, 0);
    EXPECT_EQ(m.label, 2);
    EXPECT_TRUE(m.first_move);
    EXPECT_FLOAT_EQ(m.pivot[1], -0.25f);
    EXPECT_DOUBLE_EQ(m.amount, 0.25);
    fs::remove(p);
  }
}

TEST(DatasetRoundTrip, SameContentGivesTheSameBytes) {
  const fs::path a = temp_file("bytes_a.h5"), b = temp_file("bytes_b.h5");
  write_small(a);
  sleep(1);  // a modification time in the file would differ now
  write_small(b);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  EXPECT_TRUE(std::string(std::istreambuf_iterator<char>(fa), {}) == std::string(std::istreambuf_iterator<char>(fb), {}));
  fs::remove(a);
  fs::remove(b);
}

TEST(DatasetErrors, WrongVersionTruncatedAndMissingFilesAreClearErrors) {
  const fs::path p = temp_file("version.h5");
  write_small(p);
  {
    core::h5::Handle f(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    core::h5::write_attr(f.id(), "format_version", int64_t{99});
  }
  std::string e = error_of([&] { DatasetReader r(p); });
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("format version 99"), std::string::npos) << e;
  {  // a file of format version 1 (before checksums)
    core::h5::Handle f(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    core::h5::write_attr(f.id(), "format_version", int64_t{1});
  }
  e = error_of([&] { DatasetReader r(p); });
  EXPECT_NE(e.find(p.string() + ": dataset format version 1 (written by an older sfa, without checksums), this sfa "
                                "reads version 3 (regenerate it with this sfa datagen)"),
            std::string::npos)
      << e;

  write_small(p);
  const auto size = fs::file_size(p);
  const fs::path cut = temp_file("truncated.h5");
  {
    std::ifstream in(p, std::ios::binary);
    std::string bytes(size / 2, '\0');
    in.read(bytes.data(), bytes.size());
    std::ofstream(cut, std::ios::binary) << bytes;
  }
  e = error_of([&] {
    DatasetReader r(cut);
    r.read_episode(0);
  });
  EXPECT_NE(e.find(cut.string()), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;

  e = error_of([&] { DatasetReader r(temp_file("absent.h5")); });
  EXPECT_NE(e.find("missing or unreadable"), std::string::npos) << e;
  std::ofstream(cut) << "not hdf5 at all";
  e = error_of([&] { DatasetReader r(cut); });
  EXPECT_NE(e.find("not a readable HDF5 file"), std::string::npos) << e;
  e = error_of([&] { DatasetReader r(p, 3); });
  EXPECT_NE(e.find("does not divide"), std::string::npos) << e;
  fs::remove(p);
  fs::remove(cut);
}

TEST(DatasetErrors, ShapeMismatchNamesTheDataset) {
  const fs::path p = temp_file("shape.h5");
  write_small(p);
  {
    core::h5::Handle f(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    core::h5::Handle g(H5Gopen2(f.id(), "episodes/000003/step_1", H5P_DEFAULT), H5Gclose);
    H5Ldelete(g.id(), "points", H5P_DEFAULT);
    core::h5::write_dataset<float>(g.id(), "points", std::vector<float>(5 * 9), {5, 9}, "test");
  }
  const DatasetReader r(p);
  EXPECT_NO_THROW(r.read_step(0, 0));
  const std::string e = error_of([&] { r.read_step(0, 1); });
  EXPECT_NE(e.find("'points' has shape [5, 9], expected [4, 9]"), std::string::npos) << e;
  EXPECT_NE(e.find("step_1"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { r.read_step(0, 2); }).find("out of range"), std::string::npos);
  fs::remove(p);
}

TEST(DatasetWriter, RejectsEpisodesThatDoNotMatchTheHeader) {
  const fs::path p = temp_file("reject.h5");
  DatasetWriter w(p, small_header());
  EpisodeRecord e = small_episode();
  e.steps[0].points.pop_back();
  EXPECT_NE(error_of([&] { w.add_episode("x", e); }).find("step 0"), std::string::npos);
  e = small_episode();
  e.steps[1].history.labels[0] = 9;
  EXPECT_NE(error_of([&] { w.add_episode("y", e); }).find("label 9"), std::string::npos);
  fs::remove(p);
}

TEST(Downsample, FeaturesAverageAndLabelsVoteWithTiesToTheHigherLabel) {
  SparseVolume v;
  v.resolution = 4;
  v.ijk = {0, 0, 0, 1, 1, 1, 3, 3, 3};
  v.features = {1, 1, 0, 0, 0.2f, 0.4f, 0.6f, 1, 0, 1, 0, 0.4f, 0.6f, 0.8f, 1, 0, 0, 1, 1, 1, 1};
  const SparseVolume d = downsample_volume(v, 2);
  EXPECT_EQ(d.resolution, 2);
  ASSERT_EQ(d.ijk, std::vector<uint16_t>({0, 0, 0, 1, 1, 1}));
  const std::vector<float> expected = {1, 0.5f, 0.5f, 0, 0.3f, 0.5f, 0.7f, 1, 0, 0, 1, 1, 1, 1};
  ASSERT_EQ(d.features.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_FLOAT_EQ(d.features[i], expected[i]) << i;

  SparseVolume h;
  h.resolution = 4;
  h.ijk = {0, 0, 0, 0, 0, 1, 1, 0, 0, 3, 3, 3, 2, 2, 2};
  h.labels = {1, 2, 2, 1, 3};
  const SparseVolume hd = downsample_volume(h, 2);
  EXPECT_EQ(hd.ijk, std::vector<uint16_t>({0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(hd.labels, std::vector<uint8_t>({2, 3}));  // 2 beats 1 by votes; 1 vs 3 tie -> 3
  EXPECT_THROW(downsample_volume(h, 3), std::invalid_argument);

  const fs::path p = temp_file("down.h5");
  write_small(p);
  const DatasetReader r(p, 2);
  EXPECT_EQ(r.resolution(), 4);
  const StepRecord s = r.read_step(0, 0);
  EXPECT_EQ(s.voxels.resolution, 4);
  EXPECT_EQ(s.voxels.ijk, std::vector<uint16_t>({0, 0, 1, 3, 1, 2}));
  fs::remove(p);
}

TEST(DatasetCheck, ConsistentFilePassesAndBrokenFlowIsReported) {
  const fs::path p = temp_file("check.h5");
  write_small(p);
  CheckReport ok = check_dataset(p);
  EXPECT_TRUE(ok.ok()) << (ok.problems.empty() ? "" : ok.problems[0]);
  EXPECT_EQ(ok.steps, 2u);
  EpisodeRecord e = small_episode();
  e.steps[0].flow[6] = 0.3f;  // point 2 on the moved link: 0.3 != amount 0.25
  e.steps[0].flow[1] = 0.01f; // point 0 on the static base moves
  {
    DatasetWriter w(p, small_header());
    w.add_episode("000000", e);
    w.close();
  }
  const CheckReport bad = check_dataset(p);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.problems[0].find("2 points whose flow disagrees"), std::string::npos) << bad.problems[0];
  bool hold_reported = false;
  for (const auto& s : bad.problems) hold_reported |= s.find("hold label") != std::string::npos;
  EXPECT_TRUE(hold_reported);  // point 0 moves by 0.01 > epsilon but is marked hold
  fs::remove(p);
}

}  // namespace
}  // namespace sfa::datagen::dataset
