// core/yaml_section.h: what the strict reader refuses (empty file, directory, duplicated key, wrong type, unknown
// key) and the exact messages, which name the file, the dotted key and the line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/yaml_section.h"
#include "tests/common/helpers.h"

namespace sfa::core {
namespace {

namespace fs = std::filesystem;

using sfa::testing::error_of;

TEST(Yaml, RefusesEmptyFilesDirectoriesAndDuplicatedKeys) {
  const fs::path dir = fs::temp_directory_path() / ("sfa_core_yaml_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "empty.yaml") << "";
  std::ofstream(dir / "comments.yaml") << "# nothing but a comment\n";
  std::ofstream(dir / "twice.yaml") << "a: 1\nb:\n  c: 2\n  c: 3\n";
  EXPECT_EQ(error_of([&] { load_yaml_file(dir / "empty.yaml"); }),
            (dir / "empty.yaml").string() + ": empty (no settings in the file)");
  EXPECT_EQ(error_of([&] { load_yaml_file(dir / "comments.yaml"); }),
            (dir / "comments.yaml").string() + ": empty (no settings in the file)");
  EXPECT_EQ(error_of([&] { load_yaml_file(dir); }), dir.string() + ": is a directory, not a file");
  EXPECT_EQ(error_of([&] { load_yaml_file(dir / "none.yaml"); }), (dir / "none.yaml").string() + ": cannot read");
  EXPECT_EQ(error_of([&] { load_yaml_file(dir / "twice.yaml"); }),
            (dir / "twice.yaml").string() + ": key 'b.c' (line 4): duplicated key");
  EXPECT_EQ(error_of([] { parse_yaml("a: [1, 2", "x.yaml"); }).rfind("x.yaml: not valid YAML: ", 0), 0u);
  fs::remove_all(dir);
}

TEST(Yaml, TypedGettersKeepDefaultsAndRejectWrongTypes) {
  YamlSection s(parse_yaml("n: 3\nx: 0.5\nflag: true\nname: cpu\nlist: [1, 2, 3]\nbig: 3000000000\n", "c.yaml"),
                "", "c.yaml");
  int n = 0, absent = 7;
  double x = 0;
  bool flag = false;
  std::string name;
  std::vector<float> list;
  s.get("n", n);
  s.get("x", x);
  s.get("flag", flag);
  s.get("name", name);
  s.get("absent", absent);
  s.get_list("list", list, 3);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(x, 0.5);
  EXPECT_TRUE(flag);
  EXPECT_EQ(name, "cpu");
  EXPECT_EQ(absent, 7);
  EXPECT_EQ(list, (std::vector<float>{1, 2, 3}));
  int big = 0;
  EXPECT_EQ(error_of([&] { s.get("big", big); }), "c.yaml: key 'big' (line 6): expected an integer, got '3000000000'");
  int64_t big64 = 0;
  s.get("big", big64);
  EXPECT_EQ(big64, 3000000000);
  EXPECT_EQ(error_of([&] { s.get("name", x); }), "c.yaml: key 'name' (line 4): expected a finite number, got 'cpu'");
  EXPECT_EQ(error_of([&] { s.get("list", n); }),
            "c.yaml: key 'list' (line 5): expected an integer, got a list or mapping");
  EXPECT_EQ(error_of([&] { s.get_list("list", list, 2); }), "c.yaml: key 'list' (line 5): expected 2 values, got 3");
  EXPECT_EQ(error_of([&] { s.get("x", flag); }), "c.yaml: key 'x' (line 2): expected true or false, got '0.5'");
  EXPECT_NO_THROW(s.finish());  // every key was asked for
}

TEST(Yaml, FinishNamesTheFirstUnknownKeyAndChildrenCarryTheirPath) {
  YamlSection top(parse_yaml("grid:\n  resolution: 48\n  extnt: 3\n", "m.yaml"), "", "m.yaml");
  YamlSection grid = top.child("grid");
  int v = 0;
  grid.get("resolution", v);
  EXPECT_EQ(v, 48);
  EXPECT_EQ(error_of([&] { grid.finish(); }), "m.yaml: key 'grid.extnt' (line 3): unknown key");
  EXPECT_EQ(error_of([&] { grid.check(v < 32, "resolution", "must be < 32"); }),
            "m.yaml: key 'grid.resolution' (line 2): must be < 32");
  EXPECT_EQ(error_of([&] { top.require("model"); }), "m.yaml: key 'model' (line 1): missing");
  EXPECT_EQ(error_of([] { YamlSection(parse_yaml("[1, 2]", "l.yaml"), "", "l.yaml"); }),
            "l.yaml: key '<root>' (line 1): must be a mapping");
}

}  // namespace
}  // namespace sfa::core
