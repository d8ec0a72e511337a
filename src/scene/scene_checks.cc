#include "scene/scene_checks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <utility>

#include "common/error.h"
#include "common/number_format.h"
#include "input/expression.h"
#include "scene/law_schema.h"

namespace formation {
namespace {

const auto kCoordinate = [](double v) { return std::abs(v) <= kMaxAbsoluteCoordinate; };
const auto kDistance = [](double v) { return v > 0.0 && v <= kMaxAbsoluteCoordinate; };

}  // namespace

void CheckLinks(const Scene& scene) {
  for (const RobotSpec& robot : scene.robots) {
    if (robot.link.period == 0.0) continue;
    const double ratio = robot.link.period / scene.time.dt;
    if (std::abs(ratio - std::round(ratio)) > kWholeRatioTolerance * std::max(1.0, ratio) ||
        std::round(ratio) < 1.0) {
      throw InputError(robot.link_origin + ".period = " + FormatNumber(robot.link.period) +
                       ". Violated constraint: a whole number of control periods (dt = " +
                       FormatNumber(scene.time.dt) + " s)");
    }
  }
}

void CheckTime(const TimeConfig& time, const PhysicsConfig& physics, const std::string& where) {
  auto fail = [&](const std::string& problem) { throw InputError(where + ": " + problem); };
  if (!(time.dt > 0.0) || !std::isfinite(time.dt)) {
    fail("dt = " + FormatNumber(time.dt) + ". Violated constraint: dt > 0");
  }
  if (!(time.duration > 0.0) || !std::isfinite(time.duration)) {
    fail("duration = " + FormatNumber(time.duration) + ". Violated constraint: duration > 0");
  }
  if (!(time.log_every > 0.0) || !std::isfinite(time.log_every)) {
    fail("log_every = " + FormatNumber(time.log_every) + ". Violated constraint: log_every > 0");
  }
  if (time.dt > time.duration) {
    fail("dt = " + FormatNumber(time.dt) + " is longer than duration = " +
         FormatNumber(time.duration) + ". Violated constraint: dt <= duration");
  }
  const auto is_whole = [](double ratio) {
    return std::abs(ratio - std::round(ratio)) <= kWholeRatioTolerance * std::max(1.0, ratio);
  };
  if (time.duration / time.dt > kMaxSteps) {
    fail("duration / dt = " + FormatNumber(time.duration / time.dt) +
         " control steps. Violated "
         "constraint: at most 1e9 steps (about a day of wall time for a small formation)");
  }
  if (!is_whole(time.duration / time.dt)) {
    fail("duration = " + FormatNumber(time.duration) +
         " is not a whole number of dt = " + FormatNumber(time.dt) + " steps");
  }
  if (time.log_every < time.dt || !is_whole(time.log_every / time.dt)) {
    fail("log_every = " + FormatNumber(time.log_every) +
         " is not a whole multiple of dt = " + FormatNumber(time.dt));
  }
  if (physics.rate > 0.0 &&
      (time.dt * physics.rate < 1.0 - kWholeRatioTolerance || !is_whole(time.dt * physics.rate))) {
    fail("dt = " + FormatNumber(time.dt) +
         " is not a whole number of physics steps at "
         "physics.rate = " +
         FormatNumber(physics.rate) + " Hz (dt·rate = " + FormatNumber(time.dt * physics.rate) +
         "); choose a rate that is a multiple of 1/dt = " + FormatNumber(1.0 / time.dt) +
         " Hz, or 0 for automatic");
  }
}

// Paths and disturbances must be finite at every control instant: a pole (1/(t-1)) or a
// domain error (sqrt(t-5)) would otherwise end the run as unstable at that instant. Runs of
// more than kMaxScannedInstants steps are checked at that many evenly spaced instants, so a
// long scene still loads in well under a second.

namespace {

// What an expression's values must be at every control instant.
enum class Range { kFinite, kWithinCoordinates, kPositiveDistance };

bool InRange(double value, Range range) {
  switch (range) {
    case Range::kFinite:
      return std::isfinite(value);
    case Range::kWithinCoordinates:
      return kCoordinate(value);
    case Range::kPositiveDistance:
      return kDistance(value);
  }
  return false;
}

const char* RangeText(Range range) {
  switch (range) {
    case Range::kFinite:
      return "finite";
    case Range::kWithinCoordinates:
      return "finite and within ±1e7";
    case Range::kPositiveDistance:
      return "in (0, 1e7]";
  }
  return "";
}

// The first instant (t, value) at which `expression` is not in `range` over a run of `steps`
// control steps of `dt` (checking every `stride`-th), or nothing. Remembered per text and
// timing: a sweep loads the same scene's expressions thousands of times, and scanning them
// costs ~1 ms per 10 s of run.
std::optional<std::pair<double, double>> FirstOutOfRange(const Expression& expression, double dt,
                                                         long steps, long stride, Range range) {
  static std::mutex mutex;
  static std::map<std::string, std::optional<std::pair<double, double>>> known;
  constexpr size_t kRemembered = 4096;
  const std::string key = expression.text() + "\n" + FormatNumber(dt) + " " +
                          std::to_string(steps) + " " + std::to_string(stride) + " " +
                          RangeText(range);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto found = known.find(key);
    if (found != known.end()) return found->second;
  }
  std::optional<std::pair<double, double>> bad;
  for (long k = 0; k <= (expression.is_constant() ? 0 : steps); k += stride) {
    const double t = static_cast<double>(k) * dt;
    const double value = expression.Evaluate(t);
    if (!InRange(value, range)) {
      bad = std::make_pair(t, value);
      break;
    }
  }
  const std::lock_guard<std::mutex> lock(mutex);
  if (known.size() >= kRemembered) known.clear();
  known.emplace(key, bad);
  return bad;
}

}  // namespace

