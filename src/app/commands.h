#pragma once
// The `formation` command line's subcommands, as plain functions that main() calls. Each
// returns the process exit code; bad input is thrown as InputError for main() to report.

#include <atomic>
#include <optional>
#include <string>

namespace formation {

/// Exit codes of the `formation` command.
enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 1,     ///< a scene, option or file was wrong; nothing was run
  kExitUnstable = 3,     ///< the run went non-finite or diverged; the log so far is kept
  kExitWriteFailed = 4,  ///< an output could not be written
  kExitInterrupted = 130,
};

/// Options of `formation run`.
struct RunCommandOptions {
  std::string scene_path;
  std::string backend = "ideal";
  std::string out_dir;                 ///< "" = runs/<scene file stem>
  std::optional<double> duration;      ///< overrides time.duration [s]
  std::optional<double> dt;            ///< overrides time.dt [s]
  std::optional<double> log_every;     ///< overrides time.log_every [s]
  bool force = false;                  ///< overwrite a directory that holds a run
  bool quiet = false;                  ///< no progress bar, no result line
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation run`: simulates a scene and writes trajectory.csv, summary.json and scene.yaml.
int RunCommand(const RunCommandOptions& options);

/// `formation validate`: loads and checks a scene, prints what it holds and any warnings.
int ValidateCommand(const std::string& scene_path);

/// `formation plot`: draws the figures of a run directory (PNG) with matplotlib.
int PlotCommand(const std::string& run_dir);

}  // namespace formation
