#include "scene/scene_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/number_format.h"
#include "scene/expression.h"

namespace formation {
namespace {

// Whole-number ratios (duration/dt, log_every/dt) may be off by rounding in the decimal
// text; this much relative slack still means "a whole number".
constexpr double kWholeRatioTolerance = 1e-9;

// Beyond this, a heading or position is not a typo we could act on but a unit error.
constexpr double kMaxAbsoluteCoordinate = 1e7;  // [m] or [rad]

std::string HashBytes(const std::string& bytes) {
  // FNV-1a, 64 bit: enough to tell two scene files apart, and dependency-free.
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(hash));
  return std::string("fnv1a64:") + text;
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// Reads one YAML document, carrying the file name so every message can say where it is.
class SceneReader {
 public:
  explicit SceneReader(std::string source) : source_(std::move(source)) {}

  // "file:line:col: key_path" for messages about `node`.
  std::string Where(const YAML::Node& node, const std::string& key_path) const {
    const YAML::Mark mark = node.Mark();
    std::string where = source_;
    if (mark.line >= 0) {
      where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    }
    return where + ": " + key_path;
  }

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key_path,
                         const std::string& problem) const {
    throw InputError(Where(node, key_path) + ": " + problem);
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  void RequireMap(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) Fail(node, path, "expected a mapping of keys, got " + Describe(node));
  }

  // Every key of `node` must be one of `allowed`; unknown keys usually are typos.
  void CheckKeys(const YAML::Node& node, const std::string& path,
                 const std::vector<std::string>& allowed) const {
    RequireMap(node, path);
    std::set<std::string> seen;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) Fail(entry.first, path, "keys must be plain names");
      const std::string key = entry.first.Scalar();
      if (!seen.insert(key).second) Fail(entry.first, Join(path, key), "duplicate key");
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string best;
      int best_distance = 3;
      for (const std::string& candidate : allowed) {
        const int distance = EditDistance(key, candidate);
        if (distance < best_distance) best = candidate, best_distance = distance;
      }
      std::string known;
      for (const std::string& candidate : allowed) known += (known.empty() ? "" : ", ") + candidate;
      Fail(entry.first, Join(path, key),
           "unknown key" + (best.empty() ? "" : " (did you mean '" + best + "'?)") +
               "; allowed here: " + known);
    }
  }

  YAML::Node Require(const YAML::Node& map, const std::string& path, const std::string& key) const {
    const YAML::Node child = map[key];
    if (!child) Fail(map, path, "missing required key '" + key + "'");
    return child;
  }

  double Number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) Fail(node, path, "expected a number, got " + Describe(node));
    const std::string& text = node.Scalar();
    double value = 0.0;
    if (!YAML::convert<double>::decode(node, value)) {
      // A constant expression such as "pi/4" reads better than 0.7853981634.
      std::optional<double> constant = ConstantExpression(text);
      if (!constant) Fail(node, path, "= \"" + text + "\": expected a number");
      value = *constant;
    }
    if (!std::isfinite(value)) Fail(node, path, "= " + text + ": must be a finite number");
    return value;
  }

  // Reads `key` of `map` into *value when present, checking `constraint` (text shown when the
  // check fails, e.g. "> 0").
  void OptionalNumber(const YAML::Node& map, const std::string& path, const std::string& key,
                      double* value, const std::function<bool(double)>& check = nullptr,
                      const std::string& constraint = "") const {
    const YAML::Node child = map[key];
    if (!child) return;
    const std::string child_path = Join(path, key);
    const double read = Number(child, child_path);
    if (check && !check(read)) {
      Fail(child, child_path, "= " + child.Scalar() + ". Violated constraint: " + key + " " +
                                  constraint);
    }
    *value = read;
  }

  std::string String(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) Fail(node, path, "expected a text value, got " + Describe(node));
    return node.Scalar();
  }

  // An expression in t, given as text or as a plain number.
  void OptionalExpression(const YAML::Node& map, const std::string& path, const std::string& key,
                          std::string* text) const {
    const YAML::Node child = map[key];
    if (!child) return;
    const std::string child_path = Join(path, key);
    *text = String(child, child_path);
    CheckExpression(*text, Where(child, child_path));
  }

  const std::string& source() const { return source_; }

 private:
  static std::string Describe(const YAML::Node& node) {
    if (node.IsMap()) return "a mapping";
    if (node.IsSequence()) return "a list";
    if (node.IsNull()) return "nothing (null)";
    return "\"" + node.Scalar() + "\"";
  }

  static std::optional<double> ConstantExpression(const std::string& text) {
    try {
      Expression expression(text, "");
      if (!expression.is_constant()) return std::nullopt;
      return expression.Evaluate(0.0);
    } catch (const InputError&) {
      return std::nullopt;
    }
  }

  std::string source_;
};

