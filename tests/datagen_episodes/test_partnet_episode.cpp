// A real PartNet-Mobility object through the whole pipeline: episode -> shard -> `check_dataset` passes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "datagen/dataset/inspect.h"
#include "datagen/episodes/datagen_job.h"
#include "datagen/episodes/object_sources.h"

namespace sfa::datagen {
namespace {

namespace fs = std::filesystem;

TEST(PartNetEpisode, RealObjectsGiveADatasetThatPassesCheck) {
  const fs::path root = fs::path(SFA_SHARED_DIR) / "partnet-mobility";
  if (!fs::is_directory(root)) GTEST_SKIP() << root << " is absent";
  const fs::path dir = fs::temp_directory_path() / ("sfa_test_partnet_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.yaml") << "episode: {steps: 2}\ncameras: {width: 80, height: 80}\n"
                                      "observation: {points: 256, downsample_leaf: 0.04, downsample_target_points: 3000}\n"
                                      "grid: {resolution: 24}\n";
  DatagenJob job;
  job.config = dir / "tiny.yaml";
  job.objects = root.string();
  job.count = 2;
  job.out = dir / "pm.h5";
  job.progress = false;
  const DatagenResult r = run_datagen(job);
  EXPECT_EQ(r.episodes + r.failed, 2u);
  EXPECT_GE(r.episodes, 1u);
  const dataset::CheckReport check = dataset::check_dataset(job.out);
  EXPECT_TRUE(check.ok()) << (check.problems.empty() ? "" : check.problems[0]);
  EXPECT_EQ(check.episodes, r.episodes);
  const dataset::DatasetSummary s = dataset::summarize_dataset(job.out);
  EXPECT_EQ(s.episodes_per_source.count("partnet-mobility"), 1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sfa::datagen
