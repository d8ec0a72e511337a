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
#include "common/worker_pool.h"
#include "run/run_directory.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"
#include "sim/run_summary.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// The metrics of a row that points.csv summarises, in results.csv's column order.
const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = {
      "max_final_error", "max_rms_error_last25",   "max_settling_time",   "max_backwards_fraction",
      "collisions",      "max_saturated_fraction", "max_final_deviation", "max_position_deviation",
      "differences",     "mode_differences"};
  return names;
}
// Metrics 0-3 come before the per-robot columns, the rest after them.
constexpr size_t kMetricsBeforeRobots = 4;
constexpr size_t kMetricCount = 10;
constexpr size_t kRobotColumns = 4;  // final_error, rms_error_last25, settling_time, backwards

// A row's numbers, as collect reads them back.
struct RowNumbers {
  long case_index = 0;
  std::string backend;
  bool success = false;
  bool ok = false;
  std::vector<double> metrics;  // NaN where the row has none
};

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text)
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return quoted + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"', ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::string Number(double value) { return std::isnan(value) ? std::string() : FormatNumber(value); }
// A robot that never settled has an infinite settling time, so that maxima and quantiles of
// settling times stay meaningful.
double Settling(double time) { return time < 0.0 ? INFINITY : time; }

struct RunRowValues {
  std::string status;
  long steps = 0;
  std::vector<double> robot;  // per robot kRobotColumns values
  double metrics[kMetricCount];
  std::string message;
};

std::string RowText(const Sweep& sweep, const SweepCase& c, const std::string& backend,
                    const std::string& law, const RunRowValues& row) {
  std::string text = std::to_string(c.index) + "," + backend;
  for (const std::string& value : c.values) text += "," + CsvField(value);
  text += "," + CsvField(law) + "," + row.status + "," + std::to_string(row.steps);
  for (size_t m = 0; m < kMetricsBeforeRobots; ++m) text += "," + Number(row.metrics[m]);
  for (size_t i = 0; i < sweep.robots.size() * kRobotColumns; ++i) {
    text += "," + (i < row.robot.size() ? Number(row.robot[i]) : std::string());
  }
  for (size_t m = kMetricsBeforeRobots; m < kMetricCount; ++m) text += "," + Number(row.metrics[m]);
  return text + "," + CsvField(row.message) + "\n";
}

RunRowValues RunRow(const RunSummary& summary) {
  RunRowValues row;
  row.status = RunStatusName(summary.status);
  row.steps = summary.steps;
  // A case that ran to the end but whose formation did not hold says so where a reader of
  // the table looks for why.
  const bool unsettled = std::any_of(summary.robots.begin(), summary.robots.end(),
                                     [](const RobotMetrics& r) { return r.settling_time < 0; });
  row.message = summary.message.empty() && unsettled ? SettledText(summary) : summary.message;
  std::fill(std::begin(row.metrics), std::end(row.metrics), NAN);
  double max_final = 0, max_rms = 0, max_settling = 0, max_backwards = 0, saturated = NAN;
  long collisions = 0;
  bool physics = false;
  for (const RobotMetrics& robot : summary.robots) {
    max_final = std::max(max_final, robot.final_error);
    max_rms = std::max(max_rms, robot.rms_error_last_quarter);
    max_settling = std::max(max_settling, Settling(robot.settling_time));
    max_backwards = std::max(max_backwards, robot.backwards_fraction);
    row.robot.insert(row.robot.end(), {robot.final_error, robot.rms_error_last_quarter,
                                       Settling(robot.settling_time), robot.backwards_fraction});
    if (!std::isnan(robot.plant.saturated_fraction)) {
      physics = true;
      saturated = std::isnan(saturated) ? robot.plant.saturated_fraction
                                        : std::max(saturated, robot.plant.saturated_fraction);
    }
    collisions += robot.plant.collisions;
  }
  if (!summary.robots.empty()) {
    row.metrics[0] = max_final, row.metrics[1] = max_rms, row.metrics[2] = max_settling,
    row.metrics[3] = max_backwards;
  }
  if (physics) row.metrics[4] = static_cast<double>(collisions), row.metrics[5] = saturated;
  return row;
}

