#include "train/progress.h"

#include <cstdio>

namespace sfa::train {

ProgressBar::ProgressBar(bool enabled, int64_t total_steps, int64_t first_step)
    : line_(enabled), total_(total_steps), first_(first_step) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void ProgressBar::update(int64_t epoch, int64_t epochs, int64_t step, double loss, int64_t samples) {
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  const double inst = dt > 0 ? samples / dt : 0;
  rate_ = rate_ == 0 ? inst : 0.8 * rate_ + 0.2 * inst;  // smoothed: one slow step does not swing the ETA
  if (!line_.due()) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int64_t done = step - first_;
  const double eta = done > 0 ? elapsed / done * (total_ - step) : 0;
  constexpr int kWidth = 24;
  const int filled = total_ > 0 ? static_cast<int>(kWidth * step / total_) : kWidth;
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  char text[200];
  std::snprintf(text, sizeof text, "[%s] epoch %lld/%lld step %lld/%lld loss %.4g %.1f samples/s ETA %s", bar.c_str(),
                static_cast<long long>(epoch + 1), static_cast<long long>(epochs), static_cast<long long>(step),
                static_cast<long long>(total_), loss, rate_, core::format_duration(eta).c_str());
  line_.show(text);
}

void ProgressBar::message(const std::string& line) {
  if (line_.enabled()) line_.message(line);
}

}  // namespace sfa::train