const auto kPositive = [](double v) { return v > 0.0; };
const auto kNonNegative = [](double v) { return v >= 0.0; };
const auto kCoordinate = [](double v) { return std::abs(v) <= kMaxAbsoluteCoordinate; };

void ReadTime(const SceneReader& reader, const YAML::Node& node, TimeConfig* time) {
  reader.CheckKeys(node, "time", {"duration", "dt", "log_every"});
  reader.OptionalNumber(node, "time", "duration", &time->duration, kPositive, "> 0");
  reader.OptionalNumber(node, "time", "dt", &time->dt, kPositive, "> 0");
  reader.OptionalNumber(node, "time", "log_every", &time->log_every, kPositive, "> 0");
}

void ReadLag(const SceneReader& reader, const YAML::Node& node, const std::string& path,
             LagParams* lag) {
  reader.CheckKeys(node, path, {"lambda_v", "lambda_theta"});
  reader.OptionalNumber(node, path, "lambda_v", &lag->lambda_v, kPositive, "> 0");
  reader.OptionalNumber(node, path, "lambda_theta", &lag->lambda_theta, kPositive, "> 0");
}

void ReadController(const SceneReader& reader, const YAML::Node& node, const std::string& path,
                    ControllerParams* controller) {
  reader.CheckKeys(node, path,
                   {"lambda", "k", "switch", "switch_slope", "v_min", "v_max", "omega_max"});
  reader.OptionalNumber(node, path, "lambda", &controller->lambda, kPositive, "> 0");
  reader.OptionalNumber(node, path, "k", &controller->k, kNonNegative, ">= 0");
  if (const YAML::Node child = node["switch"]) {
    const std::string child_path = SceneReader::Join(path, "switch");
    const std::string value = reader.String(child, child_path);
    if (value == "tanh") {
      controller->switch_function = SwitchFunction::kTanh;
    } else if (value == "sign") {
      controller->switch_function = SwitchFunction::kSign;
    } else {
      reader.Fail(child, child_path, "= \"" + value + "\": expected tanh or sign");
    }
  }
  reader.OptionalNumber(node, path, "switch_slope", &controller->switch_slope, kPositive, "> 0");
  reader.OptionalNumber(node, path, "v_min", &controller->v_min, kPositive, "> 0");
  reader.OptionalNumber(node, path, "v_max", &controller->v_max, kPositive, "> 0");
  reader.OptionalNumber(node, path, "omega_max", &controller->omega_max, kPositive, "> 0");
}

void ReadDisturbance(const SceneReader& reader, const YAML::Node& node, const std::string& path,
                     DisturbanceSpec* disturbance) {
  reader.CheckKeys(node, path, {"v", "theta"});
  reader.OptionalExpression(node, path, "v", &disturbance->v);
  reader.OptionalExpression(node, path, "theta", &disturbance->theta);
}

void ReadStart(const SceneReader& reader, const YAML::Node& node, const std::string& path,
               StartState* start) {
  reader.CheckKeys(node, path, {"x", "y", "v", "theta"});
  reader.Require(node, path, "x");
  reader.Require(node, path, "y");
  reader.OptionalNumber(node, path, "x", &start->x, kCoordinate, "within ±1e7");
  reader.OptionalNumber(node, path, "y", &start->y, kCoordinate, "within ±1e7");
  reader.OptionalNumber(node, path, "v", &start->v, kCoordinate, "within ±1e7");
  reader.OptionalNumber(node, path, "theta", &start->theta, kCoordinate, "within ±1e7");
}

