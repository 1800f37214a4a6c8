// Dataset schema: write/read round trip, damaged / wrong-version files, downsampling, and `check`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "datagen/dataset/downsample.h"
#include "datagen/dataset/h5_file.h"
#include "datagen/dataset/inspect.h"
#include "datagen/dataset/reader.h"
#include "datagen/dataset/writer.h"

namespace sfa::datagen::dataset {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("sfa_test_dataset_" + std::to_string(getpid()) + "_" + name);
}

DatasetHeader small_header(int resolution = 8) {
  DatasetHeader h;
  h.resolution = resolution;
  h.num_points = 4;
  h.num_cameras = 2;
  h.num_steps = 1;
  h.hold_epsilon = 1e-3f;
  h.config_yaml = "episode: {steps: 1}\n";
  h.git_revision = "abc1234";
  return h;
}

// Two links, joint 0 prismatic along +x moving link 1 by 0.25; points 0, 1 on the base, 2, 3 on link 1.
EpisodeRecord small_episode(int resolution = 8) {
  EpisodeRecord e;
  e.object_id = "Box_7";
  e.category = "Box";
  e.source = "procedural";
  e.split = "train";
  e.seed = 1234567890123ull;
  e.num_links = 2;
  e.joint_type = {1};
  e.joint_parent_link = {0};
  e.joint_child_link = {1};
  e.joint_lower = {0.0};
  e.joint_upper = {0.5};
  e.q = {0.0, 0.25};
  e.discovery_order = {0};
  for (int t = 0; t < 2; ++t) {
    StepRecord s;
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < kPointChannels; ++c) s.points.push_back(0.1f * i + 0.01f * c + t);
    s.link = {0, 0, 1, 1};
    s.label = {1, 1, static_cast<uint8_t>(t == 0 ? 1 : 2), static_cast<uint8_t>(t == 0 ? 1 : 2)};
    s.voxels.resolution = s.history.resolution = resolution;
    s.voxels.ijk = {0, 1, 2, static_cast<uint16_t>(resolution - 1), 3, 4};
    s.voxels.features = {1, 0.5f, -0.5f, 0.25f, 0.1f, 0.2f, 0.3f, 1, 0, 0, 1, 0.9f, 0.8f, 0.7f};
    s.history.ijk = {0, 1, 2, 1, 1, 1, static_cast<uint16_t>(resolution - 1), 3, 4};
    s.history.labels = {1, static_cast<uint8_t>(2 + t), 1};
    s.has_move = t == 0;
    if (s.has_move) {
      s.flow = {0, 0, 0, 0, 0, 0, 0.25f, 0, 0, 0.25f, 0, 0};
      s.hold = {1, 1, 0, 0};
      s.flow_all = s.flow;
      s.move.joint = 0;
      s.move.link = 1;
      s.move.label = 2;
      s.move.joint_type = 1;
      s.move.first_move = true;
      s.move.axis = {1, 0, 0};
      s.move.pivot = {0.5f, -0.25f, 0.125f};
      s.move.amount = 0.25;
      s.move.q_before = 0.0;
      s.move.q_after = 0.25;
    }
    e.steps.push_back(s);
  }
  return e;
}

void write_small(const fs::path& p, int resolution = 8) {
  DatasetWriter w(p, small_header(resolution));
  w.add_episode(episode_group_name(3), small_episode(resolution));
  w.close();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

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
    h5::Handle f(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    h5::write_attr(f.id(), "format_version", int64_t{99});
  }
  std::string e = error_of([&] { DatasetReader r(p); });
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("format version 99"), std::string::npos) << e;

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
    h5::Handle f(H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    h5::Handle g(H5Gopen2(f.id(), "episodes/000003/step_1", H5P_DEFAULT), H5Gclose);
    H5Ldelete(g.id(), "points", H5P_DEFAULT);
    h5::write_dataset<float>(g.id(), "points", std::vector<float>(5 * 9), {5, 9}, "test");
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
