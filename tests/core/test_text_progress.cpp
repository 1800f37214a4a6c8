// core/text_file.h and core/progress.h: whole-file reads with errors that name the path, atomic writes, the
// duration format of progress lines.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/progress.h"
#include "core/text_file.h"

namespace sfa::core {
namespace {

namespace fs = std::filesystem;

std::string error_of(const fs::path& p) {
  try {
    read_text(p);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(TextFile, WriteAtomicThenReadGivesTheBytesBack) {
  const fs::path dir = fs::temp_directory_path() / ("sfa_core_text_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string text = std::string("a\nb\0c", 5) + "\xff";
  write_text_atomic(dir / "f.txt", text);
  EXPECT_EQ(read_text(dir / "f.txt"), text);
  EXPECT_FALSE(fs::exists(dir / "f.txt.tmp"));
  write_text_atomic(dir / "f.txt", "second");  // replaces
  EXPECT_EQ(read_text(dir / "f.txt"), "second");
  EXPECT_EQ(error_of(dir / "none.txt"), (dir / "none.txt").string() + ": cannot read");
  EXPECT_EQ(error_of(dir), dir.string() + ": is a directory, not a file");
  fs::remove_all(dir);
}

TEST(Progress, DurationFormat) {
  EXPECT_EQ(format_duration(0), "00:00");
  EXPECT_EQ(format_duration(59.4), "00:59");
  EXPECT_EQ(format_duration(59.6), "01:00");
  EXPECT_EQ(format_duration(3599), "59:59");
  EXPECT_EQ(format_duration(3723), "1:02:03");
  EXPECT_EQ(format_duration(-5), "00:00");
  EXPECT_EQ(format_duration(std::nan("")), "00:00");
}

TEST(Progress, DisabledLineIsNeverDue) {
  ProgressLine off(false);
  EXPECT_FALSE(off.due());
  ProgressLine on(true);
  EXPECT_TRUE(on.due());  // nothing printed yet
}

}  // namespace
}  // namespace sfa::core