// The keys a robot entry shares between leader and followers: its name, start and overrides.
void ReadRobotCommon(const SceneReader& reader, const YAML::Node& node, const std::string& path,
                     RobotSpec* robot) {
  robot->key_path = path;
  robot->line = node.Mark().line + 1;
  const YAML::Node name = reader.Require(node, path, "name");
  robot->name = reader.String(name, path + ".name");
  if (robot->name.empty() || robot->name.find_first_of(",\"\n\r") != std::string::npos) {
    reader.Fail(name, path + ".name",
                "= \"" + robot->name + "\": a name must be non-empty, without commas or quotes");
  }
  ReadStart(reader, reader.Require(node, path, "start"), path + ".start", &robot->start);
  if (const YAML::Node lag = node["robot"]) ReadLag(reader, lag, path + ".robot", &robot->lag);
  if (const YAML::Node controller = node["controller"]) {
    ReadController(reader, controller, path + ".controller", &robot->controller);
  }
  if (const YAML::Node disturbance = node["disturbance"]) {
    ReadDisturbance(reader, disturbance, path + ".disturbance", &robot->disturbance);
  }
}

void CheckTime(const TimeConfig& time, const std::string& where) {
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
  if (!is_whole(time.duration / time.dt)) {
    fail("duration = " + FormatNumber(time.duration) + " is not a whole number of dt = " +
         FormatNumber(time.dt) + " steps");
  }
  if (time.log_every < time.dt || !is_whole(time.log_every / time.dt)) {
    fail("log_every = " + FormatNumber(time.log_every) + " is not a whole multiple of dt = " +
         FormatNumber(time.dt));
  }
}

// Names unique, `follows` naming an existing robot, and no cycles: every chain must end at
// the leader.
void CheckFormationGraph(const SceneReader& reader, const Scene& scene,
                         const std::vector<YAML::Node>& follows_nodes) {
  std::map<std::string, int> index;
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    const auto [it, inserted] = index.emplace(robot.name, static_cast<int>(i));
    if (!inserted) {
      throw InputError(reader.source() + ":" + std::to_string(robot.line) + ": " +
                       robot.key_path + ".name = \"" + robot.name +
                       "\": duplicate robot name (also " + scene.robots[it->second].key_path +
                       ")");
    }
  }
  for (size_t i = 1; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    if (!index.count(robot.follows)) {
      reader.Fail(follows_nodes[i], robot.key_path + ".follows",
                  "= \"" + robot.follows + "\": no robot has this name");
    }
    if (robot.follows == robot.name) {
      reader.Fail(follows_nodes[i], robot.key_path + ".follows",
                  "= \"" + robot.follows + "\": a robot cannot follow itself");
    }
  }
  // Walk each chain until it reaches a robot known to reach the leader; meeting a robot of
  // the walk in progress again is a cycle. Linear in the number of robots.
  enum Mark { kUnvisited, kOnWalk, kReachesLeader };
  std::vector<Mark> mark(scene.robots.size(), kUnvisited);
  mark[0] = kReachesLeader;
  for (size_t i = 1; i < scene.robots.size(); ++i) {
    std::vector<int> walk;
    int current = static_cast<int>(i);
    while (mark[current] == kUnvisited) {
      mark[current] = kOnWalk;
      walk.push_back(current);
      current = index.at(scene.robots[current].follows);
    }
    if (mark[current] == kOnWalk) {
      std::string chain = scene.robots[current].name;
      int member = current;
      do {
        member = index.at(scene.robots[member].follows);
        chain += " -> " + scene.robots[member].name;
      } while (member != current);
      reader.Fail(follows_nodes[current], scene.robots[current].key_path + ".follows",
                  "cycle in 'follows' (" + chain + "): every chain must end at the leader");
    }
    for (int member : walk) mark[member] = kReachesLeader;
  }
}

void AddWarnings(Scene* scene) {
  const TimeConfig& time = scene->time;
  std::set<std::string> followed;
  for (const RobotSpec& robot : scene->robots) followed.insert(robot.follows);
  for (const RobotSpec& robot : scene->robots) {
    if (followed.count(robot.name) && robot.controller.switch_function == SwitchFunction::kSign) {
      scene->warnings.push_back(robot.key_path + " (" + robot.name +
                                ") uses switch: sign but others follow it; its heading rate "
                                "chatters and its followers will likely diverge (NOTES.md). "
                                "Use switch: tanh on followed robots.");
    }
    const double fastest = std::max({robot.lag.lambda_v, robot.lag.lambda_theta,
                                     robot.controller.lambda});
    if (fastest * time.dt > 0.2) {
      scene->warnings.push_back(robot.key_path + " (" + robot.name + "): dt = " +
                                FormatNumber(time.dt) + " is coarse for its rates (max rate " +
                                FormatNumber(fastest) +
                                " 1/s); the sampled loop may go unstable. Try dt <= " +
                                FormatNumber(0.05 / fastest) + ".");
    }
  }
}

