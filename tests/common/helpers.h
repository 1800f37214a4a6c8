// Two helpers many suites need: the message a call throws, and a fresh scratch folder.
#pragma once
#include <unistd.h>

#include <exception>
#include <filesystem>
#include <functional>
#include <string>

namespace sfa::testing {

// What `f` throws (any std::exception's what()), or "" when it returns normally.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// An empty folder <tmp>/sfa_test_<suite>_<name>_<pid>, emptied first if a previous run left it. The pid keeps
// two runs apart, the suite keeps two suites' same-named cases apart under `ctest -j`.
inline std::filesystem::path fresh_temp_dir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("sfa_test_" + suite + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace sfa::testing
