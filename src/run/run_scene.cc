#include "run/run_scene.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "common/error.h"
#include "common/output_file.h"
#include "formation/formation_controller.h"
#include "run/backends.h"
#include "run/run_directory.h"
#include "scene/scene_loader.h"
#include "sim/trajectory_csv.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// Refuses a run whose logs would not fit on the disk of `out`, with the estimate.
void CheckRoomForLogs(const Scene& scene, const Backend& backend, const fs::path& out) {
  const double rows = static_cast<double>(StepCount(scene.time) / LogStride(scene.time) + 1) *
                      static_cast<double>(scene.robots.size());
  // A directory that could not be made (under /proc, a file in its path) is reported as such
  // when the run begins, not as a full disk.
  std::error_code error;
  if (!fs::is_directory(out, error)) return;
  const double needed = rows * backend.log_bytes_per_row;
  const double available = AvailableBytesFor(out.string());
  if (available >= 0 && needed > available) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  ".log_every = %g: the run would log about %.3g GB (%.3g rows) but only %.3g GB "
                  "are free for %s; log less often (time.log_every or --log-every) or shorten "
                  "the run",
                  scene.time.log_every, needed / 1e9, rows, available / 1e9, out.c_str());
    const std::string origin =
        scene.time_origin.empty() ? scene.source_path + ": time" : scene.time_origin;
    throw InputError(origin + text);
  }
}

// A run that could not start writing: what there is to say about it.
RunSummary FailedBeforeRunning(const Scene& scene, const std::string& backend,
                               const std::string& message) {
  RunSummary summary;
  summary.backend = backend;
  summary.scene_name = scene.name;
  summary.scene_source = scene.source_path;
  summary.scene_hash = scene.source_hash;
  summary.dt = scene.time.dt;
  summary.duration = scene.time.duration;
  summary.status = RunStatus::kWriteFailed;
  summary.message = message;
  summary.warnings = scene.warnings;
  return summary;
}

void MarkWriteFailed(const std::string& error, RunSummary* summary) {
  if (error.empty() || summary->status != RunStatus::kOk) return;
  summary->status = RunStatus::kWriteFailed;
  summary->message = error;
}

struct Prepared {
  const Backend* backend = nullptr;
  BuiltPlant built;
};

Prepared Prepare(const Scene& scene, const std::string& backend_name, const fs::path& out,
                 RunOutputs outputs, int threads) {
  if (threads < 1 || threads > kMaxThreads) {
    throw InputError("threads = " + std::to_string(threads) + ": must be in [1, " +
                     std::to_string(kMaxThreads) + "]");
  }
  Prepared prepared;
  prepared.backend = &FindBackend(backend_name, "--backend");
  prepared.built = prepared.backend->build(scene);
  if (!out.empty() && outputs == RunOutputs::kLogs) {
    CheckRoomForLogs(scene, *prepared.backend, out);
  }
  return prepared;
}

// Simulates a prepared run into `out` ("" = nowhere) and `sinks`.
RunResult Execute(const Scene& scene, Prepared& prepared, const fs::path& out, RunOutputs outputs,
                  const std::vector<TrajectorySink*>& extra_sinks, bool keep_logs_in_memory,
                  const std::function<void(const std::vector<std::string>&)>& started,
                  const std::function<void(double)>& progress,
                  const std::atomic<bool>* stop_requested, int threads, Existing existing) {
  FORMATION_DEMAND(threads >= 1);
  const std::string& backend = prepared.backend->name;
  Plant& plant = *prepared.built.plant;
  RunResult result;
  std::vector<std::unique_ptr<TrajectorySink>> logs;
  DirectoryLock claim;
  if (!out.empty()) {
    // Held already when the caller claimed it first (a comparison, `run --frames`).
    claim = ClaimForNewResult(out.string(), DirectoryKind::kRun, existing);
    std::string error = BeginResult(out.string(), DirectoryKind::kRun, existing);
    if (error.empty()) {
      error = WriteFileAtomically((out / "scene.yaml").string(), ResolvedSceneYaml(scene));
    }
    if (error.empty() && outputs == RunOutputs::kLogs) {
      try {
        logs.push_back(
            std::make_unique<TrajectoryCsvWriter>(scene, (out / "trajectory.csv").string()));
        if (Perceives(scene)) {
          logs.push_back(
              std::make_unique<PerceivedCsvWriter>(scene, (out / "perceived.csv").string()));
        }
        for (auto& log : prepared.built.open_logs(out.string())) logs.push_back(std::move(log));
      } catch (const InputError& failure) {
        error = failure.what();
      }
    }
    if (!error.empty()) {
      result.summary = FailedBeforeRunning(scene, backend, error);
      return result;
    }
  }
  std::vector<std::pair<std::string, std::unique_ptr<LogTableSink>>> memory_logs;
  if (keep_logs_in_memory) memory_logs = prepared.built.memory_logs();
  std::vector<TrajectorySink*> sinks;
  for (const auto& log : logs) sinks.push_back(log.get());
  for (const auto& [name, log] : memory_logs) sinks.push_back(log.get());
  sinks.insert(sinks.end(), extra_sinks.begin(), extra_sinks.end());
  TeeSink sink(sinks);

  const FormationController controller(scene);
  const std::vector<std::string> start_warnings = plant.StartWarnings();
  result.start_warning_count = start_warnings.size();
  if (started) started(start_warnings);
  RunOptions options;
  options.sink = &sink;
  options.progress = progress;
  options.stop_requested = stop_requested;
  std::unique_ptr<WorkerPool> workers;
  if (threads > 1) workers = std::make_unique<WorkerPool>(threads);
  options.workers = workers.get();
  result.summary = Simulate(scene, controller, plant, options);
  result.summary.threads = threads;
  for (TrajectorySink* each : sinks) {
    if (!each->Close()) MarkWriteFailed(each->error(), &result.summary);
  }
  for (auto& [name, log] : memory_logs) result.logs[name] = log->Take();
  if (!out.empty()) {
    const std::string summary_error =
        WriteFileAtomically((out / "summary.json").string(), SummaryJson(result.summary));
    MarkWriteFailed(summary_error, &result.summary);
    // Without its summary the directory stays visibly unfinished.
    if (summary_error.empty()) MarkWriteFailed(MarkFinished(out.string()), &result.summary);
    MarkWriteFailed(WriteFileAtomically((out / "timing.json").string(), TimingJson(result.summary)),
                    &result.summary);
  }
  return result;
}

}  // namespace

