// Whole `sfa datagen` runs: thread-count independence, resume after a SIGKILL, failure counting, split seeds.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "datagen/dataset/reader.h"
#include "datagen/episodes/datagen_job.h"
#include "datagen/episodes/object_sources.h"
#include "tests/common/helpers.h"

extern char** environ;

namespace sfa::datagen {
namespace {

namespace fs = std::filesystem;

const char* kTinyConfig =
    "episode: {steps: 3}\n"
    "cameras: {width: 80, height: 80}\n"
    "observation: {points: 256, downsample_leaf: 0.04, downsample_target_points: 3000}\n"
    "grid: {resolution: 24}\n"
    "history: {leaf: 0.02}\n";

fs::path write_config(const fs::path& dir) {
  const fs::path p = dir / "tiny.yaml";
  std::ofstream(p) << kTinyConfig;
  return p;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void expect_same_volume(const dataset::SparseVolume& a, const dataset::SparseVolume& b) {
  EXPECT_EQ(a.resolution, b.resolution);
  EXPECT_EQ(a.ijk, b.ijk);
  EXPECT_EQ(a.features, b.features);
  EXPECT_EQ(a.labels, b.labels);
}

void expect_same_dataset(const fs::path& pa, const fs::path& pb) {
  const dataset::DatasetReader a(pa), b(pb);
  EXPECT_EQ(a.header().config_yaml, b.header().config_yaml);
  ASSERT_EQ(a.num_episodes(), b.num_episodes());
  for (size_t e = 0; e < a.num_episodes(); ++e) {
    EXPECT_EQ(a.episode_name(e), b.episode_name(e));
    const dataset::EpisodeRecord x = a.read_episode(e), y = b.read_episode(e);
    EXPECT_EQ(x.object_id, y.object_id);
    EXPECT_EQ(x.seed, y.seed);
    EXPECT_EQ(x.q, y.q);
    ASSERT_EQ(x.steps.size(), y.steps.size());
    for (size_t t = 0; t < x.steps.size(); ++t) {
      EXPECT_EQ(x.steps[t].points, y.steps[t].points);
      EXPECT_EQ(x.steps[t].flow, y.steps[t].flow);
      EXPECT_EQ(x.steps[t].flow_all, y.steps[t].flow_all);
      EXPECT_EQ(x.steps[t].label, y.steps[t].label);
      expect_same_volume(x.steps[t].voxels, y.steps[t].voxels);
      expect_same_volume(x.steps[t].history, y.steps[t].history);
    }
  }
}

DatagenJob tiny_job(const fs::path& dir, const std::string& out, size_t count, int threads) {
  DatagenJob job;
  job.config = write_config(dir);
  job.objects = "procedural:train";
  job.count = count;
  job.out = dir / out;
  job.seed = 42;
  job.threads = threads;
  job.progress = false;
  return job;
}

// Runs only inside the child process that DatagenJob.KilledRunResumesToTheSameFile starts and kills.
TEST(DatagenJobChild, RunFromEnvironment) {
  const char* dir = std::getenv("SFA_TEST_DATAGEN_CHILD_DIR");
  if (!dir) GTEST_SKIP() << "helper of DatagenJob.KilledRunResumesToTheSameFile (runs in its child process)";
  run_datagen(tiny_job(dir, "killed.h5", 10, 1));
}

TEST(DatagenJob, KilledRunResumesToTheSameFileAsACleanRunWithAnyThreadCount) {
  const fs::path dir = sfa::testing::fresh_temp_dir("datagen", "resume");
  const DatagenResult clean = run_datagen(tiny_job(dir, "clean.h5", 10, 2));
  EXPECT_EQ(clean.episodes, 10u);
  EXPECT_EQ(clean.failed, 0u);
  EXPECT_FALSE(fs::exists(dir / "clean.h5.partial"));

  // The child runs the same job into killed.h5; SIGKILL it once the first episode has landed.
  const std::string env_dir = "SFA_TEST_DATAGEN_CHILD_DIR=" + dir.string();
  std::vector<char*> env;
  for (char** e = environ; *e; ++e) env.push_back(*e);
  env.push_back(const_cast<char*>(env_dir.c_str()));
  env.push_back(nullptr);
  std::string self = fs::read_symlink("/proc/self/exe").string(), filter = "--gtest_filter=DatagenJobChild.*";
  char* argv[] = {self.data(), filter.data(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv, env.data()), 0);
  const fs::path shards = dir / "killed.h5.partial" / "episodes";
  const auto landed = [&] {
    size_t n = 0;
    std::error_code ec;
    for (fs::directory_iterator it(shards, ec), end; !ec && it != end; it.increment(ec))
      n += it->path().extension() == ".h5";
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (landed() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it could be killed";
  const size_t done_before = landed();
  ASSERT_GE(done_before, 1u);
  ASSERT_LT(done_before, 10u);
  ASSERT_FALSE(fs::exists(dir / "killed.h5"));

  const DatagenResult resumed = run_datagen(tiny_job(dir, "killed.h5", 10, 1));
  EXPECT_EQ(resumed.resumed, done_before);
  EXPECT_EQ(resumed.episodes, 10u);
  EXPECT_FALSE(fs::exists(dir / "killed.h5.partial"));
  expect_same_dataset(dir / "clean.h5", dir / "killed.h5");
  EXPECT_TRUE(read_bytes(dir / "clean.h5") == read_bytes(dir / "killed.h5")) << "files differ byte-wise";
  fs::remove_all(dir);
}

TEST(DatagenJob, ResumeWithOtherParametersAndExistingOutputAreRefused) {
  const fs::path dir = sfa::testing::fresh_temp_dir("datagen", "refuse");
  DatagenJob job = tiny_job(dir, "a.h5", 2, 1);
  fs::create_directories(dir / "a.h5.partial");
  std::ofstream(dir / "a.h5.partial" / "job.yaml") << "objects: something else\n";
  try {
    run_datagen(job);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("other parameters"), std::string::npos) << e.what();
  }
  fs::remove_all(dir / "a.h5.partial");
  run_datagen(job);
  try {
    run_datagen(job);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(DatagenJob, FailingObjectsAreSkippedAndCounted) {
  const fs::path dir = sfa::testing::fresh_temp_dir("datagen", "failures");
  const fs::path objects = dir / "objects";
  fs::create_directories(objects / "broken");
  std::ofstream(objects / "broken" / "mobility.urdf") << "<robot name='x'><link name=";  // malformed XML
  DatagenJob job = tiny_job(dir, "f.h5", 0, 1);
  job.objects = objects.string();
  const DatagenResult r = run_datagen(job);
  EXPECT_EQ(r.episodes, 0u);
  EXPECT_EQ(r.failed, 1u);
  const std::string notes = read_bytes(dir / "f.h5.failed.txt");
  EXPECT_NE(notes.find("broken"), std::string::npos) << notes;
  EXPECT_EQ(dataset::DatasetReader(dir / "f.h5").num_episodes(), 0u);
  fs::remove_all(dir);
}

TEST(EpisodeSources, SplitsUseDisjointSeedsAndTheirCategories) {
  const auto train = plan_episode_sources("procedural:train", 30, 1, "");
  const auto val = plan_episode_sources("procedural:train", 30, 1, "val");
  const auto test = plan_episode_sources("procedural:unseen", 14, 1, "");
  std::set<uint64_t> train_seeds;
  for (const auto& s : train) {
    EXPECT_EQ(s.split, "train");
    EXPECT_EQ(s.object_seed >> 62, 0u);
    train_seeds.insert(s.object_seed);
  }
  EXPECT_EQ(train_seeds.size(), 30u);
  for (const auto& s : val) {
    EXPECT_EQ(s.split, "val");
    EXPECT_EQ(s.object_seed >> 62, 1u);
    EXPECT_FALSE(train_seeds.count(s.object_seed));
  }
  std::set<std::string> unseen;
  for (const auto& s : test) {
    EXPECT_EQ(s.split, "test");
    EXPECT_EQ(s.object_seed >> 62, 2u);
    unseen.insert(s.category);
  }
  EXPECT_EQ(unseen.size(), 7u);
  EXPECT_TRUE(unseen.count("Dishwasher"));
  EXPECT_FALSE(unseen.count("StorageFurniture"));
  EXPECT_EQ(train[3].category, train[13].category);
  EXPECT_THROW(plan_episode_sources("procedural:everything", 3, 0, ""), std::invalid_argument);
  EXPECT_THROW(plan_episode_sources("procedural:train", 3, 0, "holdout"), std::invalid_argument);
  EXPECT_THROW(plan_episode_sources("/nonexistent_dir", 3, 0, ""), std::invalid_argument);
}

}  // namespace
}  // namespace sfa::datagen
