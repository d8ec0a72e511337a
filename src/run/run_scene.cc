#include "run/run_scene.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "common/test_hold.h"
#include "formation/formation_controller.h"
#include "model/model_cache.h"
#include "run/backends.h"
#include "run/identify.h"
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
  std::unique_ptr<FormationController> controller;
};

Prepared Prepare(const Scene& scene, const std::string& backend_name, const fs::path& out,
                 RunOutputs outputs, int threads, const std::map<std::string, LawFactory>& laws) {
  if (threads < 1 || threads > kMaxThreads) {
    throw InputError("threads = " + std::to_string(threads) + ": must be in [1, " +
                     std::to_string(kMaxThreads) + "]");
  }
  Prepared prepared;
  prepared.backend = &FindBackend(backend_name, "--backend");
  prepared.controller = std::make_unique<FormationController>(scene, laws);
  prepared.built = prepared.backend->build(scene);
  if (!out.empty() && outputs == RunOutputs::kLogs) {
    CheckRoomForLogs(scene, *prepared.backend, out);
  }
  return prepared;
}

// How Execute runs: everything of a RunRequest but the scene, the backend and the directory.
struct ExecuteOptions {
  RunOutputs outputs = RunOutputs::kLogs;
  std::vector<TrajectorySink*> sinks;
  bool keep_logs_in_memory = false;
  std::function<void(const std::vector<std::string>&)> started;
  std::function<void(double)> progress;
  const std::atomic<bool>* stop_requested = nullptr;
  int threads = 1;
  Existing existing = Existing::kRefuse;
};

}  // namespace

namespace {

// The resolved scene with a comment under its first line for each law that is not built in,
// naming where it came from: a plug-in's library, or Python. The scene runs again only with
// the same law given, so the file says which.
std::string WithLawOrigins(std::string resolved, const FormationController& controller) {
  std::string lines;
  for (const auto& [name, origin] : controller.LawOrigins()) {
    if (origin != "built in") lines += "\n# Law " + name + " from " + origin;
  }
  const size_t end_of_first = resolved.find('\n');
  resolved.insert(end_of_first == std::string::npos ? resolved.size() : end_of_first, lines);
  return resolved;
}

}  // namespace

// A prepared run into `out` ("" = nowhere) and the sinks, a pass of the step loop at a time.
struct SteppedRun::Impl {
  const Scene& scene;
  Prepared prepared;
  fs::path out;
  RunResult result;
  bool failed_before_running = false;
  DirectoryLock claim;
  std::vector<std::unique_ptr<TrajectorySink>> logs;
  std::vector<std::pair<std::string, std::unique_ptr<LogTableSink>>> memory_logs;
  std::vector<TrajectorySink*> sinks;
  std::unique_ptr<TeeSink> sink;
  std::unique_ptr<WorkerPool> workers;
  CommandOverride override_now;
  std::unique_ptr<Simulator> simulator;
  int threads = 1;
  bool finished = false;