RunResult RunScene(const RunRequest& request) {
  FORMATION_DEMAND(request.scene != nullptr);
  const Scene& scene = *request.scene;
  const fs::path out = request.out_dir;
  Prepared prepared = Prepare(scene, request.backend, out, request.outputs, request.threads);
  const Existing existing = request.overwrite ? Existing::kReplace : Existing::kRefuse;
  DirectoryLock claim;
  if (!out.empty()) claim = ClaimForNewResult(out.string(), DirectoryKind::kRun, existing);
  return Execute(scene, prepared, out, request.outputs, request.sinks, request.keep_logs_in_memory,
                 request.started, request.progress, request.stop_requested, request.threads,
                 existing);
}

CompareResult CompareScene(const CompareRequest& request) {
  FORMATION_DEMAND(request.scene != nullptr);
  const Scene& scene = *request.scene;
  const fs::path out = request.out_dir;
  const char* names[2] = {"ideal", "bullet"};
  // Both plants first: a bad model or overlapping starts fail before anything runs.
  Prepared prepared[2];
  for (int b = 0; b < 2; ++b) {
    prepared[b] = Prepare(scene, names[b], out.empty() ? out : out / names[b], request.outputs,
                          request.threads);
  }
  const Existing existing = request.overwrite ? Existing::kReplace : Existing::kRefuse;
  DirectoryLock claim;
  if (!out.empty()) {
    claim = ClaimForNewResult(out.string(), DirectoryKind::kComparison, existing);
    const std::string error = BeginResult(out.string(), DirectoryKind::kComparison, existing);
    if (!error.empty()) throw InputError(error);
  }

  CompareResult result;
  RecordingSink records[2];
  RunResult* runs[2] = {&result.ideal, &result.bullet};
  for (int b = 0; b < 2; ++b) {
    const std::string backend = names[b];
    std::vector<TrajectorySink*> sinks = {&records[b]};
    if (const auto extra = request.sinks.find(backend); extra != request.sinks.end()) {
      sinks.insert(sinks.end(), extra->second.begin(), extra->second.end());
    }
    *runs[b] = Execute(
        scene, prepared[b], out.empty() ? out : out / backend, request.outputs, sinks,
        request.keep_logs_in_memory,
        [&](const std::vector<std::string>& warnings) {
          if (request.started) request.started(backend, warnings);
        },
        [&](double fraction) {
          if (request.progress) request.progress(backend, fraction);
        },
        request.stop_requested, request.threads, Existing::kRefuse);
    if (request.finished) request.finished(backend, *runs[b]);
  }
  result.comparison =
      CompareRuns(scene, records[0], records[1], result.ideal.summary, result.bullet.summary);
  for (const RunResult* run : runs) {
    if (result.status == RunStatus::kOk && run->summary.status != RunStatus::kOk) {
      result.status = run->summary.status;
      result.message = run->summary.message;
    }
  }
  if (!out.empty()) {
    std::vector<std::pair<const char*, std::string>> files = {
        {"comparison.json",
         ComparisonJson(result.comparison, result.ideal.summary, result.bullet.summary)}};
    // comparison.csv is a log (a row per robot and sample), written with the other logs.
    if (request.outputs == RunOutputs::kLogs)
      files.emplace_back("comparison.csv", result.comparison.csv);
    bool written = true;
    for (const auto& [name, text] : files) {
      const std::string error = WriteFileAtomically((out / name).string(), text);
      written = written && error.empty();
      if (!error.empty() && result.status == RunStatus::kOk) {
        result.status = RunStatus::kWriteFailed;
        result.message = error;
      }
    }
    const std::string finished = written ? MarkFinished(out.string()) : "";
    if (!finished.empty() && result.status == RunStatus::kOk) {
      result.status = RunStatus::kWriteFailed;
      result.message = finished;
    }
  }
  return result;
}

}  // namespace formation