// Backend k's run against the first's.
RunRowValues CompareRow(const CompareResult& result, size_t k) {
  const RunSummary& first = result.runs[0].summary;
  const RunSummary& other = result.runs[k].summary;
  const Comparison& comparison = result.comparisons[k - 1];
  RunRowValues row;
  row.status = RunStatusName(first.status != RunStatus::kOk ? first.status : other.status);
  row.message = first.status != RunStatus::kOk ? first.message : other.message;
  if (row.status == std::string("ok") && result.status == RunStatus::kWriteFailed) {
    row.status = RunStatusName(result.status);
    row.message = result.message;
  }
  row.steps = std::min(first.steps, other.steps);
  std::fill(std::begin(row.metrics), std::end(row.metrics), NAN);
  double max_final = 0, max_position = 0;
  for (const RobotDeviation& d : comparison.robots) {
    max_final = std::max(max_final, d.final_position);
    max_position = std::max(max_position, d.max_position);
  }
  row.metrics[6] = max_final, row.metrics[7] = max_position;
  row.metrics[8] = static_cast<double>(comparison.differences.size());
  row.metrics[9] = static_cast<double>(comparison.mode_differences);
  return row;
}

RunRowValues BadInputRow(const std::string& message) {
  RunRowValues row;
  row.status = "bad_input";
  row.message = message;
  std::fill(std::begin(row.metrics), std::end(row.metrics), NAN);
  return row;
}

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

bool CaseIsDone(const fs::path& cases, const std::string& name) {
  return fs::exists(cases / name / "row.csv");
}

// Quantile of sorted values, linear between order statistics (NumPy's default).
double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  if (fraction == 0.0 || sorted[below] == sorted[above]) return sorted[below];
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

void AppendStatistics(std::vector<double> values, std::string* text) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) {
    *text += ",,,,,";
    return;
  }
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  double square = 0.0;
  for (double v : values) square += (v - mean) * (v - mean);
  const double std =
      values.size() > 1 ? std::sqrt(square / static_cast<double>(values.size() - 1)) : 0.0;
  for (double v :
       {mean, std, Quantile(values, 0.05), Quantile(values, 0.5), Quantile(values, 0.95)}) {
    *text += "," + Number(v);
  }
}