  Impl(const Scene& scene_in, Prepared&& prepared_in, const fs::path& out_in,
       const ExecuteOptions& options)
      : scene(scene_in), prepared(std::move(prepared_in)), out(out_in), threads(options.threads) {
    FORMATION_DEMAND(threads >= 1);
    const std::string& backend = prepared.backend->name;
    if (!out.empty()) {
      // Held already when the caller claimed it first (a comparison, `run --frames`).
      claim = ClaimForNewResult(out.string(), DirectoryKind::kRun, options.existing);
      std::string error = BeginResult(out.string(), DirectoryKind::kRun, options.existing);
      if (error.empty()) {
        const std::string resolved = WithLawOrigins(
            ResolvedSceneYaml(prepared.backend->physics_engine ? WithModelValues(scene) : scene),
            *prepared.controller);
        error = WriteFileAtomically((out / "scene.yaml").string(), resolved);
      }
      if (error.empty() && options.outputs == RunOutputs::kLogs) {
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
        result.summary.physics_engine = prepared.backend->physics_engine;
        failed_before_running = true;
        return;
      }
    }
    if (options.keep_logs_in_memory) memory_logs = prepared.built.memory_logs();
    for (const auto& log : logs) sinks.push_back(log.get());
    for (const auto& [name, log] : memory_logs) sinks.push_back(log.get());
    sinks.insert(sinks.end(), options.sinks.begin(), options.sinks.end());
    sink = std::make_unique<TeeSink>(sinks);

    Plant& plant = *prepared.built.plant;
    std::vector<std::string> start_warnings = plant.StartWarnings();
    for (std::string& warning : RealisedLagWarnings(scene, *prepared.backend)) {
      start_warnings.push_back(std::move(warning));
    }
    result.start_warning_count = start_warnings.size();
    if (options.started) options.started(start_warnings);
    RunOptions run;
    run.sink = sink.get();
    run.progress = options.progress;
    run.stop_requested = options.stop_requested;
    if (threads > 1) workers = std::make_unique<WorkerPool>(threads);
    run.workers = workers.get();
    run.commands = [this](double t, int begin, int end, Commands* commands) {
      if (override_now) override_now(t, begin, end, commands);
    };
    simulator = std::make_unique<Simulator>(scene, *prepared.controller, plant, run);
  }

  RunResult Finish() {
    finished = true;
    if (failed_before_running) return std::move(result);
    result.summary = simulator->Finish();
    result.summary.physics_engine = prepared.backend->physics_engine;
    result.summary.threads = threads;
    HoldForTest("finishing");
    for (TrajectorySink* each : sinks) {
      if (!each->Close()) MarkWriteFailed(each->error(), &result.summary);
    }
    for (auto& [name, log] : memory_logs) result.logs[name] = log->Take();
    if (!out.empty()) {
      HoldForTest("summary");
      const std::string summary_error =
          WriteFileAtomically((out / "summary.json").string(), SummaryJson(result.summary));
      MarkWriteFailed(summary_error, &result.summary);
      // Without its summary the directory stays visibly unfinished.
      if (summary_error.empty()) MarkWriteFailed(MarkFinished(out.string()), &result.summary);
      MarkWriteFailed(
          WriteFileAtomically((out / "timing.json").string(), TimingJson(result.summary)),
          &result.summary);
    }
    return std::move(result);
  }
};

namespace {

std::unique_ptr<SteppedRun::Impl> MakeRun(const Scene& scene, Prepared&& prepared,
                                          const fs::path& out, const ExecuteOptions& options) {
  return std::make_unique<SteppedRun::Impl>(scene, std::move(prepared), out, options);
}

// A prepared run to the end.
RunResult Execute(const Scene& scene, Prepared&& prepared, const fs::path& out,
                  const ExecuteOptions& options) {
  SteppedRun run(MakeRun(scene, std::move(prepared), out, options));
  while (!run.done()) run.Step();
  return run.Finish();
}

ExecuteOptions OptionsOf(const RunRequest& request) {
  ExecuteOptions options;
  options.outputs = request.outputs;
  options.sinks = request.sinks;
  options.keep_logs_in_memory = request.keep_logs_in_memory;
  options.started = request.started;
  options.progress = request.progress;
  options.stop_requested = request.stop_requested;
  options.threads = request.threads;
  options.existing = request.overwrite ? Existing::kReplace : Existing::kRefuse;
  return options;
}

}  // namespace

