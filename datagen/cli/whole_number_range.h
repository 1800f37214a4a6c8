// CLI11 validator for size / count options: the text must be a whole number in [lo, hi]. Checked on the text,
// before CLI11 converts it: CLI11 reads "-3" into a size_t as 2^64 - 3, and its Range prints "16.000000".
#pragma once
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace sfa {

inline CLI::Validator whole_number_range(long double lo, long double hi) {
  const auto text = [](long double v) { return std::to_string(static_cast<unsigned long long>(v)); };
  const std::string range = text(lo) + ".." + text(hi);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        errno = 0;
        char* end = nullptr;
        const long double v = std::strtold(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || errno == ERANGE || v != std::floor(v) || v < lo || v > hi)
          return "'" + s + "' is not a whole number in " + range;
        return "";
      },
      "INT in " + range);
}

}  // namespace sfa
