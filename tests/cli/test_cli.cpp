// The `sfa` executable as a user meets it: help, version, unknown commands, exit codes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

namespace {
struct Result {
  int status;
  std::string output;
};
Result run(const std::string& args) {
  const std::string cmd = std::string(SFA_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
}  // namespace

TEST(Cli, HelpListsSubcommands) {
  const Result r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("Subcommands:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("info"), std::string::npos) << r.output;
}

TEST(Cli, VersionPrintsVersion) {
  const Result r = run("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.output.rfind("sfa 0.", 0), 0u) << r.output;
}

TEST(Cli, NoSubcommandOrUnknownOneFails) {
  EXPECT_NE(run("").status, 0);
  const Result r = run("frobnicate");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("frobnicate"), std::string::npos) << r.output;
}

TEST(Cli, SubcommandHelp) {
  const Result r = run("info --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("build configuration"), std::string::npos) << r.output;
}

TEST(Cli, InfoReportsThreadsAndSimd) {
  const Result r = run("info");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("openmp_max_threads"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("build release"), std::string::npos) << r.output;
}
