#include "sweep/sweep_runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "common/input_file.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "common/progress_bar.h"
#include "common/worker_pool.h"
#include "run/run_directory.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"
#include "sim/run_summary.h"
#include "sweep/sweep_rows.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

struct CaseOutput {
  std::string rows;
  std::string timings;
  bool interrupted = false;
  bool failed = false;
};

// Runs one case into `dir` (which exists and is empty).
CaseOutput RunCase(const Sweep& sweep, const SweepCase& c, const fs::path& dir,
                   const std::atomic<bool>* stop_requested,
                   const std::map<std::string, LawFactory>& laws) {
  CaseOutput output;
  const RunOutputs outputs = sweep.write_logs ? RunOutputs::kLogs : RunOutputs::kSummary;
  Scene scene;
  try {
    scene = ParseScene(sweep.scene_text, sweep.scene_path, c.overrides, {}, sweep.laws);
    scene.source_path = sweep.scene_path;
    scene.model_path = sweep.model_path;
  } catch (const InputError& error) {
    for (const std::string& backend : sweep.backends) {
      output.rows += RowText(sweep, c, backend, "", BadInputRow(error.what()));
    }
    for (const std::string& row : sweep.compare_rows()) {
      output.rows += RowText(sweep, c, row, "", BadInputRow(error.what()));
    }
    output.failed = true;
    return output;
  }
  const auto timing = [&](const std::string& backend, const RunSummary& summary) {
    output.timings +=
        std::to_string(c.index) + "," + backend + "," + FormatNumber(summary.wall_time) + "\n";
  };
  // The laws of the case's robots, in the order they first appear ("kanayama+sliding_mode").
  std::vector<std::string> used;
  std::string law_column;
  for (const RobotSpec& robot : scene.robots) {
    if (std::find(used.begin(), used.end(), robot.controller.law) != used.end()) continue;
    used.push_back(robot.controller.law);
    law_column += (law_column.empty() ? "" : "+") + robot.controller.law;
  }
  const auto add = [&](const std::string& backend, const RunRowValues& row) {
    output.rows += RowText(sweep, c, backend, law_column, row);
    if (row.status == "interrupted") output.interrupted = true;
    if (row.status != "ok") output.failed = true;
  };
  try {
    if (sweep.compares()) {
      CompareRequest request;
      request.scene = &scene;
      request.backends = sweep.backends;
      request.out_dir = dir.string();
      request.outputs = outputs;
      request.stop_requested = stop_requested;
      request.laws = laws;
      const CompareResult result = CompareScene(request);
      for (size_t k = 0; k < result.runs.size(); ++k)
        add(sweep.backends[k], RunRow(result.runs[k].summary));
      const std::vector<std::string> compare_rows = sweep.compare_rows();
      for (size_t k = 1; k < result.runs.size(); ++k)
        add(compare_rows[k - 1], CompareRow(result, k));
      for (size_t k = 0; k < result.runs.size(); ++k)
        timing(sweep.backends[k], result.runs[k].summary);
    } else {
      for (const std::string& backend : sweep.backends) {
        RunRequest request;
        request.scene = &scene;
        request.backend = backend;
        request.out_dir = (dir / backend).string();
        request.outputs = outputs;
        request.stop_requested = stop_requested;
        request.laws = laws;
        const RunResult result = RunScene(request);
        add(backend, RunRow(result.summary));
        timing(backend, result.summary);
      }
    }
  } catch (const InputError& error) {
    // What the backend refuses (overlapping bodies drawn at random): this case's failure.
    output = CaseOutput();
    for (const std::string& backend : sweep.backends) add(backend, BadInputRow(error.what()));
    for (const std::string& row : sweep.compare_rows()) add(row, BadInputRow(error.what()));
  }
  return output;
}

// Watches the workers until every one has stopped: `ran` of `to_run` cases done, `failed` of
// them failed. Away from a terminal (a Slurm task's output) a line every 10 s.
void ShowProgressUntilDone(bool enabled, long to_run, const std::atomic<int>& running,
                           const std::atomic<long>& ran, const std::atomic<long>& failed) {
  ProgressBar progress(enabled, /*log_every=*/10.0);
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const long done = ran.load();
    const bool finished = running.load() == 0;
    if (progress.Due()) {
      const double fraction =
          to_run == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(to_run);
      progress.Update(fraction, std::to_string(done) + "/" + std::to_string(to_run) + " cases, " +
                                    std::to_string(failed.load()) + " failed, " +
                                    std::to_string(static_cast<long>(progress.Elapsed())) + " s");
    }
    if (finished) break;
  }
}

}  // namespace

