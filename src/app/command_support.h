#pragma once
// What several `formation` commands share: the progress bar, the scene with the command
// line's overrides, exit codes, frame sequences, the result line, and reading a run or
// comparison directory's own JSON. Private to src/app/.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "render/frame_recorder.h"
#include "run/run_directory.h"
#include "scene/scene.h"
#include "sim/run_summary.h"

namespace formation {

// Runs shorter than this (wall time) finish before a progress bar would help.
constexpr double kProgressDelay = 0.5;  // [s]
// And then redrawn at most this often.
constexpr double kProgressInterval = 0.1;  // [s]

// A one-line progress bar on stderr, shown only on a terminal and once the run is slow
// enough to need one.
class ProgressBar {
 public:
  ProgressBar(bool enabled, double duration)
      : enabled_(enabled && isatty(STDERR_FILENO)),
        duration_(duration),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { Finish(); }

  void Update(double fraction) {
    if (!enabled_) return;
    const double elapsed = Elapsed();
    if (elapsed < kProgressDelay || elapsed < last_shown_ + kProgressInterval) return;
    last_shown_ = elapsed;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    const double remaining = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  t = %.1f / %.1f s  eta %.1f s ", filled,
                 "##############################", width - filled, "",
                 static_cast<int>(fraction * 100.0), fraction * duration_, duration_, remaining);
    shown_ = true;
  }

  void Finish() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

 private:
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool enabled_;
  bool shown_ = false;
  double last_shown_ = 0.0;  // [s] since the start
  double duration_;
  std::chrono::steady_clock::time_point start_;
};

/// Prints the scene's warnings (validate and run show them before anything runs).
void PrintWarnings(const Scene& scene);

/// runs/<scene file stem>.
std::string DefaultRunDirectory(const std::string& scene_path);

/// The exit code of a run that ended with `status`.
int ExitCodeOf(RunStatus status);

/// Refuses frames written into the run directory itself (they would be taken for its files).
void RefuseFramesInRunDirectory(const std::filesystem::path& frames,
                                const std::filesystem::path& run);

/// --threads: 0 is one per core.
int ThreadsFor(int requested);

/// A recorder of a new sequence of frames in its claimed directory (*claim).
std::unique_ptr<FrameRecorder> RecordFrames(const Scene& scene, const FramesOptions& frames,
                                            bool progress, const std::string& label,
                                            DirectoryLock* claim);

/// "wrote N frames to DIR in ..." on stderr.
void PrintFrames(const FrameRecorder& recorder, const std::string& directory, double wall);

/// The scene of `options` with its --set, --duration, --dt and --log-every, after loading its
/// --plugin laws.
Scene LoadSceneWithOverrides(const SceneOptions& options);

/// "laws: kanayama (f1, f3), sliding_mode (leader, f2)", or "" when every robot runs the
/// paper's law.
std::string LawsLine(const Scene& scene);

/// The result line of a run (and its laws line).
void PrintResult(const Scene& scene, const RunSummary& summary, const std::filesystem::path& out);

/// The first string value of `key` in the JSON file `path` (the project's own summaries, which
/// write each key once on its line); "" when the file or the key is missing.
std::string JsonStringField(const std::filesystem::path& path, const std::string& key);

/// The backend a run directory's summary.json names; "" when it has none yet.
std::string RunBackend(const std::filesystem::path& run_dir);

}  // namespace formation
