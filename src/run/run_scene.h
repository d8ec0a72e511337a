#pragma once
// The run API: one call that builds a backend for a scene, simulates it and writes the run
// directory, used by the command line, the sweep runner and the Python bindings alike.
//
//   RunScene:      build the plant (bad input throws InputError; nothing written yet)
//                  -> prepare out_dir -> scene.yaml -> simulate into the logs and sinks
//                  -> summary.json, timing.json
//   CompareScene:  both plants first, then each run as above into out_dir/{ideal,bullet},
//                  then comparison.csv and comparison.json.
//
// Trouble during a run (numerical, an interrupt, a file that could not be written) comes back
// as the summary's status, never as an exception.

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "formation/laws.h"
#include "scene/scene.h"
#include "sim/comparison.h"
#include "sim/run_summary.h"
#include "sim/simulator.h"

namespace formation {

/// The most threads one run spreads a formation over: past the cores they only cost (4096
/// threads make a 2 s run take 24 s), and a typo of 10^6 would start that many.
constexpr int kMaxThreads = 256;
/// The most cases a sweep runs at once (`--jobs`).
constexpr int kMaxSweepJobs = 4096;

/// What RunScene writes into the run directory.
enum class RunOutputs {
  kLogs,     ///< scene.yaml, summary.json, timing.json, trajectory.csv and the backend's logs
  kSummary,  ///< scene.yaml, summary.json and timing.json only (and comparison.json, not .csv)
};

/// One run of a scene on a backend.
struct RunRequest {
  const Scene* scene = nullptr;  ///< must outlive the call
  std::string backend = "ideal";
  std::string out_dir;  ///< "" = nothing is written (results in memory only)
  RunOutputs outputs = RunOutputs::kLogs;
  /// Replace a run already in out_dir; without it such a directory is refused (InputError).
  bool overwrite = false;
  /// Also receive every logged sample; closed at the end (a failure is status write_failed).
  std::vector<TrajectorySink*> sinks;
  /// Keep the backend's own logs (tracker.csv's columns) in memory, in RunResult::logs.
  bool keep_logs_in_memory = false;
  /// Called once everything is checked and the directory prepared, just before simulating,
  /// with the backend's start warnings.
  std::function<void(const std::vector<std::string>& start_warnings)> started;
  /// Called now and then with the fraction of the run done.
  std::function<void(double fraction)> progress;
  const std::atomic<bool>* stop_requested = nullptr;  ///< set (by a signal) to stop early
  /// Threads for one large formation's per-robot work (the ideal backend's law and plant, the
  /// Bullet backend's worlds), ≥ 1; the results are the same bytes for any count.
  int threads = 1;
  /// Laws given with this run by name (Python laws), used before the registry's.
  std::map<std::string, LawFactory> laws;
};

/// How a run went.
struct RunResult {
  RunSummary summary;              ///< status, metrics, warnings (scene's, start, run), wall times
  size_t start_warning_count = 0;  ///< how many of summary.warnings, after the scene's, came
                                   ///< before the run (start warnings)
  /// The backend's own logs by name ("tracker"), with RunRequest::keep_logs_in_memory.
  std::map<std::string, LogTable> logs;
};

/// Replaces some robots' commands at one control instant, after their laws computed them and
/// before they are broadcast: (t, the robots [begin, end) just computed, their commands).
using CommandOverride = std::function<void(double t, int begin, int end, Commands* commands)>;

/// A RunScene one pass of the step loop at a time (sim/simulator.h), for driving a run from
/// outside (Python's Simulation): made, it has checked everything and prepared the directory;
/// Finish closes the logs and writes the summary.
class SteppedRun {
 public:
  /// Throws InputError like RunScene, before anything is written.
  explicit SteppedRun(const RunRequest& request);
  ~SteppedRun();
  SteppedRun(SteppedRun&&) noexcept;

  /// True once the run is over (its last step, a status that is not ok, or Finish).
  bool done() const;
  /// One pass at the next control instant; `commands` (may be null) replaces chosen robots'
  /// commands there. Must not be called once done().
  void Step(const CommandOverride& commands = nullptr);
  /// The run's changing state and the true robot states; null when it could not start (its
  /// directory could not be written: Finish says why).
  const RunState* state() const;
  const RobotStates* truth() const;
  const FormationController& controller() const;
  /// Ends it early: Finish then reports `status` and `message`.
  void Stop(RunStatus status, const std::string& message);
  /// Closes the logs and writes summary.json and timing.json. Once.
  RunResult Finish();

  struct Impl;
  explicit SteppedRun(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

/// Runs request.scene on request.backend. Throws InputError, before anything is written, for
/// threads outside [1, kMaxThreads], an unknown backend, a scene the backend cannot run, logs that would not fit on the disk or
/// an out_dir that already holds a run (without overwrite).
RunResult RunScene(const RunRequest& request);

/// Backends on one scene, and how each differs from the first.
struct CompareRequest {
  const Scene* scene = nullptr;  ///< must outlive the call
  /// Two or more, each once; the first is the reference the others are compared against.
  std::vector<std::string> backends = {"ideal", "bullet"};
  std::string out_dir;           ///< "" = nothing is written
  RunOutputs outputs = RunOutputs::kLogs;
  bool overwrite = false;  ///< replace a comparison already in out_dir
  /// Per backend name: sinks that also receive its samples (as RunRequest::sinks).
  std::map<std::string, std::vector<TrajectorySink*>> sinks;
  bool keep_logs_in_memory = false;  ///< as RunRequest's, into each RunResult
  std::function<void(const std::string& backend, const std::vector<std::string>&)> started;
  std::function<void(const std::string& backend, double fraction)> progress;
  /// Called when each backend's run is over.
  std::function<void(const std::string& backend, const RunResult& result)> finished;
  const std::atomic<bool>* stop_requested = nullptr;
  int threads = 1;  ///< as RunRequest's
  std::map<std::string, LawFactory> laws;  ///< as RunRequest's
};

struct CompareResult {
  std::vector<std::string> backends;  ///< as requested
  std::vector<RunResult> runs;        ///< per backend
  /// comparisons[k - 1]: runs[k] against runs[0].
  std::vector<Comparison> comparisons;
  /// When two or more backends after the first are physics engines: which departures from the
  /// reference each shows. Empty engines otherwise.
  EngineComparison engines;
  RunStatus status = RunStatus::kOk;  ///< the first run's status that is not ok, or the
                                      ///< writing of the comparison's files
  std::string message;                ///< why, when status is not ok
};

/// Runs request.scene on each of request.backends into out_dir/<backend>, and writes each
/// backend's comparison against the first: comparison.{json,csv} for the second,
/// comparison_<backend>.{json,csv} for any further one, and engines.json when two or more
/// physics engines ran. Throws InputError like RunScene (and for a backends list of fewer
/// than two, unknown or repeated ones), before any run starts.
CompareResult CompareScene(const CompareRequest& request);

}  // namespace formation
