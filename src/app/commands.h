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

/// Which scene, and the time settings the command line overrides.
struct SceneOptions {
  std::string scene_path;
  std::optional<double> duration;      ///< overrides time.duration [s]
  std::optional<double> dt;            ///< overrides time.dt [s]
  std::optional<double> log_every;     ///< overrides time.log_every [s]
};

/// Options of `formation run`.
struct RunCommandOptions {
  SceneOptions scene;
  std::string backend = "ideal";       ///< ideal | bullet
  std::string out_dir;                 ///< "" = runs/<scene file stem>
  bool force = false;                  ///< overwrite a directory that holds a run
  bool quiet = false;                  ///< no progress bar, no result line
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation run`: simulates a scene and writes trajectory.csv, summary.json and scene.yaml.
int RunCommand(const RunCommandOptions& options);

/// Options of `formation compare`.
struct CompareCommandOptions {
  SceneOptions scene;
  std::string out_dir;                 ///< "" = runs/<scene file stem>_compare
  bool force = false;
  bool quiet = false;
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation compare`: runs the scene on both backends into DIR/ideal and DIR/bullet and
/// writes comparison.csv and comparison.json, and prints a table.
int CompareCommand(const CompareCommandOptions& options);

/// `formation validate`: loads and checks a scene, prints what it holds and any warnings.
int ValidateCommand(const std::string& scene_path);

/// `formation plot`: draws the figures of a run directory (PNG) with matplotlib.
int PlotCommand(const std::string& run_dir);

}  // namespace formation