// A table written as it is built, under a temporary name renamed by Commit(), so that readers
// see the old table or the whole new one. Throws InputError when the file cannot be written.
class StreamedTable {
 public:
  explicit StreamedTable(const fs::path& path)
      : path_(path),
        temporary_(path.string() + ".tmp." + std::to_string(::getpid())),
        file_(temporary_.string()) {}
  ~StreamedTable() {
    if (committed_) return;
    file_.Close();
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
  void Write(const std::string& text) {
    if (!file_.Write(text)) throw InputError(file_.error());
  }
  void Commit() {
    if (!file_.Close()) throw InputError(file_.error());
    std::error_code error;
    fs::rename(temporary_, path_, error);
    if (error) throw InputError(path_.string() + ": cannot write the file: " + error.message());
    committed_ = true;
  }

 private:
  fs::path path_;
  fs::path temporary_;
  OutputFile file_;
  bool committed_ = false;
};

Sweep LoadResolvedSweep(const fs::path& dir, const std::shared_ptr<const LawCatalog>& laws) {
  if (!fs::exists(dir / "sweep.yaml")) {
    throw InputError(dir.string() +
                     ": not a sweep directory (no sweep.yaml); `formation sweep SWEEP.yaml "
                     "--out " +
                     dir.string() + "` makes one");
  }
  return LoadSweepFile((dir / "sweep.yaml").string(), {}, laws);
}

std::string ReadText(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string WriteOrThrow(const fs::path& path, const std::string& text) {
  const std::string error = WriteFileAtomically(path.string(), text);
  if (!error.empty()) throw OutputError(error);
  return path.string();
}

}  // namespace

CaseOutcome RunSweepCase(const Sweep& sweep, long index, const std::string& cases_dir_text,
                         int worker, const std::atomic<bool>* stop_requested,
                         const std::map<std::string, LawFactory>& laws) {
  const fs::path cases_dir = cases_dir_text;
  const std::string name = CaseDirectoryName(sweep, index);
  const fs::path temporary = cases_dir / ("." + name + ".tmp." + std::to_string(::getpid()) + "." +
                                          std::to_string(worker));
  std::error_code ignored;
  if (!fs::create_directory(temporary, ignored)) {
    // What a process killed mid-case left under this worker's name.
    fs::remove_all(temporary, ignored);
    fs::create_directories(temporary, ignored);
  }
  // Held through the rename (the lock is on a file inside, which moves with it), so that a
  // resuming shard never takes a live case for an abandoned one.
  const DirectoryLock lock = LockCaseDirectory(temporary.string());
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

std::string CaseDirectoryName(const Sweep& sweep, long index) {
  const int width = static_cast<int>(std::to_string(std::max(1L, sweep.cases - 1)).size());
  char name[32];
  std::snprintf(name, sizeof(name), "%0*ld", width, index);
  return name;
}

std::string ResultsHeader(const Sweep& sweep) {
  std::string header = "case,backend";
  for (const std::string& column : sweep.value_columns()) header += "," + CsvField(column);
  header += ",law,status,steps";
  for (int m = 0; m < 4; ++m) header += "," + MetricNames()[m];
  for (const std::string& robot : sweep.robots) {
    for (const char* metric :
         {"final_error", "rms_error_last25", "settling_time", "backwards_fraction"}) {
      header += "," + CsvField(robot + "." + metric);
    }
  }
  for (size_t m = kMetricsBeforeRobots; m < kMetricCount; ++m) header += "," + MetricNames()[m];
  return header + ",message\n";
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
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker, j);
  const bool terminal = options.progress && isatty(STDERR_FILENO);
  double last_report = 0.0;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const long done = ran.load();
    const bool finished = running.load() == 0;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.progress && (terminal || elapsed - last_report >= 10.0)) {
      last_report = elapsed;
      const double fraction =
          to_run == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(to_run);
      const double remaining = done > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
      const int width = 30, filled = static_cast<int>(fraction * width);
      std::fprintf(stderr, "%s[%.*s%*s] %ld/%ld cases, %ld failed, %.0f s, eta %.0f s %s",
                   terminal ? "\r" : "", filled, "##############################", width - filled,
                   "", done, to_run, failed.load(), elapsed, remaining, terminal ? "" : "\n");
    }
    if (finished) break;
  }
  for (std::thread& thread : threads) thread.join();
  if (terminal) std::fprintf(stderr, "\r\033[K");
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

