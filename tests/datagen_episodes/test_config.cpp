// The datagen YAML config: presets load, canonical YAML round-trips, bad keys/types are clear errors.
#include <gtest/gtest.h>

#include <cmath>

#include "datagen/episodes/datagen_config.h"

namespace sfa::datagen {
namespace {

const std::string kConfigs = std::string(SFA_TEST_DATA) + "/../../configs/datagen/";

std::string error_of(const std::string& yaml) {
  try {
    parse_datagen_config(yaml, "bad.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(DatagenConfig, PresetsHaveThePaperAndCpuValues) {
  const DatagenConfig paper = load_datagen_config(kConfigs + "paper.yaml");
  EXPECT_EQ(paper.grid.resolution, 96);
  EXPECT_EQ(paper.observation.num_points, 2048);
  EXPECT_EQ(paper.cameras.num_cameras, 4);
  EXPECT_EQ(paper.episode.steps, 5);
  EXPECT_NEAR(paper.episode.min_move_revolute, 15.0 * M_PI / 180.0, 1e-12);
  const DatagenConfig small = load_datagen_config(kConfigs + "cpu-small.yaml");
  EXPECT_EQ(small.grid.resolution, 48);
  EXPECT_EQ(small.episode.steps, 5);
  EXPECT_FLOAT_EQ(small.grid.extent, 3.0f);
  EXPECT_FLOAT_EQ(small.grid.min.x(), -1.5f);
}

TEST(DatagenConfig, CanonicalYamlRoundTrips) {
  const DatagenConfig a = load_datagen_config(kConfigs + "cpu-small.yaml");
  const std::string yaml = datagen_config_to_yaml(a);
  const DatagenConfig b = parse_datagen_config(yaml, "roundtrip");
  EXPECT_EQ(datagen_config_to_yaml(b), yaml);
  EXPECT_EQ(b.cameras.width, a.cameras.width);
  EXPECT_EQ(b.cameras.elevations_deg, a.cameras.elevations_deg);
  EXPECT_DOUBLE_EQ(b.episode.min_move_revolute, a.episode.min_move_revolute);
  EXPECT_FLOAT_EQ(b.observation.downsample.leaf_size, a.observation.downsample.leaf_size);
}

TEST(DatagenConfig, UnknownKeyNamesFileKeyAndLine) {
  const std::string e = error_of("episode:\n  steps: 5\n  stepz: 3\n");
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("episode.stepz"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(error_of("camera:\n  count: 4\n").find("'camera'"), std::string::npos);
}

TEST(DatagenConfig, WrongTypesAndRangesAreErrors) {
  std::string e = error_of("grid:\n  resolution: big\n");
  EXPECT_NE(e.find("grid.resolution"), std::string::npos) << e;
  EXPECT_NE(e.find("expected an integer"), std::string::npos) << e;
  e = error_of("cameras:\n  width: 4.5\n");
  EXPECT_NE(e.find("cameras.width"), std::string::npos) << e;
  e = error_of("episode:\n  initial_state: half\n");
  EXPECT_NE(e.find("closed' or 'random"), std::string::npos) << e;
  e = error_of("grid:\n  min: [1, 2]\n");
  EXPECT_NE(e.find("grid.min"), std::string::npos) << e;
  e = error_of("episode: [1, 2]\n");
  EXPECT_NE(e.find("must be a mapping"), std::string::npos) << e;
  e = error_of("episode:\n  steps: 0\n");
  EXPECT_NE(e.find("episode.steps"), std::string::npos) << e;
  EXPECT_NE(error_of("a: [").find("not valid YAML"), std::string::npos);
  try {
    load_datagen_config("/nonexistent/x.yaml");
    FAIL();
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("/nonexistent/x.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace sfa::datagen
