// The training progress bar (a core::ProgressLine): epoch, step, loss, samples/s and ETA.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

#include "core/progress.h"

namespace sfa::train {

class ProgressBar {
 public:
  ProgressBar(bool enabled, int64_t total_steps, int64_t first_step);
  // After step `step` (1-based count of steps done) of `total`, `samples` in the last step.
  void update(int64_t epoch, int64_t epochs, int64_t step, double loss, int64_t samples);
  void message(const std::string& line);  // ends the bar's line, prints `line`, the bar continues below
  double samples_per_second() const { return rate_; }

 private:
  core::ProgressLine line_;
  int64_t total_, first_;
  std::chrono::steady_clock::time_point start_, last_;
  double rate_ = 0;
};

}  // namespace sfa::train
