#pragma once
// What several `formation` commands share: a run's progress, the scene with the command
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
#include "common/progress_bar.h"
#include "render/frame_recorder.h"
#include "run/run_directory.h"
#include "scene/scene.h"
#include "sim/run_summary.h"

namespace formation {

/// Shows a run's progress on `bar`: the simulated time, of `duration` [s].
void ShowRunProgress(ProgressBar* bar, double fraction, double duration);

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
