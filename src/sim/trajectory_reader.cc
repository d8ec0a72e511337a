#include "sim/trajectory_reader.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>

#include "common/error.h"
#include "common/input_file.h"
#include "sim/trajectory_csv.h"

namespace formation {

std::vector<LoggedSample> ReadTrajectoryCsv(const std::string& path, const Scene& scene) {
  CheckInputFile(path, "trajectory log");
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open the trajectory log");
  std::string line;
  if (!std::getline(file, line) || line != kTrajectoryCsvHeader) {
    throw InputError(path + ":1: not a trajectory.csv (header differs)");
  }
  std::map<std::string, int> index;
  for (size_t i = 0; i < scene.robots.size(); ++i)
    index[scene.robots[i].name] = static_cast<int>(i);
  const int robots = static_cast<int>(scene.robots.size());
  std::vector<LoggedSample> samples;
  long number = 1;
  int in_sample = 0;
  while (std::getline(file, line)) {
    ++number;
    const std::string where = path + ":" + std::to_string(number);
    std::vector<std::string_view> cells;
    size_t start = 0;
    for (size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
      cells.emplace_back(line.data() + start, comma - start);
    }
    cells.emplace_back(line.data() + start, line.size() - start);
    if (cells.size() != 14) throw InputError(where + ": expected 14 columns");
    const auto number_at = [&](int column) {
      double value = 0.0;
      const std::string_view cell = cells[column];
      const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (result.ec != std::errc() || result.ptr != cell.data() + cell.size() ||
          !std::isfinite(value)) {
        throw InputError(where + ": column " + std::to_string(column + 1) + " (" +
                         std::string(cell) + ") is not a finite number");
      }
      return value;
    };
    const auto robot = index.find(std::string(cells[1]));
    if (robot == index.end()) {
      throw InputError(where + ": robot \"" + std::string(cells[1]) + "\" is not in the scene");
    }
    if (in_sample == 0) {
      if (!samples.empty() && !(number_at(0) > samples.back().t)) {
        throw InputError(where + ": t = " + std::string(cells[0]) +
                         " does not follow the previous sample's t");
      }
      samples.emplace_back();
      LoggedSample& sample = samples.back();
      sample.t = number_at(0);
      sample.states.Resize(robots);
      sample.x_ref.assign(robots, 0.0);
      sample.y_ref.assign(robots, 0.0);
    }
    LoggedSample& sample = samples.back();
    if (number_at(0) != sample.t || robot->second != in_sample) {
      throw InputError(where + ": rows of one sample must list every robot in scene order");
    }
    const int i = robot->second;
    sample.states.x[i] = number_at(2);
    sample.states.y[i] = number_at(3);
    sample.states.v[i] = number_at(4);
    sample.states.theta[i] = number_at(5);
    sample.x_ref[i] = number_at(8);
    sample.y_ref[i] = number_at(9);
    in_sample = (in_sample + 1) % robots;
  }
  if (in_sample != 0) throw InputError(path + ": the last sample is incomplete");
  if (samples.empty()) throw InputError(path + ": holds no samples");
  return samples;
}

}  // namespace formation