CaseOutcome RunSweepCase(const Sweep& sweep, long index, const std::string& cases_dir_text,
                         int worker, const std::atomic<bool>* stop_requested,
                         const std::map<std::string, LawFactory>& laws) {
  const fs::path cases_dir = cases_dir_text;
  const std::string name = CaseDirectoryName(sweep, index);
  const std::string writer = std::to_string(::getpid()) + "." + std::to_string(worker);
  const fs::path temporary = cases_dir / ("." + name + ".tmp." + writer);
  // Made and locked under a staging name first, then renamed: a NAME.tmp.* directory is locked
  // from the moment it appears, so a resuming shard tells a killed writer's (unlocked) from a
  // live one's at once. A writer killed while staging leaves NAME.PID.N.tmp, without a lock
  // file, removed once it is older than any live writer's staging (RemoveAbandonedCases).
  const fs::path staging = cases_dir / ("." + name + "." + writer + ".tmp");
  std::error_code ignored;
  for (const fs::path& left : {staging, temporary}) {
    fs::remove_all(left, ignored);  // what a process killed mid-case left under this name
  }
  fs::create_directories(staging, ignored);
  // Held through the renames (the lock is on a file inside, which moves with it), so that a
  // resuming shard never takes a live case for an abandoned one.
  DirectoryLock lock = LockCaseDirectory(staging.string());
  if (const std::string error = MoveLockedDirectory(&lock, temporary.string()); !error.empty()) {
    CaseOutcome outcome;
    outcome.error = error;
    fs::remove_all(staging, ignored);
    return outcome;
  }
  const CaseOutput output =
      RunCase(sweep, ResolveCase(sweep, index), temporary, stop_requested, laws);
  CaseOutcome outcome;
  outcome.failed = output.failed;
  if (output.interrupted) {
    fs::remove_all(temporary, ignored);
    outcome.interrupted = true;
    return outcome;
  }
  outcome.error = WriteFileAtomically((temporary / "timing.csv").string(), output.timings);
  if (outcome.error.empty()) {
    outcome.error = WriteFileAtomically((temporary / "row.csv").string(), output.rows);
  }
  std::error_code renamed;
  if (outcome.error.empty()) fs::rename(temporary, cases_dir / name, renamed);
  if (renamed) {
    // Another process finished the same case first (two shards given the same number): its
    // copy is the same case, whole.
    if (!CaseIsDone(cases_dir, name)) {
      outcome.error = (cases_dir / name).string() + ": " + renamed.message();
    }
  }
  if (renamed || !outcome.error.empty()) fs::remove_all(temporary, ignored);
  return outcome;
}

std::string DefaultSweepDirectory(const std::string& sweep_path) {
  return (fs::path("runs") / fs::path(sweep_path).stem()).string();
}

void PrepareSweepDirectory(const Sweep& sweep, const std::string& out_dir, bool force) {
  const fs::path dir = out_dir;
  const std::string resolved = ResolvedSweepYaml(sweep);
  if (fs::exists(dir / "sweep.yaml")) {
    if (ReadText(dir / "sweep.yaml") != resolved) {
      if (!force) {
        throw InputError(out_dir +
                         ": holds a different sweep (sweep.yaml differs from this one); its "
                         "cases would not belong to it. Pass --force to replace them, or "
                         "--out to choose another directory");
      }
      // Its cases, tables, figures and Slurm scripts: the directory then holds one sweep.
      const std::string error = BeginResult(out_dir, DirectoryKind::kSweep, Existing::kReplace);
      if (!error.empty()) throw OutputError(error);
    }
  }
  std::error_code error;
  fs::create_directories(dir / "cases", error);
  if (error) throw OutputError(out_dir + ": cannot create the sweep directory: " + error.message());
  // Cases a killed process was writing: run again, from the start.
  RemoveAbandonedCases((dir / "cases").string());
  WriteOrThrow(dir / "sweep.yaml", resolved);
}

SweepOutcome RunSweep(const Sweep& sweep, const SweepOptions& options) {
  SweepOutcome outcome;
  outcome.out_dir = options.out_dir;
  const fs::path cases_dir = fs::path(options.out_dir) / "cases";
  // Case k of this shard is case shard − 1 + k·shards; nothing per case is kept in memory.
  const long first = options.shard - 1;
  outcome.shard_cases = first < sweep.cases ? (sweep.cases - 1 - first) / options.shards + 1 : 0;
  const auto shard_case = [&](long k) { return first + k * options.shards; };
  for (long k = 0; k < outcome.shard_cases; ++k) {
    if (CaseIsDone(cases_dir, CaseDirectoryName(sweep, shard_case(k)))) ++outcome.already_done;
  }
  const long to_run = outcome.shard_cases - outcome.already_done;
  const int jobs = static_cast<int>(std::max(
      1L,
      std::min<long>(options.jobs > 0 ? options.jobs : static_cast<long>(CoreCount()), to_run)));
  std::atomic<long> next{0};
  std::atomic<long> ran{0}, failed{0};
  std::atomic<int> running{jobs};
  std::atomic<bool> interrupted{false};
  std::mutex error_mutex;
  std::string write_error;
  const auto run_cases = [&](int worker_index) {
    for (;;) {
      if (options.stop_requested && options.stop_requested->load()) return;
      const long k = next.fetch_add(1);
      if (k >= outcome.shard_cases) return;
      const long index = shard_case(k);
      if (CaseIsDone(cases_dir, CaseDirectoryName(sweep, index))) continue;
      const CaseOutcome output = RunSweepCase(sweep, index, cases_dir.string(), worker_index,
                                              options.stop_requested, options.laws);
      if (output.interrupted) {
        interrupted = true;
        return;
      }
      if (!output.error.empty()) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (write_error.empty()) write_error = output.error;
        interrupted = true;
        return;
      }
      ++ran;
      if (output.failed) ++failed;
    }
  };

  const auto worker = [&](int worker_index) {
    run_cases(worker_index);
    --running;
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker, j);
  ShowProgressUntilDone(options.progress, to_run, running, ran, failed);
  for (std::thread& thread : threads) thread.join();
  if (!write_error.empty()) throw InputError(write_error);
  outcome.ran = ran.load();
  outcome.failed = failed.load();
  outcome.interrupted =
      interrupted.load() || (options.stop_requested && options.stop_requested->load() &&
                             outcome.already_done + outcome.ran < outcome.shard_cases);
  for (long c = 0; c < sweep.cases; ++c) {
    if (!CaseIsDone(cases_dir, CaseDirectoryName(sweep, c))) ++outcome.missing;
  }
  if (outcome.missing == 0 && !outcome.interrupted) {
    CollectSweep(options.out_dir, sweep.laws);
    outcome.tables_written = true;
  }
  return outcome;
}

}  // namespace formation
