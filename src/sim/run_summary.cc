#include "sim/run_summary.h"

#include <cmath>
#include <cstdio>

#include "common/number_format.h"

namespace formation {
namespace {

std::string Number(double value) { return std::isfinite(value) ? FormatNumber(value) : "null"; }

// A follower's desired distance or angle: the number, or the expression in t it follows.
std::string Shape(const RobotMetrics& m, double value, const std::string& expression) {
  if (m.follows.empty()) return "null";
  return expression.empty() ? Number(value) : JsonString(expression);
}

}  // namespace

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kUnstable:
      return "unstable";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kWriteFailed:
      return "write_failed";
    case RunStatus::kError:
      return "error";
  }
  return "unknown";
}

std::string SettledText(const RunSummary& summary) {
  constexpr size_t kNamed = 8;
  std::vector<std::string> unsettled;
  for (const RobotMetrics& robot : summary.robots) {
    if (robot.settling_time < 0.0) unsettled.push_back(robot.name);
  }
  const size_t count = summary.robots.size();
  if (count == 0) return "";  // it never started
  const std::string within = " settled within " + FormatNumber(kSettledError * 100) + " cm";
  if (unsettled.empty()) {
    return (count == 1 ? std::string("the robot") : "all " + std::to_string(count) + " robots") +
           within;
  }
  std::string text = std::to_string(count - unsettled.size()) + " of " + std::to_string(count) +
                     (count == 1 ? " robot" : " robots") + within + " (not ";
  for (size_t i = 0; i < std::min(unsettled.size(), kNamed); ++i) {
    text += (i ? ", " : "") + unsettled[i];
  }
  if (unsettled.size() > kNamed) text += " and " + std::to_string(unsettled.size() - kNamed) + " more";
  return text + ")";
}

std::string SummaryJson(const RunSummary& summary) {
  std::string out = "{\n";
  const auto field = [&](const char* key, const std::string& value, bool last = false) {
    out += std::string("  ") + JsonString(key) + ": " + value + (last ? "\n" : ",\n");
  };
  field("backend", JsonString(summary.backend));
  field("physics_engine", summary.physics_engine ? "true" : "false");
  field("scene", JsonString(summary.scene_name));
  field("scene_file", JsonString(summary.scene_source));
  field("scene_hash", JsonString(summary.scene_hash));
  field("version", JsonString(summary.version));
  field("dt", Number(summary.dt));
  field("duration", Number(summary.duration));
  field("steps", std::to_string(summary.steps));
  field("simulated_time", Number(summary.simulated_time));
  field("status", JsonString(RunStatusName(summary.status)));
  field("message", JsonString(summary.message));
  std::string warnings = "[";
  for (size_t i = 0; i < summary.warnings.size(); ++i) {
    warnings += (i ? ", " : "") + JsonString(summary.warnings[i]);
  }
  field("warnings", warnings + "]");
  std::string laws = "{";
  for (size_t i = 0; i < summary.laws.size(); ++i) {
    laws += (i ? ", " : "") + JsonString(summary.laws[i].first) + ": " +
            JsonString(summary.laws[i].second);
  }
  field("laws", laws + "}");
  field("settled", JsonString(SettledText(summary)));
  std::string robots = "[";
  for (size_t i = 0; i < summary.robots.size(); ++i) {
    const RobotMetrics& m = summary.robots[i];
    robots += std::string(i ? ",\n" : "\n") + "    {\"name\": " + JsonString(m.name) +
              ", \"follows\": " + (m.follows.empty() ? "null" : JsonString(m.follows)) +
              ", \"law\": " + JsonString(m.law) +
              ", \"distance\": " + Shape(m, m.distance, m.distance_expression) +
              ", \"angle\": " + Shape(m, m.angle, m.angle_expression) +
              ",\n     \"final_error\": " + Number(m.final_error) +
              ", \"rms_error_last_quarter\": " + Number(m.rms_error_last_quarter) +
              ", \"settling_time\": " + (m.settling_time < 0 ? "null" : Number(m.settling_time)) +
              ",\n     \"max_abs_v_cmd\": " + Number(m.max_abs_v_cmd) +
              ", \"backwards_fraction\": " + Number(m.backwards_fraction) +
              ", \"vbar_sign_flips\": " + std::to_string(m.vbar_sign_flips) +
              ", \"last_vbar_sign_flip_time\": " +
              (m.last_vbar_sign_flip_time < 0 ? "null" : Number(m.last_vbar_sign_flip_time)) + "}";
  }
  field("robots", robots + "\n  ]");
  // Only scenes with a link that is not ideal have this, so that other summaries stay as they were.
  if (!summary.links.empty()) {
    std::string links = "[";
    for (size_t i = 0; i < summary.links.size(); ++i) {
      const LinkReport& l = summary.links[i];
      links += std::string(i ? ",\n" : "\n") + "    {\"from\": " + JsonString(l.from) +
               ", \"to\": " + JsonString(l.to) + ", \"sent\": " + std::to_string(l.sent) +
               ", \"delivered\": " + std::to_string(l.delivered) +
               ", \"lost\": " + std::to_string(l.lost) + ", \"max_age\": " + Number(l.max_age) +
               "}";
    }
    field("links", links + "\n  ]");
  }
  field("plant", summary.plant_report, true);
  return out + "}\n";
}

std::string TimingJson(const RunSummary& summary) {
  std::string out = "{\n  \"backend\": " + JsonString(summary.backend) +
                    ",\n  \"simulated_time\": " + Number(summary.simulated_time) +
                    ",\n  \"wall_time\": " + Number(summary.wall_time) +
                    ",\n  \"real_time_factor\": " + Number(summary.real_time_factor) +
                    ",\n  \"threads\": " + std::to_string(summary.threads);
  for (const auto& [part, seconds] : summary.plant_wall_times) {
    out += ",\n  " + JsonString("wall_time_" + part) + ": " + Number(seconds);
  }
  return out + "\n}\n";
}

}  // namespace formation
