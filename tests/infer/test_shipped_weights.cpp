// The shipped checkpoints (weights/) and `sfa demo`: they load and agree on one grid, one learned step on a fixed
// procedural object gives the actions recorded in tests/data/shipped_weights_step.txt (a regression guard for
// the weights and the loop; regenerate with SFA_UPDATE_FIXTURES=1 after retraining), and the demo writes every file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"
#include "infer/default_config.h"
#include "infer/episode.h"
#include "tests/common/helpers.h"

using namespace sfa;
using namespace sfa::infer;

namespace {

const std::filesystem::path kWeights = std::filesystem::path(SFA_TEST_DATA) / ".." / ".." / "weights";
const std::filesystem::path kFixture = std::filesystem::path(SFA_TEST_DATA) / "shipped_weights_step.txt";

}  // namespace

TEST(ShippedWeights, LoadAndShareTheCpuSmallGrid) {
  const InferenceNets nets = load_inference_nets(kWeights);
  EXPECT_EQ(nets.grid().resolution, 48);
  EXPECT_EQ(nets.grid().extent, 3.0f);
  EXPECT_EQ(nets.grid().min[0], -1.5f);
}

TEST(ShippedWeights, OneLearnedStepGivesTheRecordedAction) {
  const std::filesystem::path dir = sfa::testing::fresh_temp_dir("shipped", "step");
  const datagen::ArticulatedObject obj =
      datagen::load_object(datagen::procedural::generate_object("Microwave", 1, dir, true));
  EpisodeOptions opt;
  apply_datagen_config(default_datagen_config(), opt);
  opt.steps = 1;
  opt.seed = 0;
  const EpisodeResult r = run_episode(obj, load_inference_nets(kWeights), opt);
  ASSERT_EQ(r.steps.size(), 1u);
  const StepRecord& s = r.steps[0];
  const float got[9] = {s.hold_point.x(), s.hold_point.y(), s.hold_point.z(), s.push_point.x(), s.push_point.y(),
                        s.push_point.z(), s.push_direction.x(), s.push_direction.y(), s.push_direction.z()};
  if (std::getenv("SFA_UPDATE_FIXTURES")) {
    std::ofstream out(kFixture);
    out << "# hold xyz, push xyz, push direction xyz of step 1: sfa infer --procedural Microwave --object-seed 1 "
           "--seed 0 with weights/ (tests/infer/test_shipped_weights.cpp)\n";
    out.precision(9);
    for (float g : got) out << g << "\n";
  }
  std::ifstream in(kFixture);
  ASSERT_TRUE(in) << kFixture << " is missing (SFA_UPDATE_FIXTURES=1 writes it)";
  std::string comment;
  std::getline(in, comment);
  for (int i = 0; i < 9; ++i) {
    float want = 0;
    ASSERT_TRUE(in >> want) << kFixture << ": value " << i;
    EXPECT_NEAR(got[i], want, 1e-4) << "value " << i << " (hold xyz, push xyz, direction xyz)";
  }
}

TEST(Demo, OneStepWritesEveryFile) {
  const std::filesystem::path out = sfa::testing::fresh_temp_dir("shipped", "demo") / "demo-out";
  const std::string cmd = std::string(SFA_BINARY) + " demo --steps 1 --quiet --weights " + kWeights.string() +
                          " --out " + out.string() + " > " + out.string() + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* f : {"model.urdf", "steps.json", "result.png", "meshes"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  std::ifstream in(out / "steps.json");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"t\": 1"), std::string::npos);
  EXPECT_EQ(text.str().find("\"t\": 2"), std::string::npos);
}
