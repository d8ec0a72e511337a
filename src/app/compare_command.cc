// `formation compare`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/command_support.h"
#include "app/commands.h"
#include "common/number_format.h"
#include "run/backends.h"
#include "run/run_directory.h"
#include "run/run_scene.h"
#include "sim/comparison.h"

namespace formation {
namespace fs = std::filesystem;

namespace {

// Backend k against the first: the deviations per robot, and the differences in words.
void PrintComparison(const Scene& scene, const CompareResult& result, size_t k) {
  const RunSummary& reference = result.runs[0].summary;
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

// With two engines or more: which departures they share, and how far apart they end.
void PrintEngines(const CompareResult& result) {
  const EngineComparison& engines = result.engines;
  if (engines.engines.empty()) return;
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

void PrintWritten(const fs::path& out, const CompareResult& result) {
  const EngineComparison& engines = result.engines;
  std::string written;
  for (const std::string& backend : result.backends) written += backend + ",";
  written += "comparison.csv,comparison.json";
  for (size_t k = 2; k < result.backends.size(); ++k) {
    written += ",comparison_" + result.backends[k] + ".{csv,json}";
  }
  if (!engines.engines.empty()) written += ",engines.json";
  std::printf("wrote %s/{%s}\n", out.c_str(), written.c_str());
}

}  // namespace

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
    for (size_t k = 1; k < result.runs.size(); ++k) PrintComparison(scene, result, k);
    PrintEngines(result);
    PrintWritten(out, result);
  }
  if (result.status == RunStatus::kWriteFailed) {
    std::fprintf(stderr, "formation: %s\n", result.message.c_str());
  }
  const int exit_code = result.status != RunStatus::kOk ? ExitCodeOf(result.status) : kExitOk;
  return options.report
             ? ReportAfter(out.string(), exit_code, "auto", options.quiet, options.scene.model_path)
             : exit_code;
}

}  // namespace formation
