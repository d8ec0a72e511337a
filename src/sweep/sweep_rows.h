#pragma once
// The rows of a sweep's results.csv: what each case writes (row.csv) and collect reads back,
// and the files of a sweep directory. Private to the sweep library.

#include <filesystem>
#include <string>
#include <vector>

#include "run/run_scene.h"
#include "sim/run_summary.h"
#include "sweep/sweep_file.h"

namespace formation {

/// The metrics of a row that points.csv summarises, in results.csv's column order.
const std::vector<std::string>& MetricNames();
/// Metrics 0-3 come before the per-robot columns, the rest after them.
constexpr size_t kMetricsBeforeRobots = 4;
constexpr size_t kMetricCount = 10;
constexpr size_t kRobotColumns = 4;  // final_error, rms_error_last25, settling_time, backwards

/// A row's numbers, as collect reads them back.
struct RowNumbers {
  long case_index = 0;
  std::string backend;
  bool success = false;
  bool ok = false;
  std::vector<double> metrics;  // NaN where the row has none
};

/// A number as the tables write it: "" for NaN (no value).
std::string Number(double value);

/// One row's values before they become text.
struct RunRowValues {
  std::string status;
  long steps = 0;
  std::vector<double> robot;  // per robot kRobotColumns values
  double metrics[kMetricCount];
  std::string message;
};

/// The row of case `c`'s run on `backend` (or a comparison row), as results.csv has it.
std::string RowText(const Sweep& sweep, const SweepCase& c, const std::string& backend,
                    const std::string& law, const RunRowValues& row);
/// A run's row.
RunRowValues RunRow(const RunSummary& summary);
/// Backend k's run against the first's.
RunRowValues CompareRow(const CompareResult& result, size_t k);
/// The row of a case whose scene the reader refused.
RunRowValues BadInputRow(const std::string& message);

/// Whether CASES/<name> holds a whole case.
bool CaseIsDone(const std::filesystem::path& cases, const std::string& name);

/// A file's bytes ("" when it cannot be read).
std::string ReadText(const std::filesystem::path& path);
/// Writes `text` to `path` whole (WriteFileAtomically) and returns the path; throws OutputError.
std::string WriteOrThrow(const std::filesystem::path& path, const std::string& text);

}  // namespace formation
