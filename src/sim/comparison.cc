#include "sim/comparison.h"

#include <algorithm>
#include <cmath>

#include "common/number_format.h"

namespace formation {

bool RecordingSink::Record(double time, const RobotStates& states, const ControlOutput&) {
  t.push_back(time);
  samples.push_back(states);
  return true;
}

Comparison CompareRuns(const Scene& scene, const RecordingSink& a, const RecordingSink& b) {
  Comparison comparison;
  const size_t robots = scene.robots.size();
  const size_t samples = std::min(a.t.size(), b.t.size());
  comparison.samples = static_cast<long>(samples);
  comparison.csv = "t,robot,dx,dy,dpos,dtheta\n";
  std::vector<double> squared(robots, 0.0);
  comparison.robots.resize(robots);
  for (size_t i = 0; i < robots; ++i) comparison.robots[i].name = scene.robots[i].name;
  for (size_t k = 0; k < samples; ++k) {
    const RobotStates& first = a.samples[k];
    const RobotStates& second = b.samples[k];
    for (size_t i = 0; i < robots; ++i) {
      const double dx = second.x[i] - first.x[i], dy = second.y[i] - first.y[i];
      const double dpos = std::hypot(dx, dy);
      const double dtheta = second.theta[i] - first.theta[i];
      RobotDeviation& deviation = comparison.robots[i];
      deviation.max_position = std::max(deviation.max_position, dpos);
      deviation.max_heading = std::max(deviation.max_heading, std::abs(dtheta));
      deviation.final_position = dpos;
      squared[i] += dpos * dpos;
      AppendNumber(a.t[k], &comparison.csv);
      comparison.csv += ',' + scene.robots[i].name;
      for (const double value : {dx, dy, dpos, dtheta}) {
        comparison.csv += ',';
        AppendNumber(value, &comparison.csv);
      }
      comparison.csv += '\n';
    }
  }
  for (size_t i = 0; i < robots; ++i) {
    comparison.robots[i].rms_position =
        samples ? std::sqrt(squared[i] / static_cast<double>(samples)) : 0.0;
  }
  return comparison;
}

std::string ComparisonJson(const Comparison& comparison, const RunSummary& a,
                           const RunSummary& b) {
  const auto number = [](double value) {
    return std::isfinite(value) ? FormatNumber(value) : std::string("null");
  };
  const auto metrics = [&](const RobotMetrics& m) {
    return "{\"final_error\": " + number(m.final_error) +
           ", \"rms_error_last_quarter\": " + number(m.rms_error_last_quarter) +
           ", \"settling_time\": " + (m.settling_time < 0 ? "null" : number(m.settling_time)) +
           ", \"max_abs_v_cmd\": " + number(m.max_abs_v_cmd) +
           ", \"backwards_fraction\": " + number(m.backwards_fraction) + "}";
  };
  std::string json = "{\n  \"first\": \"" + a.backend + "\", \"second\": \"" + b.backend +
                     "\",\n  \"samples_compared\": " + std::to_string(comparison.samples) +
                     ",\n  \"status\": {\"" + a.backend + "\": \"" + RunStatusName(a.status) +
                     "\", \"" + b.backend + "\": \"" + RunStatusName(b.status) +
                     "\"},\n  \"robots\": [";
  for (size_t i = 0; i < comparison.robots.size(); ++i) {
    const RobotDeviation& d = comparison.robots[i];
    json += std::string(i ? "," : "") + "\n    {\"name\": \"" + d.name +
            "\", \"max_position_deviation\": " + number(d.max_position) +
            ", \"rms_position_deviation\": " + number(d.rms_position) +
            ", \"final_position_deviation\": " + number(d.final_position) +
            ", \"max_heading_deviation\": " + number(d.max_heading);
    if (i < a.robots.size() && i < b.robots.size()) {
      json += ",\n     \"" + a.backend + "\": " + metrics(a.robots[i]) + ",\n     \"" +
              b.backend + "\": " + metrics(b.robots[i]);
    }
    json += "}";
  }
  return json + "\n  ]\n}\n";
}

}  // namespace formation
