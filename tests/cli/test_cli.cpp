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
// `sfa args` through the shell, stdout and stderr together; `shell_prefix` runs first (e.g. "ulimit -v N; ").
Result run(const std::string& args, const std::string& shell_prefix = "") {
  const std::string cmd = shell_prefix + std::string(SFA_BINARY) + " " + args + " 2>&1";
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
  // sfa and this test are built with the same flags: release where NDEBUG is set, debug otherwise (the sanitizer
  // build, -O1 -g, keeps its asserts).
#ifdef NDEBUG
  EXPECT_NE(r.output.find("build release"), std::string::npos) << r.output;
#else
  EXPECT_NE(r.output.find("build debug"), std::string::npos) << r.output;
#endif
}

// Issue 14: every failure is one line "sfa: error: <what>" and a non-zero exit, never a hang or an abort.
namespace {
void expect_one_error_line(const Result& r, const std::string& part) {
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("sfa: error: ", 0), 0u) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "more than one line: " << r.output;
  EXPECT_NE(r.output.find(part), std::string::npos) << r.output;
}
const std::string kFixture = std::string(SFA_TEST_DATA) + "/objects/hinge_fixture";
}  // namespace

TEST(Cli, SizeAndCountOptionsAreBoundedWithOneLine) {
  expect_one_error_line(run("inspect " + kFixture + " --size 100000"),
                        "--size: '100000' is not a whole number in 16..1024 (see `sfa inspect --help`)");
  expect_one_error_line(run("datagen --config x.yaml --objects procedural:train --out x.h5 --count -3"),
                        "--count: '-3' is not a whole number in 0..1000000");
  expect_one_error_line(run("datagen --config x.yaml --objects procedural:train --out x.h5 --count 99999999999999999999"),
                        "--count: '99999999999999999999' is not a whole number in 0..1000000");
  expect_one_error_line(run("objects generate --split train --out x --count 0"), "'0' is not a whole number in 1..10000");
}

TEST(Cli, ParseErrorsAreOneLine) {
  expect_one_error_line(run("datagen --config a.yaml --objects b --out c.h5 --bogus"), "--bogus");
  expect_one_error_line(run("inspect"), "object_dir is required (see `sfa inspect --help`)");
}

TEST(Cli, FilesystemErrorsNameThePath) {
  const std::string file = ::testing::TempDir() + "sfa_cli_plain_file";
  FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  const Result r = run("objects generate --split train --out " + file + "/sub");
  expect_one_error_line(r, "sfa: error: " + file + "/sub: Not a directory (cannot create directories)");
  EXPECT_EQ(r.output.find("filesystem error"), std::string::npos) << r.output;
  std::remove(file.c_str());
}

#if !defined(__SANITIZE_ADDRESS__)  // ASan reserves terabytes of address space: no ulimit -v under it
TEST(Cli, OutOfMemoryIsAnErrorNotAnAbort) {
  // 400 MB of address space is too little for a 3072x3072 inspect image; the allocation fails inside OpenMP.
  const Result r = run("inspect " + kFixture + " --size 1024 --out " + ::testing::TempDir() + "sfa_oom.png",
                       "ulimit -v 400000; ");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("sfa: error: out of memory"), std::string::npos) << r.output;
}
#endif