SteppedRun::SteppedRun(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

SteppedRun::SteppedRun(const RunRequest& request) {
  FORMATION_DEMAND(request.scene != nullptr);
  const Scene& scene = *request.scene;
  const fs::path out = request.out_dir;
  Prepared prepared =
      Prepare(scene, request.backend, out, request.outputs, request.threads, request.laws);
  const ExecuteOptions options = OptionsOf(request);
  DirectoryLock claim;
  if (!out.empty()) claim = ClaimForNewResult(out.string(), DirectoryKind::kRun, options.existing);
  impl_ = MakeRun(scene, std::move(prepared), out, options);
}

SteppedRun::~SteppedRun() = default;
SteppedRun::SteppedRun(SteppedRun&&) noexcept = default;

bool SteppedRun::done() const {
  return impl_->finished || impl_->failed_before_running || impl_->simulator->done();
}

void SteppedRun::Step(const CommandOverride& commands) {
  FORMATION_DEMAND(!done());
  impl_->override_now = commands;
  impl_->simulator->Step();
  impl_->override_now = nullptr;
}

const RunState* SteppedRun::state() const {
  return impl_->simulator ? &impl_->simulator->state() : nullptr;
}

const RobotStates* SteppedRun::truth() const {
  return impl_->simulator ? &impl_->simulator->truth() : nullptr;
}

const FormationController& SteppedRun::controller() const { return *impl_->prepared.controller; }

void SteppedRun::Stop(RunStatus status, const std::string& message) {
  if (impl_->simulator) impl_->simulator->Stop(status, message);
}

RunResult SteppedRun::Finish() {
  FORMATION_DEMAND(!impl_->finished);
  return impl_->Finish();
}

RunResult RunScene(const RunRequest& request) {
  SteppedRun run(request);
  while (!run.done()) run.Step();
  return run.Finish();
}

namespace {

// Refuses fewer than two backends, an unknown one, one listed twice.
void CheckComparedBackends(const std::vector<std::string>& names) {
  if (names.size() < 2) {
    throw InputError(
        "--backends: a comparison needs two backends or more (the first is the "
        "reference); available: " +
        BackendNames());
  }
  for (size_t b = 0; b < names.size(); ++b) {
    FindBackend(names[b], "--backends");
    if (std::find(names.begin(), names.begin() + static_cast<long>(b), names[b]) !=
        names.begin() + static_cast<long>(b)) {
      throw InputError("--backends: " + Quoted(names[b]) + " is listed twice");
    }
  }
}

// Runs each prepared backend in turn into out/<backend>, recording its trajectory.
void RunEachBackend(const CompareRequest& request, std::vector<Prepared> prepared,
                    std::vector<RecordingSink>* records, CompareResult* result) {
  const Scene& scene = *request.scene;
  const fs::path out = request.out_dir;
  for (size_t b = 0; b < prepared.size(); ++b) {
    const std::string backend = request.backends[b];
    std::vector<TrajectorySink*> sinks = {&(*records)[b]};
    if (const auto extra = request.sinks.find(backend); extra != request.sinks.end()) {
      sinks.insert(sinks.end(), extra->second.begin(), extra->second.end());
    }
    ExecuteOptions options;
    options.outputs = request.outputs;
    options.sinks = sinks;
    options.keep_logs_in_memory = request.keep_logs_in_memory;
    options.started = [&](const std::vector<std::string>& warnings) {
      if (request.started) request.started(backend, warnings);
    };
    options.progress = [&](double fraction) {
      if (request.progress) request.progress(backend, fraction);
    };
    options.stop_requested = request.stop_requested;
    options.threads = request.threads;
    result->runs[b] =
        Execute(scene, std::move(prepared[b]), out.empty() ? out : out / backend, options);
    if (request.finished) request.finished(backend, result->runs[b]);
  }
}

// Each backend against the first; with two engines or more, the engines' verdict (each
// engine's departures from the reference, and the engines against the first of them).
void CompareTheRuns(const Scene& scene, const std::vector<RecordingSink>& records,
                    CompareResult* result) {
  const std::vector<std::string>& names = result->backends;
  std::vector<std::string> engines;
  std::vector<size_t> engine_runs;
  for (size_t b = 1; b < names.size(); ++b) {
    result->comparisons.push_back(CompareRuns(scene, records[0], records[b],
                                              result->runs[0].summary, result->runs[b].summary));
    if (FindBackend(names[b], "--backends").physics_engine) {
      engines.push_back(names[b]);
      engine_runs.push_back(b);
    }
  }
  if (engines.size() < 2) return;
  std::vector<const Comparison*> against;
  std::vector<Comparison> between;
  for (size_t e = 0; e < engines.size(); ++e) {
    against.push_back(&result->comparisons[engine_runs[e] - 1]);
    if (e == 0) continue;
    between.push_back(CompareRuns(scene, records[engine_runs[0]], records[engine_runs[e]],
                                  result->runs[engine_runs[0]].summary,
                                  result->runs[engine_runs[e]].summary));
  }
  result->engines = CompareEngines(engines, against, std::move(between));
}

// The first failure as the result's status, unless one is there already.
void FailWith(RunStatus status, const std::string& message, CompareResult* result) {
  if (result->status != RunStatus::kOk || status == RunStatus::kOk) return;
  result->status = status;
  result->message = message;
}

// comparison.json (and comparison_<backend>.json for a third backend and beyond), their
// .csv logs, engines.json; then the directory is marked finished.
void WriteComparisonFiles(const fs::path& out, RunOutputs outputs, CompareResult* result) {
  std::vector<std::pair<std::string, std::string>> files;
  for (size_t b = 1; b < result->backends.size(); ++b) {
    const Comparison& comparison = result->comparisons[b - 1];
    const std::string stem = b == 1 ? "comparison" : "comparison_" + result->backends[b];
    files.emplace_back(stem + ".json", ComparisonJson(comparison, result->runs[0].summary,
                                                      result->runs[b].summary));
    // comparison.csv is a log (a row per robot and sample), written with the other logs.
    if (outputs == RunOutputs::kLogs) files.emplace_back(stem + ".csv", comparison.csv);
  }
  if (!result->engines.engines.empty()) {
    files.emplace_back("engines.json", EnginesJson(result->engines));
  }
  bool written = true;
  for (const auto& [name, text] : files) {
    const std::string error = WriteFileAtomically((out / name).string(), text);
    written = written && error.empty();
    if (!error.empty()) FailWith(RunStatus::kWriteFailed, error, result);
  }
  const std::string finished = written ? MarkFinished(out.string()) : "";
  if (!finished.empty()) FailWith(RunStatus::kWriteFailed, finished, result);
}

}  // namespace

CompareResult CompareScene(const CompareRequest& request) {
  FORMATION_DEMAND(request.scene != nullptr);
  const Scene& scene = *request.scene;
  const fs::path out = request.out_dir;
  const std::vector<std::string>& names = request.backends;
  CheckComparedBackends(names);
  const size_t count = names.size();
  // Every plant first: a bad model or overlapping starts fail before anything runs.
  std::vector<Prepared> prepared(count);
  for (size_t b = 0; b < count; ++b) {
    prepared[b] = Prepare(scene, names[b], out.empty() ? out : out / names[b], request.outputs,
                          request.threads, request.laws);
  }
  const Existing existing = request.overwrite ? Existing::kReplace : Existing::kRefuse;
  DirectoryLock claim;
  if (!out.empty()) {
    claim = ClaimForNewResult(out.string(), DirectoryKind::kComparison, existing);
    const std::string error = BeginResult(out.string(), DirectoryKind::kComparison, existing);
    if (!error.empty()) throw OutputError(error);
  }

  CompareResult result;
  result.backends = names;
  result.runs.resize(count);
  std::vector<RecordingSink> records(count);
  RunEachBackend(request, std::move(prepared), &records, &result);
  CompareTheRuns(scene, records, &result);
  for (const RunResult& run : result.runs)
    FailWith(run.summary.status, run.summary.message, &result);
  if (!out.empty()) WriteComparisonFiles(out, request.outputs, &result);
  return result;
}

}  // namespace formation
