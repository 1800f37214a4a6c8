#include "core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace sfa::core {

ProgressLine::ProgressLine(bool enabled) : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0) {}

bool ProgressLine::due() const {
  if (!enabled_) return false;
  if (!printed_) return true;
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count();
  return since >= (tty_ ? 0.2 : 5.0);
}

void ProgressLine::show(const std::string& text, bool final) {
  if (!enabled_ || (!final && !due())) return;
  if (tty_) std::fprintf(stderr, "\r%s%s", text.c_str(), final ? "\n" : "   ");
  else std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
  last_ = std::chrono::steady_clock::now();
  printed_ = true;
  open_ = tty_ && !final;
}

void ProgressLine::message(const std::string& line) {
  std::fprintf(stderr, "%s%s\n", open_ ? "\n" : "", line.c_str());
  std::fflush(stderr);
  open_ = false;
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) s = 0;
  const int64_t t = static_cast<int64_t>(std::lround(s));
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", static_cast<long long>(t / 3600),
                  static_cast<long long>(t / 60 % 60), static_cast<long long>(t % 60));
  else
    std::snprintf(buf, sizeof buf, "%02lld:%02lld", static_cast<long long>(t / 60), static_cast<long long>(t % 60));
  return buf;
}

}  // namespace sfa::core
