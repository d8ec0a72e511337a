#pragma once
// The one progress bar of the program: a run's simulated time, a sweep's cases, a sequence's
// frames, each as "[#########                     ]  30%  DETAIL  eta 4.2 s" on stderr.
//
// On a terminal the line is redrawn in place, at most every 0.1 s and only once the work has
// taken 0.5 s (a short run finishes before a bar would help), and wiped when done. Elsewhere
// (a log file, Slurm's output) a line is written every `log_every` seconds, or never.

#include <chrono>
#include <string>

namespace formation {

class ProgressBar {
 public:
  /// `enabled` false: nothing is ever shown. `log_every` > 0: away from a terminal, a line that
  /// often [s]; 0: nothing away from a terminal.
  explicit ProgressBar(bool enabled, double log_every = 0.0);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Whether Update would draw now: check it before making an expensive `detail`.
  bool Due() const;
  /// Shows `fraction` (0..1) done, with `detail` ("t = 3.0 / 10.0 s"), when Due.
  void Update(double fraction, const std::string& detail);
  /// Wipes a bar drawn on the terminal; the next Update draws again.
  void Finish();

  /// Seconds since the bar was made.
  double Elapsed() const;

 private:
  bool terminal_ = false;
  double log_every_ = 0.0;  // [s]; 0: silent away from a terminal
  bool shown_ = false;
  double last_shown_ = 0.0;  // [s] since the start
  std::chrono::steady_clock::time_point start_;
};

}  // namespace formation
