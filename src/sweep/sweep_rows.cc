#include "sweep/sweep_rows.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/csv.h"
#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "sweep/sweep_runner.h"

namespace formation {

namespace fs = std::filesystem;

namespace {

// A robot that never settled has an infinite settling time, so that maxima and quantiles of
// settling times stay meaningful.
double Settling(double time) { return time < 0.0 ? INFINITY : time; }

}  // namespace

// The metrics of a row that points.csv summarises, in results.csv's column order.
const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = {
      "max_final_error", "max_rms_error_last25",   "max_settling_time",   "max_backwards_fraction",
      "collisions",      "max_saturated_fraction", "max_final_deviation", "max_position_deviation",
      "differences",     "mode_differences"};
  return names;
}

std::string Number(double value) { return std::isnan(value) ? std::string() : FormatNumber(value); }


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

bool CaseIsDone(const fs::path& cases, const std::string& name) {
  return fs::exists(cases / name / "row.csv");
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

}  // namespace formation
