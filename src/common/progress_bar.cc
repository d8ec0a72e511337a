#include "common/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace formation {
namespace {

// Work shorter than this (wall time) finishes before a bar would help.
constexpr double kTerminalDelay = 0.5;  // [s]
// And then redrawn at most this often.
constexpr double kTerminalInterval = 0.1;  // [s]
constexpr int kWidth = 30;

}  // namespace

ProgressBar::ProgressBar(bool enabled, double log_every)
    : terminal_(enabled && isatty(STDERR_FILENO)),
      log_every_(enabled && !terminal_ ? log_every : 0.0),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { Finish(); }

double ProgressBar::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool ProgressBar::Due() const {
  if (!terminal_ && log_every_ <= 0.0) return false;
  const double elapsed = Elapsed();
  if (terminal_) return elapsed >= kTerminalDelay && elapsed >= last_shown_ + kTerminalInterval;
  return elapsed >= last_shown_ + log_every_;
}

void ProgressBar::Update(double fraction, const std::string& detail) {
  if (!Due()) return;
  const double elapsed = Elapsed();
  last_shown_ = elapsed;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(fraction * kWidth);
  const double remaining = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "%s[%.*s%*s] %3d%%  %s  eta %.1f s %s", terminal_ ? "\r" : "", filled,
               "##############################", kWidth - filled, "",
               static_cast<int>(fraction * 100.0), detail.c_str(), remaining,
               terminal_ ? "" : "\n");
  shown_ = terminal_;
}

void ProgressBar::Finish() {
  if (shown_) std::fprintf(stderr, "\r\033[K");
  shown_ = false;
}

}  // namespace formation