Scene ReadScene(const SceneReader& reader, const YAML::Node& root) {
  if (!root || root.IsNull()) throw InputError(reader.source() + ": the scene file is empty");
  reader.CheckKeys(root, "", {"name", "time", "robot", "controller", "disturbance", "leader",
                              "followers"});
  Scene scene;
  scene.name = reader.String(reader.Require(root, "", "name"), "name");
  if (const YAML::Node time = root["time"]) ReadTime(reader, time, &scene.time);
  CheckTime(scene.time, reader.Where(root["time"] ? root["time"] : root, "time"));

  // Scene-wide defaults, which each robot entry then copies and overrides.
  RobotSpec defaults;
  if (const YAML::Node lag = root["robot"]) ReadLag(reader, lag, "robot", &defaults.lag);
  if (const YAML::Node controller = root["controller"]) {
    ReadController(reader, controller, "controller", &defaults.controller);
  }
  if (const YAML::Node disturbance = root["disturbance"]) {
    ReadDisturbance(reader, disturbance, "disturbance", &defaults.disturbance);
  }

  const YAML::Node leader = reader.Require(root, "", "leader");
  reader.CheckKeys(leader, "leader",
                   {"name", "start", "path", "robot", "controller", "disturbance"});
  RobotSpec leader_spec = defaults;
  ReadRobotCommon(reader, leader, "leader", &leader_spec);
  const YAML::Node path = reader.Require(leader, "leader", "path");
  reader.CheckKeys(path, "leader.path", {"x", "y"});
  reader.Require(path, "leader.path", "x");
  reader.Require(path, "leader.path", "y");
  reader.OptionalExpression(path, "leader.path", "x", &scene.path.x);
  reader.OptionalExpression(path, "leader.path", "y", &scene.path.y);
  scene.robots.push_back(leader_spec);

  const YAML::Node followers = reader.Require(root, "", "followers");
  if (!followers.IsSequence()) reader.Fail(followers, "followers", "expected a list of robots");
  if (followers.size() == 0) {
    reader.Fail(followers, "followers", "is empty: a formation needs at least one follower");
  }
  std::vector<YAML::Node> follows_nodes(1);
  for (size_t i = 0; i < followers.size(); ++i) {
    const YAML::Node entry = followers[i];
    const std::string entry_path = "followers[" + std::to_string(i) + "]";
    reader.CheckKeys(entry, entry_path, {"name", "distance", "angle", "follows", "start", "robot",
                                         "controller", "disturbance"});
    RobotSpec follower = defaults;
    ReadRobotCommon(reader, entry, entry_path, &follower);
    reader.Require(entry, entry_path, "distance");
    reader.Require(entry, entry_path, "angle");
    reader.OptionalNumber(entry, entry_path, "distance", &follower.distance, kPositive, "> 0");
    reader.OptionalNumber(entry, entry_path, "angle", &follower.angle, kCoordinate,
                          "within ±1e7");
    follower.follows = leader_spec.name;
    follows_nodes.push_back(entry["follows"] ? entry["follows"] : entry);
    if (const YAML::Node follows = entry["follows"]) {
      follower.follows = reader.String(follows, entry_path + ".follows");
    }
    scene.robots.push_back(follower);
  }
  CheckFormationGraph(reader, scene, follows_nodes);
  // Dependency order, so that each level of the formation is one contiguous range. Robots
  // are visited so that the robot followed always has its level already.
  std::map<std::string, int> level_of{{scene.robots[0].name, 0}};
  for (size_t settled = 1; settled < scene.robots.size();) {
    for (RobotSpec& robot : scene.robots) {
      if (level_of.count(robot.name) || !level_of.count(robot.follows)) continue;
      robot.level = level_of[robot.follows] + 1;
      level_of[robot.name] = robot.level;
      ++settled;
    }
  }
  std::stable_sort(scene.robots.begin(), scene.robots.end(),
                   [](const RobotSpec& a, const RobotSpec& b) { return a.level < b.level; });
  AddWarnings(&scene);
  return scene;
}

}  // namespace

