// Every file in configs/ loads through the loader that production uses (a broken preset fails here, not in a
// user's run), and the presets hold the values their names promise.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "datagen/episodes/datagen_config.h"
#include "models/model_config.h"
#include "train/train_config.h"

using namespace sfa;
namespace fs = std::filesystem;

namespace {

const fs::path kConfigs = fs::path(SFA_TEST_DATA) / ".." / ".." / "configs";

// Loads every file of configs/<tool>/ with `load`; fails on a file another folder's loader would need, and
// returns how many were loaded.
template <class Load>
int load_all(const std::string& tool, Load load) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kConfigs / tool)) {
    const fs::path p = entry.path();
    EXPECT_EQ(p.extension(), ".yaml") << p << ": configs/ holds YAML configs only";
    try {
      load(p);
      ++n;
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
  return n;
}

TEST(Configs, EveryFolderIsATool) {
  std::vector<std::string> tools;
  for (const auto& entry : fs::directory_iterator(kConfigs)) tools.push_back(entry.path().filename().string());
  std::sort(tools.begin(), tools.end());
  EXPECT_EQ(tools, (std::vector<std::string>{"datagen", "models", "train"}));
}

TEST(Configs, EveryDatagenConfigLoads) {
  std::map<std::string, datagen::DatagenConfig> by_name;
  EXPECT_EQ(load_all("datagen", [&](const fs::path& p) { by_name[p.stem()] = datagen::load_datagen_config(p); }), 2);
  ASSERT_TRUE(by_name.count("paper") && by_name.count("cpu-small"));
  EXPECT_EQ(by_name["paper"].observation.num_points, 2048);  // n (paper)
  EXPECT_EQ(by_name["paper"].grid.resolution, 96);           // v (paper)
  EXPECT_EQ(by_name["paper"].cameras.num_cameras, 4);        // K (paper)
  EXPECT_EQ(by_name["paper"].episode.steps, 5);              // T (paper)
  EXPECT_EQ(by_name["cpu-small"].observation.num_points, 1024);
}

TEST(Configs, EveryModelPresetLoadsAndValidates) {
  std::map<std::string, models::ModelPreset> by_name;
  EXPECT_EQ(load_all("models", [&](const fs::path& p) { by_name[p.stem()] = models::load_model_preset(p.string()); }), 2);
  ASSERT_TRUE(by_name.count("paper") && by_name.count("cpu-small"));
  for (const auto& [name, preset] : by_name)
    for (models::NetKind k : {models::NetKind::Hold, models::NetKind::Push, models::NetKind::Aggregation,
                              models::NetKind::Joint})
      EXPECT_NO_THROW(preset.get(k).validate(name)) << name << " " << models::net_kind_name(k);
  EXPECT_EQ(by_name["paper"].aggregation.grid.resolution, 96);
}

TEST(Configs, EveryTrainConfigLoadsWithItsModelPreset) {
  std::map<std::string, train::TrainConfig> by_name;
  EXPECT_EQ(load_all("train", [&](const fs::path& p) { by_name[p.stem()] = train::load_train_config(p.string()); }),
            11);
  for (const std::string net : {"action", "aggregation", "joint"})
    for (const std::string preset : {"cpu-small", "paper"}) {
      const std::string name = net + "-" + preset;
      ASSERT_TRUE(by_name.count(name)) << name;
      EXPECT_EQ(fs::path(by_name[name].model_preset).filename(), preset + ".yaml") << name;
    }
  // The shipped weights' recipe (scripts/train-default.sh) trains the cpu-small nets.
  for (const std::string net : {"action", "aggregation", "joint"}) {
    ASSERT_TRUE(by_name.count(net + "-default")) << net;
    EXPECT_EQ(fs::path(by_name[net + "-default"].model_preset).filename(), "cpu-small.yaml") << net;
  }
  EXPECT_EQ(by_name["action-default"].action.push_target, train::PushTarget::Canonical);
  // The two augmentation experiments (docs/training.md) differ from the shipped recipe in those keys only.
  EXPECT_EQ(by_name["action-default"].augment.scale_xyz, 0.0);
  EXPECT_FALSE(by_name["action-default"].augment.mirror_y);
  EXPECT_EQ(by_name["action-aug"].augment.scale_xyz, 0.3);
  EXPECT_TRUE(by_name["action-aug"].augment.mirror_y);
  EXPECT_TRUE(by_name["aggregation-mirror"].augment.mirror_y);
  EXPECT_EQ(by_name["action-paper"].action.push_target, train::PushTarget::Move);
  EXPECT_EQ(by_name["action-paper"].action.push_moving_weight, 1.0);
  EXPECT_EQ(by_name["joint-paper"].joint.type_pos_weight, 1.0);
}

}  // namespace
