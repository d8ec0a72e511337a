// `formation run` and `formation compare`.
#include "app/commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/command_support.h"
#include "app/processes.h"
#include "common/number_format.h"
#include "render/frame_recorder.h"
#include "run/backends.h"
#include "run/identify.h"
#include "run/run_directory.h"
#include "run/run_scene.h"
#include "sim/comparison.h"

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

int CompareCommand(const CompareCommandOptions& options) {
  const Scene scene = LoadSceneWithOverrides(options.scene);
  const fs::path out = options.out_dir.empty()
                           ? fs::path(DefaultRunDirectory(options.scene.scene_path) + "_compare")
                           : fs::path(options.out_dir);
  const DirectoryLock claim =
      ClaimForNewResult(out.string(), DirectoryKind::kComparison,
                        options.force ? Existing::kReplace : Existing::kRefuse);
  std::unique_ptr<ProgressBar> progress;
  CompareRequest request;
  request.scene = &scene;
  request.backends = options.backends;
  request.out_dir = out.string();
  request.overwrite = options.force;
  request.started = [&](const std::string& backend, const std::vector<std::string>&) {
    if (!options.quiet && backend == options.backends.front()) PrintWarnings(scene);
    progress = std::make_unique<ProgressBar>(!options.quiet);
  };
  request.progress = [&](const std::string&, double fraction) {
    ShowRunProgress(progress.get(), fraction, scene.time.duration);
  };
  request.finished = [&](const std::string& backend, const RunResult& run) {
    if (progress) progress->Finish();
    if (!options.quiet || run.summary.status != RunStatus::kOk) {
      PrintResult(scene, run.summary, out / backend);
    }
  };
  request.stop_requested = options.stop_requested;
  request.threads = ThreadsFor(options.threads);
  request.laws = options.scene.laws;
  const CompareResult result = CompareScene(request);
  if (!options.quiet) {
    const RunSummary& reference = result.runs[0].summary;
    for (size_t k = 1; k < result.runs.size(); ++k) {
      const Comparison& comparison = result.comparisons[k - 1];
      const RunSummary& other = result.runs[k].summary;
      const std::string& a = result.backends[0];
      const std::string& b = result.backends[k];
      std::printf("%s: %s against %s, %ld samples\n", scene.name.c_str(), b.c_str(), a.c_str(),
                  comparison.samples);
      std::printf("  %-12s %-14s %12s %12s %12s %14s %14s\n", "robot", "law", "max dpos [m]",
                  "rms dpos [m]", "final dpos", (a + " |e| end").c_str(), (b + " |e| end").c_str());
      for (size_t i = 0; i < comparison.robots.size(); ++i) {
        const RobotDeviation& d = comparison.robots[i];
        std::printf("  %-12s %-14s %12.4g %12.4g %12.4g %14.4g %14.4g\n", d.name.c_str(),
                    scene.robots[i].controller.law.c_str(), d.max_position, d.rms_position,
                    d.final_position, reference.robots[i].final_error, other.robots[i].final_error);
      }
      if (comparison.differences.empty()) {
        std::printf("No qualitative difference: the same outcome under %s and %s.\n", a.c_str(),
                    b.c_str());
      } else {
        // Two backends, the ideal model first: the comparison as it has always read.
        if (result.backends.size() == 2 && !FindBackend(a, "--backends").physics_engine &&
            FindBackend(b, "--backends").physics_engine) {
          std::printf("Where physics departs from the ideal model:\n");
        } else {
          std::printf("Where %s departs from %s:\n", b.c_str(), a.c_str());
        }
        for (const std::string& sentence : comparison.differences) {
          std::printf("  - %s\n", sentence.c_str());
        }
      }
    }
    const EngineComparison& engines = result.engines;
    if (!engines.engines.empty()) {
      std::printf("Engines (%s) against %s:\n", NameList(engines.engines).c_str(),
                  result.backends[0].c_str());
      if (engines.sentences.empty()) {
        std::printf("  No engine departs in kind from %s.\n", result.backends[0].c_str());
      }
      for (const std::string& sentence : engines.sentences) {
        std::printf("  - %s\n", sentence.c_str());
      }
      for (size_t k = 0; k < engines.between.size(); ++k) {
        double max = 0.0, rms = 0.0;
        for (const RobotDeviation& d : engines.between[k].robots) {
          max = std::max(max, d.max_position);
          rms = std::max(rms, d.rms_position);
        }
        std::printf("  %s against %s: robots up to %.4g m apart (largest RMS %.4g m)\n",
                    engines.engines[k + 1].c_str(), engines.engines[0].c_str(), max, rms);
      }
    }
    std::string written;
    for (const std::string& backend : result.backends) written += backend + ",";
    written += "comparison.csv,comparison.json";
    for (size_t k = 2; k < result.backends.size(); ++k) {
      written += ",comparison_" + result.backends[k] + ".{csv,json}";
    }
    if (!engines.engines.empty()) written += ",engines.json";
    std::printf("wrote %s/{%s}\n", out.c_str(), written.c_str());
  }
  if (result.status == RunStatus::kWriteFailed) {
    std::fprintf(stderr, "formation: %s\n", result.message.c_str());
  }
  const int exit_code = result.status != RunStatus::kOk ? ExitCodeOf(result.status) : kExitOk;
  return options.report ? ReportAfter(out.string(), exit_code, "auto", options.quiet,
                                      options.scene.model_path)
                        : exit_code;
}

}  // namespace formation