std::optional<int> FindRobot(const Scene& scene, const std::string& name) {
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    if (scene.robots[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

Scene ParseScene(const std::string& yaml_text, const std::string& source_name) {
  const SceneReader reader(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw InputError(source_name + ":" + std::to_string(error.mark.line + 1) + ":" +
                     std::to_string(error.mark.column + 1) + ": not valid YAML: " + error.msg);
  }
  Scene scene = ReadScene(reader, root);
  scene.source_hash = HashBytes(yaml_text);
  return scene;
}

Scene LoadSceneFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open the scene file");
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(path + ": cannot read the scene file");
  Scene scene = ParseScene(text.str(), path);
  scene.source_path = path;
  return scene;
}

void OverrideTime(const TimeConfig& time, const std::string& origin, Scene* scene) {
  CheckTime(time, origin);
  scene->time = time;
  scene->warnings.clear();
  AddWarnings(scene);
}

std::string ResolvedSceneYaml(const Scene& scene) {
  YAML::Emitter out;
  const auto number = [](double value) { return FormatNumber(value); };
  out << YAML::Comment("Resolved scene: every default written out. Source: " +
                       (scene.source_path.empty() ? std::string("(text)") : scene.source_path) +
                       " (" + scene.source_hash + ")");
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << scene.name;
  out << YAML::Key << "time" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "duration" << YAML::Value << number(scene.time.duration);
  out << YAML::Key << "dt" << YAML::Value << number(scene.time.dt);
  out << YAML::Key << "log_every" << YAML::Value << number(scene.time.log_every);
  out << YAML::EndMap;

  const auto robot = [&](const RobotSpec& spec, bool is_leader) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << spec.name;
    if (!is_leader) {
      out << YAML::Key << "follows" << YAML::Value << YAML::DoubleQuoted << spec.follows;
      out << YAML::Key << "distance" << YAML::Value << number(spec.distance);
      out << YAML::Key << "angle" << YAML::Value << number(spec.angle);
    }
    out << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "x" << YAML::Value << number(spec.start.x);
    out << YAML::Key << "y" << YAML::Value << number(spec.start.y);
    out << YAML::Key << "v" << YAML::Value << number(spec.start.v);
    out << YAML::Key << "theta" << YAML::Value << number(spec.start.theta);
    out << YAML::EndMap;
    if (is_leader) {
      out << YAML::Key << "path" << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "x" << YAML::Value << YAML::DoubleQuoted << scene.path.x;
      out << YAML::Key << "y" << YAML::Value << YAML::DoubleQuoted << scene.path.y;
      out << YAML::EndMap;
    }
    out << YAML::Key << "robot" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "lambda_v" << YAML::Value << number(spec.lag.lambda_v);
    out << YAML::Key << "lambda_theta" << YAML::Value << number(spec.lag.lambda_theta);
    out << YAML::EndMap;
    const ControllerParams& c = spec.controller;
    out << YAML::Key << "controller" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "lambda" << YAML::Value << number(c.lambda);
    out << YAML::Key << "k" << YAML::Value << number(c.k);
    out << YAML::Key << "switch" << YAML::Value
        << (c.switch_function == SwitchFunction::kTanh ? "tanh" : "sign");
    out << YAML::Key << "switch_slope" << YAML::Value << number(c.switch_slope);
    out << YAML::Key << "v_min" << YAML::Value << number(c.v_min);
    if (std::isfinite(c.v_max)) out << YAML::Key << "v_max" << YAML::Value << number(c.v_max);
    if (std::isfinite(c.omega_max)) {
      out << YAML::Key << "omega_max" << YAML::Value << number(c.omega_max);
    }
    out << YAML::EndMap;
    out << YAML::Key << "disturbance" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "v" << YAML::Value << YAML::DoubleQuoted << spec.disturbance.v;
    out << YAML::Key << "theta" << YAML::Value << YAML::DoubleQuoted << spec.disturbance.theta;
    out << YAML::EndMap;
    out << YAML::EndMap;
  };
  out << YAML::Key << "leader" << YAML::Value;
  robot(scene.robots.front(), true);
  out << YAML::Key << "followers" << YAML::Value << YAML::BeginSeq;
  for (size_t i = 1; i < scene.robots.size(); ++i) robot(scene.robots[i], false);
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace formation
