// Mutation test of the datagen config reader: seeded mutations of configs/datagen/cpu-small.yaml (bytes, lines,
// "nan", "1e400", deep YAML nesting, ...) parse or fail with one clean error; never a signal or a hang.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "datagen/episodes/datagen_config.h"
#include "tests/common/mutation_run.h"

namespace sfa::datagen {
namespace {

TEST(ConfigMutation, DatagenConfigMutationsParseOrFailCleanly) {
  std::stringstream text;
  text << std::ifstream(std::string(SFA_TEST_DATA) + "/../../configs/datagen/cpu-small.yaml").rdbuf();
  ASSERT_FALSE(text.str().empty());
  const auto start = std::chrono::steady_clock::now();
  const sfa::testing::MutationOutcome o = sfa::testing::run_text_mutations(
      text.str(), 1200, 14, [](const std::string& t) { parse_datagen_config(t, "cpu-small.yaml"); });
  EXPECT_EQ(o.parsed + o.refused, 1200);
  EXPECT_GT(o.refused, 300);
  // A hang ends at ctest's per-test timeout; the time is printed, not asserted (it depends on the machine's load).
  std::printf("%s: %.1f s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace
}  // namespace sfa::datagen