void CheckExpressionsOverTheRun(const std::string& source, const Scene& scene) {
  struct Checked {
    std::string key_path, text;
    Range range;
  };
  std::vector<Checked> expressions = {{"leader.path.x", scene.path.x, Range::kFinite},
                                      {"leader.path.y", scene.path.y, Range::kFinite}};
  for (const RobotSpec& robot : scene.robots) {
    expressions.push_back({robot.key_path + ".disturbance.v", robot.disturbance.v, Range::kFinite});
    expressions.push_back(
        {robot.key_path + ".disturbance.theta", robot.disturbance.theta, Range::kFinite});
    if (!robot.distance_expression.empty()) {
      expressions.push_back(
          {robot.key_path + ".distance", robot.distance_expression, Range::kPositiveDistance});
    }
    if (!robot.angle_expression.empty()) {
      expressions.push_back(
          {robot.key_path + ".angle", robot.angle_expression, Range::kWithinCoordinates});
    }
  }
  std::set<std::pair<std::string, Range>> checked;
  const long steps = std::lround(scene.time.duration / scene.time.dt);
  const long stride = std::max(1L, steps / kMaxScannedInstants);
  for (const auto& [key_path, text, range] : expressions) {
    if (!checked.insert({text, range}).second) continue;
    const auto origin = scene.expression_origins.find(text);
    const std::string where =
        origin != scene.expression_origins.end() ? origin->second : source + ": " + key_path;
    const Expression expression(text, where);
    if (const auto bad = FirstOutOfRange(expression, scene.time.dt, steps, stride, range)) {
      throw InputError(where + " = " + Quoted(text) + " is " + FormatNumber(bad->second) +
                       " at t = " + FormatTime(bad->first) + " s. Violated constraint: " +
                       RangeText(range) + " at every control instant");
    }
  }
}

void AddWarnings(Scene* scene) {
  const TimeConfig& time = scene->time;
  if (time.log_every > time.duration) {
    scene->warnings.push_back(
        "time.log_every = " + FormatNumber(time.log_every) +
        " s is longer than the run (duration = " + FormatNumber(time.duration) +
        " s): the log holds t = 0 only. Log at most every duration.");
  }
  std::map<double, std::vector<std::string>> coarse;  // robots by their fastest lag
  for (const RobotSpec& robot : scene->robots) {
    const double fastest = std::max(robot.lag.lambda_v, robot.lag.lambda_theta);
    if (fastest * time.dt > 0.2)
      coarse[fastest].push_back(robot.key_path + " (" + robot.name + ")");
  }
  // A switch in d(t) or φ(t) moves the slot by a step; the finite differences of the slot's
  // velocity and acceleration then spike for the control instants around it.
  for (const RobotSpec& robot : scene->robots) {
    for (const auto& [key, text] :
         {std::pair<const char*, const std::string&>{"distance", robot.distance_expression},
          {"angle", robot.angle_expression}}) {
      if (text.find_first_of("?<>") == std::string::npos) continue;
      scene->warnings.push_back(
          robot.key_path + "." + key + " = " + Quoted(text) +
          " switches between pieces: a step in " + (std::string(key) == "distance" ? "d" : "φ") +
          " is a step in the slot, and the slot's velocity and acceleration spike where it "
          "switches. A smooth transition (e.g. 0.5*(1 + tanh((t - t0)/w))) changes the same "
          "shape without the jump.");
    }
  }
  for (auto rate = coarse.rbegin(); rate != coarse.rend(); ++rate) {
    scene->warnings.push_back(NameList(rate->second) + ": dt = " + FormatNumber(time.dt) +
                              " is coarse for a max rate of " + FormatNumber(rate->first) +
                              " 1/s; the sampled loop may go unstable. Try dt <= " +
                              FormatNumber(0.05 / rate->first) + ".");
  }
  // And what each law says of its robots' keys.
  LawContext context;
  context.dt = time.dt;
  for (std::string& warning : LawWarnings(*scene, context)) {
    scene->warnings.push_back(std::move(warning));
  }
}

}  // namespace formation
