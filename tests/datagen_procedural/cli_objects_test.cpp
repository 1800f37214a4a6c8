// `sfa objects ...` end to end through the built executable.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {
namespace fs = std::filesystem;

struct SfaRun {
  int status;
  std::string output;  // stdout + stderr
};

// This suite does not depend on the `sfa` target (tests/CMakeLists.txt builds datagen suites on their own); the
// full build makes it before ctest runs.
#define REQUIRE_SFA_BINARY()                                                                        \
  if (!fs::exists(SFA_BINARY)) GTEST_SKIP() << "sfa executable not built yet: " << SFA_BINARY

SfaRun run_sfa(const std::string& args) {
  const std::string cmd = std::string("\"") + SFA_BINARY + "\" " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  SfaRun r{-1, ""};
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int st = pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

TEST(ObjectsCli, CategoriesListsAllSeventeenWithSplitAndJointTypes) {
  REQUIRE_SFA_BINARY();
  const SfaRun r = run_sfa("objects categories");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"StorageFurniture", "Scissors", "FoldingChair", "KitchenPot", "Refrigerator", "Safe",
                           "Knife", "TrashCan", "Laptop", "Box", "Dishwasher", "Kettle", "Eyeglasses", "Lighter",
                           "Microwave", "Pliers", "Table"})
    EXPECT_NE(r.output.find(std::string("\n") + name + " "), std::string::npos) << name;
  EXPECT_NE(r.output.find("Dishwasher        unseen  2-3    door: revolute, rack: prismatic"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("KitchenPot        train   1      lid: prismatic"), std::string::npos) << r.output;
}

TEST(ObjectsCli, GenerateWritesOneFolderPerObjectAndReportsProgress) {
  REQUIRE_SFA_BINARY();
  const fs::path out = fs::temp_directory_path() / ("sfa_objects_cli_" + std::to_string(::getpid()));
  fs::remove_all(out);
  SfaRun r = run_sfa("objects generate --category Microwave --count 3 --seed 10 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (int s : {10, 11, 12}) EXPECT_TRUE(fs::exists(out / ("Microwave_" + std::to_string(s)) / "mobility.urdf"));
  EXPECT_NE(r.output.find("[3/3]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("door:revolute"), std::string::npos) << r.output;
  // Resuming keeps what exists.
  r = run_sfa("objects generate --category Microwave --count 3 --seed 10 --out " + out.string());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("exists, kept"), std::string::npos) << r.output;
  r = run_sfa("objects generate --split unseen --count 1 --seed 0 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  int unseen = 0;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string().find("_0") != std::string::npos) ++unseen;
  EXPECT_EQ(unseen, 7);
  fs::remove_all(out);
}

TEST(ObjectsCli, BadArgumentsFailWithOneClearMessage) {
  REQUIRE_SFA_BINARY();
  SfaRun r = run_sfa("objects generate --category Toaster --out /tmp/sfa_never_written");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("unknown object category 'Toaster'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/sfa_never_written/Toaster_0"));
  r = run_sfa("objects generate --split everything --out /tmp/sfa_never_written");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("unknown split 'everything'"), std::string::npos) << r.output;
  r = run_sfa("objects generate --out /tmp/sfa_never_written");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("exactly one of --category"), std::string::npos) << r.output;
}

}  // namespace
