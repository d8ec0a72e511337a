// A sweep's tables from its cases: results.csv (every row), points.csv (per grid point: the
// success fraction and each metric's statistics) and timings.csv.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/csv.h"
#include "common/error.h"
#include "common/input_file.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "sweep/sweep_rows.h"
#include "sweep/sweep_runner.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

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

// Per grid point and row backend: each metric's values, successes and count.
struct PointStatistics {
  std::vector<std::vector<double>> metric_values;
  long cases = 0;
  long successes = 0;
};

// Whether a row that ran succeeded: a comparison row with the same formation mode under both
// backends, a backend's row with every robot settled in its slot.
bool RowSucceeded(const Sweep& sweep, const std::vector<std::string>& fields,
                  const std::string& backend, const std::vector<double>& numbers,
                  size_t first_metric) {
  if (backend.rfind("compare", 0) == 0) return numbers[9] == 0.0;  // mode_differences
  for (size_t r = 0; r < sweep.robots.size(); ++r) {
    const std::string& text = fields[first_metric + kMetricsBeforeRobots + r * kRobotColumns];
    if (text.empty() || !(std::strtod(text.c_str(), nullptr) < kSettledError)) return false;
  }
  return true;
}

// points.csv: per grid point and row backend, the success fraction and each metric's
// statistics.
std::string PointsTable(const Sweep& sweep, const std::vector<std::string>& row_backends,
                        const std::vector<PointStatistics>& points) {
  const std::vector<std::string>& metrics = MetricNames();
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
  return table;
}

}  // namespace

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
      const bool success = ok && RowSucceeded(sweep, fields, backend, numbers, first_metric);
      PointStatistics& point = points[static_cast<size_t>(c / sweep.samples) * row_backends.size() +
                                      static_cast<size_t>(found - row_backends.begin())];
      ++point.cases;
      if (success) ++point.successes;
      for (size_t m = 0; m < metrics.size(); ++m) point.metric_values[m].push_back(numbers[m]);
    }
    if (failed) ++outcome.failed;
  }

  results.Commit();
  WriteOrThrow(dir / "points.csv", PointsTable(sweep, row_backends, points));
  timings.Commit();
  return outcome;
}

}  // namespace formation
