// Mutation test of the training config reader: seeded mutations of configs/train/aggregation-cpu-small.yaml parse
// or fail with one clean error; never a signal or a hang.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tests/common/mutation_run.h"
#include "train/train_config.h"

namespace sfa::train {
namespace {

TEST(ConfigMutation, TrainConfigMutationsParseOrFailCleanly) {
  const std::string dir = std::string(SFA_TEST_DATA) + "/../../configs/train";
  std::stringstream text;
  text << std::ifstream(dir + "/aggregation-cpu-small.yaml").rdbuf();
  ASSERT_FALSE(text.str().empty());
  const auto start = std::chrono::steady_clock::now();
  const sfa::testing::MutationOutcome o = sfa::testing::run_text_mutations(
      text.str(), 1200, 15, [&](const std::string& t) { parse_train_config(t, "aggregation-cpu-small.yaml", dir); });
  EXPECT_EQ(o.parsed + o.refused, 1200);
  EXPECT_GT(o.refused, 300);
  // A hang ends at ctest's per-test timeout; the time is printed, not asserted (it depends on the machine's load).
  std::printf("%s: %.1f s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace
}  // namespace sfa::train
