// Progress lines on stderr for long jobs (datagen, training): on a terminal one line redrawn in place (at most
// every 0.2 s), otherwise (a log file) a new line at most every 5 s, so logs stay short. Plus the duration format
// of their ETAs.
#pragma once
#include <chrono>
#include <string>

namespace sfa::core {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  bool enabled() const { return enabled_; }
  // True when a call to show() now would print (callers skip building the text otherwise).
  bool due() const;
  // Shows `text` as the current state; `final` always prints and ends the line.
  void show(const std::string& text, bool final = false);
  // Ends the progress line, prints `line` on its own (also when disabled: warnings must not vanish); the
  // progress continues below.
  void message(const std::string& line);

 private:
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point last_{};
  bool printed_ = false, open_ = false;
};

std::string format_duration(double seconds);  // "1:02:03" / "02:03"; negative or non-finite reads 00:00

}  // namespace sfa::core