CollectOutcome CollectSweep(const std::string& dir_text,
                            const std::shared_ptr<const LawCatalog>& laws) {
  const fs::path dir = dir_text;
  const Sweep sweep = LoadResolvedSweep(dir, laws);
  CollectOutcome outcome;
  outcome.cases = sweep.cases;
  const std::vector<std::string>& metrics = MetricNames();
  const size_t values = sweep.value_columns().size();
  const size_t status_column = 2 + values + 1;  // after case, backend, the values and law
  const size_t first_metric = status_column + 2;
  const size_t robot_columns = sweep.robots.size() * kRobotColumns;
  std::vector<std::string> row_backends = sweep.backends;
  for (const std::string& row : sweep.compare_rows()) row_backends.push_back(row);

  // The row tables are streamed to their files (10^5 cases make ~30 MB of rows); only each
  // metric's values stay in memory, for the quantiles of points.csv.
  StreamedTable results(dir / "results.csv");
  StreamedTable timings(dir / "timings.csv");
  results.Write(ResultsHeader(sweep));
  timings.Write("case,backend,wall_time\n");
  // Per grid point and row backend: each metric's values, successes and count.
  struct PointStatistics {
    std::vector<std::vector<double>> metric_values;
    long cases = 0;
    long successes = 0;
  };
  std::vector<PointStatistics> points(static_cast<size_t>(sweep.grid_points) * row_backends.size());
  for (PointStatistics& point : points) point.metric_values.resize(metrics.size());
  const fs::path cases_dir = dir / "cases";
  for (long c = 0; c < sweep.cases; ++c) {
    const fs::path case_dir = cases_dir / CaseDirectoryName(sweep, c);
    if (!fs::exists(case_dir / "row.csv")) continue;
    ++outcome.present;
    const std::string rows = ReadText(case_dir / "row.csv");
    timings.Write(ReadText(case_dir / "timing.csv"));
    results.Write(rows);
    bool failed = false;
    std::istringstream lines(rows);
    for (std::string line; std::getline(lines, line);) {
      const std::vector<std::string> fields = SplitCsvLine(line);
      const size_t expected_fields = first_metric + kMetricCount + robot_columns + 1;
      if (fields.size() != expected_fields) {
        throw InputError((case_dir / "row.csv").string() + ": a row with " +
                         std::to_string(fields.size()) + " fields; the sweep's rows have " +
                         std::to_string(expected_fields) +
                         " (was the case written by another version?)");
      }
      const std::string& backend = fields[1];
      const auto found = std::find(row_backends.begin(), row_backends.end(), backend);
      if (found == row_backends.end()) continue;
      const bool ok = fields[status_column] == "ok";
      failed = failed || !ok;
      std::vector<double> numbers(metrics.size(), NAN);
      for (size_t m = 0; m < metrics.size(); ++m) {
        const std::string& text =
            fields[m < kMetricsBeforeRobots ? first_metric + m : first_metric + robot_columns + m];
        if (!text.empty()) numbers[m] = std::strtod(text.c_str(), nullptr);
      }
      bool success = ok;
      if (backend.rfind("compare", 0) == 0) {
        // The same formation mode under both backends.
        success = success && numbers[9] == 0.0;
      } else {
        for (size_t r = 0; r < sweep.robots.size(); ++r) {
          const std::string& text = fields[first_metric + kMetricsBeforeRobots + r * kRobotColumns];
          success = success && !text.empty() && std::strtod(text.c_str(), nullptr) < kSettledError;
        }
      }
      PointStatistics& point = points[static_cast<size_t>(c / sweep.samples) * row_backends.size() +
                                      static_cast<size_t>(found - row_backends.begin())];
      ++point.cases;
      if (success) ++point.successes;
      for (size_t m = 0; m < metrics.size(); ++m) point.metric_values[m].push_back(numbers[m]);
    }
    if (failed) ++outcome.failed;
  }

  std::string table = "point,backend";
  for (const GridKey& key : sweep.grid) table += "," + CsvField(key.name);
  table += ",samples,success_fraction";
  for (const std::string& metric : metrics) {
    for (const char* statistic : {"mean", "std", "q05", "q50", "q95"}) {
      table += "," + metric + "." + statistic;
    }
  }
  table += "\n";
  for (long p = 0; p < sweep.grid_points; ++p) {
    const std::vector<std::string> grid_values = GridPointValues(sweep, p);
    for (size_t b = 0; b < row_backends.size(); ++b) {
      const PointStatistics& point = points[static_cast<size_t>(p) * row_backends.size() + b];
      table += std::to_string(p) + "," + row_backends[b];
      for (const std::string& value : grid_values) table += "," + CsvField(value);
      table += "," + std::to_string(point.cases) + "," +
               (point.cases > 0 ? FormatNumber(static_cast<double>(point.successes) /
                                               static_cast<double>(point.cases))
                                : std::string());
      for (const std::vector<double>& metric_values : point.metric_values) {
        AppendStatistics(metric_values, &table);
      }
      table += "\n";
    }
  }
  results.Commit();
  WriteOrThrow(dir / "points.csv", table);
  timings.Commit();
  return outcome;
}

}  // namespace formation
