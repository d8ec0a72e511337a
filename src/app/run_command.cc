// `formation run`.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/command_support.h"
#include "app/commands.h"
#include "app/processes.h"
#include "common/number_format.h"
#include "render/frame_recorder.h"
#include "run/backends.h"
#include "run/identify.h"
#include "run/run_directory.h"
#include "run/run_scene.h"

namespace formation {
namespace fs = std::filesystem;

int RunCommand(const RunCommandOptions& options) {
  // Everything that can be wrong with the input is checked before anything is written.
  const Scene scene = LoadSceneWithOverrides(options.scene);
  const fs::path out =
      options.out_dir.empty() ? DefaultRunDirectory(options.scene.scene_path) : options.out_dir;
  // Held for the whole command (its frames and report too); nothing is written yet.
  const DirectoryLock claim = ClaimForNewResult(
      out.string(), DirectoryKind::kRun, options.force ? Existing::kReplace : Existing::kRefuse);
  std::unique_ptr<FrameRecorder> frames;
  DirectoryLock frames_claim;
  if (!options.frames.directory.empty()) {
    RefuseFramesInRunDirectory(options.frames.directory, out);
    // The recorder makes its directory: the scene must pass the backend's checks first.
    FindBackend(options.backend, "--backend").check(scene);
    frames = RecordFrames(scene, options.frames, false, options.backend, &frames_claim);
  }
  ProgressBar progress(!options.quiet);
  RunRequest request;
  request.scene = &scene;
  request.backend = options.backend;
  request.out_dir = out.string();
  request.overwrite = options.force;
  if (frames) request.sinks.push_back(frames.get());
  request.started = [&](const std::vector<std::string>& start_warnings) {
    if (options.quiet) return;
    PrintWarnings(scene);
    for (const std::string& warning : start_warnings) {
      std::fprintf(stderr, "warning: %s\n", warning.c_str());
    }
  };
  request.progress = [&](double fraction) {
    ShowRunProgress(&progress, fraction, scene.time.duration);
  };
  request.stop_requested = options.stop_requested;
  request.threads = ThreadsFor(options.threads);
  request.laws = options.scene.laws;
  const auto start = std::chrono::steady_clock::now();
  const RunResult result = RunScene(request);
  progress.Finish();
  const RunSummary& summary = result.summary;
  if (!options.quiet || summary.status != RunStatus::kOk) PrintResult(scene, summary, out);
  // The summary's warnings: the scene's, the plant's start warnings, then those of the run.
  for (size_t i = scene.warnings.size() + result.start_warning_count; i < summary.warnings.size();
       ++i) {
    if (!options.quiet) std::fprintf(stderr, "warning: %s\n", summary.warnings[i].c_str());
  }
  if (frames && !options.quiet) {
    PrintFrames(*frames, options.frames.directory,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  int exit_code = summary.status != RunStatus::kOk ? ExitCodeOf(summary.status)
                  : frames                         ? MakeVideo(options.frames)
                                                   : kExitOk;
  if (options.report)
    exit_code = ReportAfter(out.string(), exit_code, options.frames.gl, options.quiet,
                            options.scene.model_path);
  return exit_code;
}

}  // namespace formation
