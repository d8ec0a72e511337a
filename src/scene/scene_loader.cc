#include "scene/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/hash.h"
#include "common/input_file.h"
#include "common/number_format.h"
#include "formation/built_in_backend_keys.h"
#include "formation_version.h"
#include "input/expression.h"
#include "input/yaml_merge.h"
#include "input/yaml_reader.h"
#include "scene/law_schema.h"
#include "scene/scene_checks.h"
#include "scene/yaml_overrides.h"

namespace formation {
namespace {

// More followers than this is a mistake in a generated scene, not an experiment.
constexpr char kTooManyFollowers[] =
    "robots; at most 100000 are supported (the ideal backend steps ~1e7 robot-steps/s, so 1e5 "
    "robots already take 10 ms per control step)";
// A robot's name is a CSV field and a label in figures and the terminal.
constexpr size_t kMaxNameLength = 256;
// kMaxFollowers one-line followers fit in ~20 MB; a scene beyond this is the wrong file (and
// this cap bounds the parse, ~1 s; the robots are counted after it).
constexpr std::uintmax_t kMaxSceneBytes = 64u << 20;

// Gains, rates, slopes and speeds beyond this are unit errors too (1e6/s is a microsecond
// time constant; a run with them would need dt below 1e-7 s).
constexpr double kMaxRate = 1e6;

const auto kPositive = [](double v) { return v > 0.0; };
const auto kCoordinate = [](double v) { return std::abs(v) <= kMaxAbsoluteCoordinate; };
const auto kRate = [](double v) { return v > 0.0 && v <= kMaxRate; };
const auto kDistance = [](double v) { return v > 0.0 && v <= kMaxAbsoluteCoordinate; };

void ReadTime(const YamlReader& reader, const yaml::Node& node, TimeConfig* time) {
  reader.CheckKeys(node, "time", {"duration", "dt", "log_every"});
  reader.OptionalNumber(node, "time", "duration", &time->duration, kPositive, "> 0");
  reader.OptionalNumber(node, "time", "dt", &time->dt, kPositive, "> 0");
  reader.OptionalNumber(node, "time", "log_every", &time->log_every, kPositive, "> 0");
}

// The bounds of backend key `key` as messages state them.
std::string BackendKeyBounds(const BackendKey& key) {
  if (!key.choices.empty()) return ChoiceList(key.choices);
  return std::string(key.whole ? "a whole number in [" : "in [") + FormatNumber(key.min) + ", " +
         FormatNumber(key.max) + "]" + (key.unit.empty() ? "" : " " + key.unit);
}

void ReadPhysics(const YamlReader& reader, const yaml::Node& node, PhysicsConfig* physics) {
  std::vector<std::string> allowed = {"rate", "ground_friction", "disturbance"};
  for (const BackendKeys& backend : BuiltInBackendKeys()) {
    for (const BackendKey& key : backend.keys) allowed.push_back(key.name);
  }
  reader.CheckKeys(node, "physics", allowed);
  reader.OptionalNumber(
      node, "physics", "rate", &physics->rate, [](double v) { return v >= 0.0 && v <= 1e6; },
      "in [0, 1e6] Hz (0 = automatic)");
  reader.OptionalNumber(node, "physics", "ground_friction", &physics->ground_friction, kPositive,
                        "> 0");
  reader.OptionalChoice(node, "physics", "disturbance",
                        {{"model", PhysicsDisturbance::kModel},
                         {"force", PhysicsDisturbance::kForce},
                         {"both", PhysicsDisturbance::kBoth}},
                        &physics->disturbance);
  for (const BackendKeys& backend : BuiltInBackendKeys()) {
    std::vector<double>& values = physics->backend_params[backend.backend];
    if (values.size() != backend.keys.size()) {
      values.clear();
      for (const BackendKey& key : backend.keys) values.push_back(key.default_value);
    }
    for (size_t i = 0; i < backend.keys.size(); ++i) {
      const BackendKey& key = backend.keys[i];
      if (!key.choices.empty()) {
        std::vector<std::pair<std::string, double>> words;
        for (size_t w = 0; w < key.choices.size(); ++w) {
          words.emplace_back(key.choices[w], static_cast<double>(w));
        }
        reader.OptionalChoice(node, "physics", key.name, words, &values[i]);
        continue;
      }
      reader.OptionalNumber(
          node, "physics", key.name, &values[i],
          [&key](double v) {
            return v >= key.min && v <= key.max && (!key.whole || v == std::floor(v));
          },
          BackendKeyBounds(key));
    }
  }
}

void ReadRender(const YamlReader& reader, const yaml::Node& node, RenderCameraConfig* camera) {
  reader.CheckKeys(node, "render", {"camera"});
  const yaml::Node fixed = reader.Require(node, "render", "camera");
  reader.CheckKeys(fixed, "render.camera", {"eye", "target", "fov"});
  for (const char* key : {"eye", "target"}) {
    const yaml::Node point = reader.Require(fixed, "render.camera", key);
    const std::string path = std::string("render.camera.") + key;
    if (!point.IsSequence() || point.size() != 3) {
      reader.Fail(point, path, "expected a list of three numbers [x, y, z]");
    }
    std::array<double, 3>& target = std::string(key) == "eye" ? camera->eye : camera->target;
    for (size_t i = 0; i < 3; ++i) {
      target[i] = reader.Number(point[i], path + "[" + std::to_string(i) + "]");
    }
  }
  reader.OptionalNumber(
      fixed, "render.camera", "fov", &camera->fov, [](double v) { return v > 1.0 && v < 170.0; },
      "in (1, 170) degrees");
  if (camera->eye == camera->target) {
    reader.Fail(fixed, "render.camera", "eye and target are the same point");
  }
  camera->given = true;
}

// world: {obstacles: [{box: {center: [x, y], size: [sx, sy, sz], yaw: 0}},
//                     {cylinder: {center: [x, y], radius: r, height: h}}]}
void ReadWorld(const YamlReader& reader, const yaml::Node& node, std::vector<Obstacle>* obstacles) {
  reader.CheckKeys(node, "world", {"obstacles"});
  const yaml::Node list = node["obstacles"];
  if (!list) return;
  if (!list.IsSequence()) reader.Fail(list, "world.obstacles", "expected a list of obstacles");
  const auto numbers = [&](const yaml::Node& map, const std::string& path, const char* key,
                           size_t count, const char* form, double* out) {
    const yaml::Node values = reader.Require(map, path, key);
    const std::string value_path = path + "." + key;
    if (!values.IsSequence() || values.size() != count) {
      reader.Fail(values, value_path, std::string("expected a list of ") + form);
    }
    for (size_t i = 0; i < count; ++i) {
      out[i] = reader.Number(values[i], value_path + "[" + std::to_string(i) + "]");
    }
  };
  // Element `index` of the list `key` of `map` must satisfy `ok`.
  const auto check = [&](const yaml::Node& map, const std::string& path, const char* key,
                         size_t index, bool ok, const char* constraint) {
    if (ok) return;
    const yaml::Node value = map[key][index];
    const std::string value_path = path + "." + key + "[" + std::to_string(index) + "]";
    reader.Fail(value, value_path, "= " + value.Scalar() + ". Violated constraint: " + constraint);
  };
  for (size_t i = 0; i < list.size(); ++i) {
    const yaml::Node entry = list[i];
    const std::string path = "world.obstacles[" + std::to_string(i) + "]";
    if (!entry.IsMap() || entry.size() != 1) {
      reader.Fail(entry, path, "expected one of {box: {...}} or {cylinder: {...}}");
    }
    Obstacle obstacle;
    obstacle.key_path = path;
    obstacle.origin = reader.Where(entry, path);
    double center[2];
    if (const yaml::Node box = entry["box"]) {
      const std::string box_path = path + ".box";
      reader.CheckKeys(box, box_path, {"center", "size", "yaw"});
      obstacle.shape = Obstacle::Shape::kBox;
      numbers(box, box_path, "center", 2, "two numbers [x, y]", center);
      double size[3];
      numbers(box, box_path, "size", 3, "three numbers [sx, sy, sz]", size);
      for (size_t axis = 0; axis < 3; ++axis) {
        check(box, box_path, "size", axis, kDistance(size[axis]), "in (0, 1e7] m");
      }
      for (size_t axis = 0; axis < 2; ++axis) {
        check(box, box_path, "center", axis, kCoordinate(center[axis]), "within ±1e7 m");
      }
      obstacle.size_x = size[0], obstacle.size_y = size[1], obstacle.height = size[2];
      reader.OptionalNumber(box, box_path, "yaw", &obstacle.yaw, kCoordinate, "within ±1e7");
    } else if (const yaml::Node cylinder = entry["cylinder"]) {
      const std::string cylinder_path = path + ".cylinder";
      reader.CheckKeys(cylinder, cylinder_path, {"center", "radius", "height"});
      obstacle.shape = Obstacle::Shape::kCylinder;
      numbers(cylinder, cylinder_path, "center", 2, "two numbers [x, y]", center);
      for (size_t axis = 0; axis < 2; ++axis) {
        check(cylinder, cylinder_path, "center", axis, kCoordinate(center[axis]), "within ±1e7 m");
      }
      reader.Require(cylinder, cylinder_path, "radius");
      reader.Require(cylinder, cylinder_path, "height");
      reader.OptionalNumber(cylinder, cylinder_path, "radius", &obstacle.radius, kDistance,
                            "in (0, 1e7] m");
      reader.OptionalNumber(cylinder, cylinder_path, "height", &obstacle.height, kDistance,
                            "in (0, 1e7] m");
    } else {
      reader.Fail(entry, path,
                  "= " + Quoted(entry.begin()->first.Scalar()) + ": expected box or cylinder");
    }
    obstacle.x = center[0], obstacle.y = center[1];
    obstacles->push_back(obstacle);
  }
}

void ReadLag(const YamlReader& reader, const yaml::Node& node, const std::string& path,
             LagParams* lag) {
  reader.CheckKeys(node, path, {"lambda_v", "lambda_theta"});
  reader.OptionalNumber(node, path, "lambda_v", &lag->lambda_v, kRate, "in (0, 1e6] 1/s");
  reader.OptionalNumber(node, path, "lambda_theta", &lag->lambda_theta, kRate, "in (0, 1e6] 1/s");
}

// The values of law `schema`'s own keys in *values (its defaults first), read from `node`.
void ReadLawKeys(const YamlReader& reader, const yaml::Node& node, const std::string& path,
                 const LawSchema& schema, std::vector<double>* values) {
  if (values->size() != schema.keys.size()) {
    values->clear();
    for (const LawKey& key : schema.keys) values->push_back(key.default_value);
  }
  for (size_t i = 0; i < schema.keys.size(); ++i) {
    const LawKey& key = schema.keys[i];
    if (!key.choices.empty()) {
      std::vector<std::pair<std::string, double>> words;
      for (size_t w = 0; w < key.choices.size(); ++w) {
        words.emplace_back(key.choices[w], static_cast<double>(w));
      }
      reader.OptionalChoice(node, path, key.name, words, &(*values)[i]);
      continue;
    }
    reader.OptionalNumber(
        node, path, key.name, &(*values)[i], [&key](double v) { return WithinBounds(key, v); },
        LawKeyBounds(key));
  }
}

// A law's own key names.
std::vector<std::string> OwnKeys(const LawSchema& schema) {
  std::vector<std::string> keys;
  for (const LawKey& key : schema.keys) keys.push_back(key.name);
  return keys;
}

// The laws a scene is read with: its request's catalog, and whether a law it lacks is kept by
// name (a run directory's scene.yaml, whose Python or plug-in law this process may not have).
struct LawsRead {
  const LawCatalog& catalog;
  bool tolerate_unknown = false;
};

// Reads a controller block over *controller (the scene-wide one, for a robot's own block).
// Flat keys are the chosen law's (`law`, else the inherited one) and every law's shared ones;
// a mapping under a law's name (`kanayama: {k_x: 3}`) gives that law's keys whichever law is
// chosen, for the robots that run it. Every law's values are inherited, so a robot that
// switches law gets the scene-wide values of the law it switches to.
void ReadController(const YamlReader& reader, const yaml::Node& node, const std::string& path,
                    const LawsRead& laws, LawSettings* controller) {
  reader.RequireMap(node, path);
  if (const yaml::Node law = node["law"]) {
    const std::string name = reader.String(law, path + ".law");
    if (!laws.catalog.Find(name) && laws.tolerate_unknown) {
      controller->law = name;  // its keys are the law's business; the shared ones are read
    } else if (!laws.catalog.Find(name)) {
      reader.Fail(law, path + ".law",
                  "= " + Quoted(name) + ": unknown law; available: " + laws.catalog.Names() +
                      " (a Python law is given with laws={...}, a C++ plug-in with --plugin)");
    }
    controller->law = name;
  }
  const std::shared_ptr<const LawSchema> schema = laws.catalog.Find(controller->law);
  if (!schema && laws.tolerate_unknown) {
    reader.OptionalNumber(node, path, "v_min", &controller->v_min, kRate, "in (0, 1e6] m/s");
    reader.OptionalNumber(node, path, "v_max", &controller->v_max, kRate, "in (0, 1e6] m/s");
    reader.OptionalNumber(node, path, "omega_max", &controller->omega_max, kRate,
                          "in (0, 1e6] rad/s");
    return;
  }
  if (!schema) reader.Fail(node, path, "law " + Quoted(controller->law) + " is not registered");
  const std::vector<std::shared_ptr<const LawSchema>>& schemas = laws.catalog.laws();
  const std::vector<std::string> own = OwnKeys(*schema);
  std::vector<std::string> allowed = {"law"};
  allowed.insert(allowed.end(), own.begin(), own.end());
  allowed.insert(allowed.end(), SharedLawKeys().begin(), SharedLawKeys().end());
  for (const auto& each : schemas) allowed.push_back(each->name);
  // A flat key of another law is a mistake about which law the robot runs, not a typo.
  for (const yaml::Entry& entry : node.entries()) {
    if (!entry.first.IsScalar()) continue;
    const std::string& key = entry.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string other;
    for (const auto& each : schemas) {
      const std::vector<std::string> keys = OwnKeys(*each);
      if (other.empty() && std::find(keys.begin(), keys.end(), key) != keys.end()) {
        other = each->name;
      }
    }
    if (other.empty()) continue;
    std::string keys;
    for (const std::string& name : own) keys += (keys.empty() ? "" : ", ") + name;
    reader.Fail(entry.first, YamlReader::Join(path, key),
                "is a key of law " + other + ", not of law " + controller->law +
                    " (which this robot uses; its own keys: " +
                    (keys.empty() ? std::string("none") : keys) +
                    "; every law's: v_min, v_max, omega_max, direction). For the robots that "
                    "run " +
                    other + ", write it as " + YamlReader::Join(path, other) + "." + key);
  }
  reader.CheckKeys(node, path, allowed);
  // Other laws' blocks first, so that a flat key of the chosen law has the last word.
  for (const auto& each : schemas) {
    const yaml::Node block = node[each->name];
    if (!block) continue;
    const std::string block_path = YamlReader::Join(path, each->name);
    reader.CheckKeys(block, block_path, OwnKeys(*each));
    ReadLawKeys(reader, block, block_path, *each, &controller->law_params[each->name]);
  }
  ReadLawKeys(reader, node, path, *schema, &controller->law_params[schema->name]);
  reader.OptionalNumber(node, path, "v_min", &controller->v_min, kRate, "in (0, 1e6] m/s");
  reader.OptionalNumber(node, path, "v_max", &controller->v_max, kRate, "in (0, 1e6] m/s");
  reader.OptionalNumber(node, path, "omega_max", &controller->omega_max, kRate,
                        "in (0, 1e6] rad/s");
  reader.OptionalChoice(node, path, "direction",
                        {{"both", Direction::kBoth}, {"forward", Direction::kForward}},
                        &controller->direction);
}

void ReadDisturbance(const YamlReader& reader, const yaml::Node& node, const std::string& path,
                     DisturbanceSpec* disturbance) {
  reader.CheckKeys(node, path, {"v", "theta"});
  reader.OptionalExpression(node, path, "v", &disturbance->v);
  reader.OptionalExpression(node, path, "theta", &disturbance->theta);
}

void ReadLink(const YamlReader& reader, const yaml::Node& node, const std::string& path,
              LinkParams* link) {
  reader.CheckKeys(node, path, {"period", "delay", "loss", "seed"});
  reader.OptionalNumber(node, path, "period", &link->period, kPositive,
                        "> 0 (a whole number of control periods dt)");
  reader.OptionalNumber(
      node, path, "delay", &link->delay,
      [](double v) { return v >= 0.0 && v <= kMaxAbsoluteCoordinate; }, "in [0, 1e7] s");
  reader.OptionalNumber(
      node, path, "loss", &link->loss, [](double v) { return v >= 0.0 && v <= 1.0; }, "in [0, 1]");
  reader.OptionalNumber(
      node, path, "seed", &link->seed,
      [](double v) { return v >= 0.0 && v < 9.007199254740992e15 && v == std::floor(v); },
      "a whole number in [0, 2^53)");
}

void ReadSensing(const YamlReader& reader, const yaml::Node& node, const std::string& path,
                 SensingParams* sensing) {
  reader.CheckKeys(node, path, {"position", "heading", "speed", "heading_rate", "seed"});
  const auto deviation = [](double v) { return v >= 0.0 && v <= kMaxAbsoluteCoordinate; };
  reader.OptionalNumber(node, path, "position", &sensing->position, deviation, "in [0, 1e7] m");
  reader.OptionalNumber(node, path, "heading", &sensing->heading, deviation, "in [0, 1e7] rad");
  reader.OptionalNumber(node, path, "speed", &sensing->speed, deviation, "in [0, 1e7] m/s");
  reader.OptionalNumber(node, path, "heading_rate", &sensing->heading_rate, deviation,
                        "in [0, 1e7] rad/s");
  reader.OptionalNumber(
      node, path, "seed", &sensing->seed,
      [](double v) { return v >= 0.0 && v < 9.007199254740992e15 && v == std::floor(v); },
      "a whole number in [0, 2^53)");
}

void ReadStart(const YamlReader& reader, const yaml::Node& node, const std::string& path,
               StartState* start) {
  reader.CheckKeys(node, path, {"x", "y", "v", "theta"});
  reader.Require(node, path, "x");
  reader.Require(node, path, "y");
  reader.OptionalNumber(node, path, "x", &start->x, kCoordinate, "within ±1e7");
  reader.OptionalNumber(node, path, "y", &start->y, kCoordinate, "within ±1e7");
  reader.OptionalNumber(node, path, "v", &start->v, kCoordinate, "within ±1e7");
  reader.OptionalNumber(node, path, "theta", &start->theta, kCoordinate, "within ±1e7");
}

// A robot model file, relative to the scene file; kept absolute so that a resolved scene
// written elsewhere still finds it. `model: {file: ..., tracker: ..., wheels: ..., casters: ...}`
// also gives a URDF robot's sidecar keys.
void ReadModelPath(const YamlReader& reader, const yaml::Node& node, const std::string& path,
                   RobotSpec* robot) {
  const yaml::Node model = node["model"];
  if (!model) return;
  const std::string model_path = YamlReader::Join(path, "model");
  yaml::Node file_node = model;
  std::string file_path = model_path;
  ModelSettings settings;
  if (model.IsMap()) {
    reader.CheckKeys(model, model_path, {"file", "tracker", "wheels", "casters"});
    file_node = reader.Require(model, model_path, "file");
    file_path = YamlReader::Join(model_path, "file");
    const auto non_negative = [](double v) { return v >= 0.0; };
    const auto positive = [](double v) { return v > 0.0; };
    const auto read = [&](const char* section, const std::vector<std::string>& keys,
                          const char* key, std::optional<double>* value,
                          const std::function<bool(double)>& check, const char* constraint) {
      const yaml::Node map = model[section];
      if (!map) return;
      const std::string section_path = YamlReader::Join(model_path, section);
      reader.CheckKeys(map, section_path, keys);
      if (!map[key]) return;
      double number = 0.0;
      reader.OptionalNumber(map, section_path, key, &number, check, constraint);
      *value = number;
    };
    const std::vector<std::string> tracker = {"heading_gain", "speed_gain"};
    const std::vector<std::string> wheels = {"friction", "max_torque", "max_speed"};
    read("tracker", tracker, "heading_gain", &settings.heading_gain, non_negative, ">= 0");
    read("tracker", tracker, "speed_gain", &settings.speed_gain, non_negative, ">= 0");
    read("wheels", wheels, "friction", &settings.friction, positive, "> 0");
    read("wheels", wheels, "max_torque", &settings.max_torque, positive, "> 0");
    read("wheels", wheels, "max_speed", &settings.max_speed, positive, "> 0");
    read("casters", {"clearance"}, "clearance", &settings.caster_clearance, non_negative, ">= 0");
  }
  const std::string text = reader.String(file_node, file_path);
  std::filesystem::path file(text);
  if (file.is_relative()) {
    file = std::filesystem::path(reader.source()).parent_path() / file;
  }
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(file, error);
  robot->model = (error ? file : absolute).lexically_normal().string();
  robot->model_origin = reader.Where(model, model_path);
  robot->model_settings = settings;
}

// What is wrong with a robot's name, or "". Names go into CSV logs, file names of the
// report and the terminal: one short line of printable text, without a CSV's separators.
std::string NameProblem(const std::string& name) {
  if (name.empty()) return "a name must not be empty";
  if (name.size() > kMaxNameLength) {
    return "is " + std::to_string(name.size()) + " characters long; a name has at most " +
           std::to_string(kMaxNameLength);
  }
  for (size_t i = 0; i < name.size(); ++i) {
    const auto byte = static_cast<unsigned char>(name[i]);
    if (byte < 0x20 || byte == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof(code), "U+%04X", byte);
      const std::string which = byte == '\n'   ? " (a line break)"
                                : byte == '\r' ? " (a carriage return)"
                                : byte == '\t' ? " (a tab)"
                                : byte == 0x1b ? " (escape)"
                                : byte == 0    ? " (NUL)"
                                               : "";
      return "contains the control character " + std::string(code) + which + " at character " +
             std::to_string(i + 1) + "; a name is one line of printable characters";
    }
  }
  if (name.find_first_of(",\"") != std::string::npos) {
    return "a name must not contain commas or quotes (it is a field of the CSV logs)";
  }
  return "";
}

// The keys a robot entry shares between leader and followers: its name, start and overrides.
void ReadRobotCommon(const YamlReader& reader, const yaml::Node& node, const std::string& path,
                     const LawsRead& laws, RobotSpec* robot) {
  robot->key_path = path;
  robot->line = node.mark().line + 1;
  const yaml::Node name = reader.Require(node, path, "name");
  robot->name = reader.String(name, path + ".name");
  if (const std::string problem = NameProblem(robot->name); !problem.empty()) {
    reader.Fail(name, path + ".name", "= " + Quoted(robot->name) + ": " + problem);
  }
  ReadStart(reader, reader.Require(node, path, "start"), path + ".start", &robot->start);
  if (const yaml::Node lag = node["robot"]) ReadLag(reader, lag, path + ".robot", &robot->lag);
  if (const yaml::Node controller = node["controller"]) {
    ReadController(reader, controller, path + ".controller", laws, &robot->controller);
  }
  // The chosen law's keys, its defaults where no controller block gave them.
  if (const std::shared_ptr<const LawSchema> law = laws.catalog.Find(robot->controller.law)) {
    std::vector<double>& values = robot->controller.law_params[law->name];
    if (values.size() != law->keys.size()) {
      values.clear();
      for (const LawKey& key : law->keys) values.push_back(key.default_value);
    }
  }
  if (const yaml::Node disturbance = node["disturbance"]) {
    ReadDisturbance(reader, disturbance, path + ".disturbance", &robot->disturbance);
  }
  if (const yaml::Node sensing = node["sensing"]) {
    ReadSensing(reader, sensing, path + ".sensing", &robot->sensing);
  }
  ReadModelPath(reader, node, path, robot);
}

// Names unique, `follows` naming an existing robot, and no cycles: every chain must end at
// the leader.
void CheckFormationGraph(const YamlReader& reader, const Scene& scene,
                         const std::vector<yaml::Node>& follows_nodes) {
  std::map<std::string, int> index;
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    const auto [it, inserted] = index.emplace(robot.name, static_cast<int>(i));
    if (!inserted) {
      throw InputError(reader.source() + ":" + std::to_string(robot.line) + ": " + robot.key_path +
                       ".name = " + Quoted(robot.name) + ": duplicate robot name (also " +
                       scene.robots[it->second].key_path + ")");
    }
  }
  for (size_t i = 1; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    if (!index.count(robot.follows)) {
      reader.Fail(follows_nodes[i], robot.key_path + ".follows",
                  "= " + Quoted(robot.follows) + ": no robot has this name");
    }
    if (robot.follows == robot.name) {
      reader.Fail(follows_nodes[i], robot.key_path + ".follows",
                  "= " + Quoted(robot.follows) + ": a robot cannot follow itself");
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

// The time section's origin, and the command line's --duration/--dt/--log-every over it.
void OverrideTime(const YamlReader& reader, const yaml::Node& root,
                  const TimeOverride& time_override, Scene* scene) {
  scene->time_origin = reader.Where(root["time"] ? root["time"] : root, "time");
  if (!time_override.empty()) {
    if (time_override.duration) scene->time.duration = *time_override.duration;
    if (time_override.dt) scene->time.dt = *time_override.dt;
    if (time_override.log_every) scene->time.log_every = *time_override.log_every;
    if (time_override.dt && !time_override.log_every && scene->time.log_every < scene->time.dt) {
      scene->time.log_every = scene->time.dt;
    }
    scene->time_origin = time_override.origin;
  }
}

// The scene-wide defaults, which each robot entry then copies and overrides.
RobotSpec ReadRobotDefaults(const YamlReader& reader, const yaml::Node& root,
                            const LawsRead& laws) {
  RobotSpec defaults;
  defaults.model = kFormationDefaultModel;
  ReadModelPath(reader, root, "", &defaults);
  if (const yaml::Node lag = root["robot"]) ReadLag(reader, lag, "robot", &defaults.lag);
  if (const yaml::Node controller = root["controller"]) {
    ReadController(reader, controller, "controller", laws, &defaults.controller);
  }
  if (const yaml::Node disturbance = root["disturbance"]) {
    ReadDisturbance(reader, disturbance, "disturbance", &defaults.disturbance);
  }
  if (const yaml::Node sensing = root["sensing"]) {
    ReadSensing(reader, sensing, "sensing", &defaults.sensing);
  }
  if (const yaml::Node link = root["communication"]) {
    ReadLink(reader, link, "communication", &defaults.link);
    defaults.link_origin = reader.Where(link, "communication");
  }
  return defaults;
}

// The leader and its path; a follower-only law on it is refused.
void ReadLeader(const YamlReader& reader, const yaml::Node& root, const RobotSpec& defaults,
                const LawsRead& laws, Scene* scene) {
  const yaml::Node leader = reader.Require(root, "", "leader");
  reader.CheckKeys(
      leader, "leader",
      {"name", "start", "path", "model", "robot", "controller", "disturbance", "sensing"});
  RobotSpec leader_spec = defaults;
  ReadRobotCommon(reader, leader, "leader", laws, &leader_spec);
  if (const std::shared_ptr<const LawSchema> law = laws.catalog.Find(leader_spec.controller.law);
      law && law->follower_only) {
    const yaml::Node own = leader["controller"];
    const bool scene_wide = !(own && own["law"]);
    reader.Fail(scene_wide ? (root["controller"] ? root["controller"]["law"] : leader) : own["law"],
                scene_wide ? "controller.law" : "leader.controller.law",
                "= " + law->name + " would run on the leader " + Quoted(leader_spec.name) +
                    ", but " + law->name +
                    " is a follower law: it keeps a slot behind the robot followed, and the "
                    "leader follows its path. Give the leader its own law (leader: "
                    "{controller: {law: sliding_mode}} or kanayama)");
  }
  const yaml::Node path = reader.Require(leader, "leader", "path");
  reader.CheckKeys(path, "leader.path", {"x", "y"});
  reader.Require(path, "leader.path", "x");
  reader.Require(path, "leader.path", "y");
  reader.OptionalExpression(path, "leader.path", "x", &scene->path.x);
  reader.OptionalExpression(path, "leader.path", "y", &scene->path.y);
  scene->robots.push_back(leader_spec);
}

// The followers, in file order after the leader. Returns each robot's `follows` node (or its
// entry), for the messages of the formation graph's checks.
std::vector<yaml::Node> ReadFollowers(const YamlReader& reader, const yaml::Node& root,
                                      const RobotSpec& defaults, const LawsRead& laws,
                                      Scene* scene) {
  std::vector<yaml::Node> follows_nodes(1);
  const yaml::Node followers = reader.Require(root, "", "followers");
  if (!followers.IsSequence()) reader.Fail(followers, "followers", "expected a list of robots");
  if (followers.size() == 0) {
    reader.Fail(followers, "followers", "is empty: a formation needs at least one follower");
  }
  if (followers.size() > kMaxFollowers) {  // grown past the limit by overrides
    reader.Fail(followers, "followers",
                "lists " + std::to_string(followers.size()) + " " + kTooManyFollowers);
  }
  scene->robots.reserve(followers.size() + 1);
  follows_nodes.reserve(followers.size() + 1);
  for (size_t i = 0; i < followers.size(); ++i) {
    const yaml::Node entry = followers[i];
    const std::string entry_path = "followers[" + std::to_string(i) + "]";
    reader.CheckKeys(entry, entry_path,
                     {"name", "distance", "angle", "follows", "start", "model", "robot",
                      "controller", "disturbance", "sensing", "communication"});
    RobotSpec follower = defaults;
    ReadRobotCommon(reader, entry, entry_path, laws, &follower);
    if (const yaml::Node link = entry["communication"]) {
      ReadLink(reader, link, entry_path + ".communication", &follower.link);
      follower.link_origin = reader.Where(link, entry_path + ".communication");
    }
    reader.Require(entry, entry_path, "distance");
    reader.Require(entry, entry_path, "angle");
    reader.OptionalNumberOrExpression(entry, entry_path, "distance", &follower.distance,
                                      &follower.distance_expression, kDistance, "in (0, 1e7] m");
    reader.OptionalNumberOrExpression(entry, entry_path, "angle", &follower.angle,
                                      &follower.angle_expression, kCoordinate, "within ±1e7");
    follower.follows = scene->robots.front().name;
    follows_nodes.push_back(entry["follows"] ? entry["follows"] : entry);
    if (const yaml::Node follows = entry["follows"]) {
      follower.follows = reader.String(follows, entry_path + ".follows");
    }
    scene->robots.push_back(std::move(follower));
  }
  return follows_nodes;
}

// Dependency order, so that each level of the formation is one contiguous range; each
// robot's level and the index of the robot it follows.
void OrderByLevel(Scene* scene) {
  // Robots are visited so that the robot followed always has its level already.
  std::map<std::string, int> level_of{{scene->robots[0].name, 0}};
  for (size_t settled = 1; settled < scene->robots.size();) {
    for (RobotSpec& robot : scene->robots) {
      if (level_of.count(robot.name) || !level_of.count(robot.follows)) continue;
      robot.level = level_of[robot.follows] + 1;
      level_of[robot.name] = robot.level;
      ++settled;
    }
  }
  std::stable_sort(scene->robots.begin(), scene->robots.end(),
                   [](const RobotSpec& a, const RobotSpec& b) { return a.level < b.level; });
  std::map<std::string, int> index_of;
  for (size_t i = 0; i < scene->robots.size(); ++i) {
    index_of[scene->robots[i].name] = static_cast<int>(i);
  }
  for (RobotSpec& robot : scene->robots) {
    if (!robot.follows.empty()) robot.follows_index = index_of.at(robot.follows);
  }
}

Scene ReadScene(const YamlReader& reader, const yaml::Node& root, const TimeOverride& time_override,
                const LawsRead& laws, const std::shared_ptr<const LawCatalog>& catalog) {
  if (!root || root.IsNull()) throw InputError(reader.source() + ": the scene file is empty");
  reader.CheckKeys(root, "", SceneTopLevelKeys());
  Scene scene;
  scene.laws = catalog;  // before anything is read: its checks and warnings ask its laws
  scene.name = reader.String(reader.Require(root, "", "name"), "name");
  if (const yaml::Node time = root["time"]) ReadTime(reader, time, &scene.time);
  if (const yaml::Node physics = root["physics"]) ReadPhysics(reader, physics, &scene.physics);
  if (const yaml::Node render = root["render"]) ReadRender(reader, render, &scene.render_camera);
  if (const yaml::Node world = root["world"]) ReadWorld(reader, world, &scene.obstacles);
  OverrideTime(reader, root, time_override, &scene);
  CheckTime(scene.time, scene.physics, scene.time_origin);

  const RobotSpec defaults = ReadRobotDefaults(reader, root, laws);
  ReadLeader(reader, root, defaults, laws, &scene);
  const std::vector<yaml::Node> follows_nodes = ReadFollowers(reader, root, defaults, laws, &scene);
  CheckFormationGraph(reader, scene, follows_nodes);
  OrderByLevel(&scene);
  scene.expression_origins = reader.expression_origins();
  CheckExpressionsOverTheRun(reader.source(), scene);
  CheckLinks(scene);
  AddWarnings(&scene);
  return scene;
}

}  // namespace

std::string ModelOrigin(const Scene& scene, const RobotSpec& robot) {
  return robot.model_origin.empty() ? scene.source_path + ": " + robot.key_path + ".model"
                                    : robot.model_origin;
}

const std::vector<std::string>& SceneTopLevelKeys() {
  static const std::vector<std::string> keys = {
      "name",        "time",    "physics",       "render", "model",  "robot",    "controller",
      "disturbance", "sensing", "communication", "world",  "leader", "followers"};
  return keys;
}

namespace {

// Top-level keys starting with this hold what merge keys refer to (below).
const std::string kBasesPrefix = "x-";

// The document with its merge keys resolved; `origins` gets where merged values are written.
yaml::Node LoadDocument(const std::string& yaml_text, const std::string& source_name,
                        std::map<std::string, std::string>* origins) {
  yaml::Limits limits;
  limits.list_key = "followers";
  limits.max_entries = static_cast<long>(kMaxFollowers);
  limits.entries_text = kTooManyFollowers;
  // The fullest follower entry (every section, expressions) is about 60 values.
  limits.max_nodes = static_cast<long>(kMaxFollowers) * 80;
  yaml::Node root = LoadYaml(yaml_text, source_name, &limits);
  // Merging walks every node; a document without "<<" has nothing to merge.
  if (yaml_text.find("<<") != std::string::npos) {
    ResolveMergeKeys(root, source_name, origins, kBasesPrefix);
  }
  // Top-level keys starting with "x-" hold what merge keys refer to (x-follower: &follower
  // {...}), as in Docker Compose files; they are not scene keys.
  if (root.IsMap()) {
    std::vector<std::string> extensions;
    for (const auto& entry : root) {
      if (entry.first.IsScalar() && entry.first.Scalar().rfind(kBasesPrefix, 0) == 0) {
        extensions.push_back(entry.first.Scalar());
      }
    }
    for (const std::string& key : extensions) root.Remove(key);
  }
  return root;
}

}  // namespace

namespace {

Scene Parse(const std::string& yaml_text, const std::string& source_name,
            const std::vector<SceneOverride>& overrides, const TimeOverride& time,
            const std::shared_ptr<const LawCatalog>& catalog, bool tolerate_unknown_laws) {
  if (!catalog) throw std::invalid_argument("ParseScene: no law catalog");
  std::map<std::string, std::string> origins;
  yaml::Node root = LoadDocument(yaml_text, source_name, &origins);
  ApplyOverrides(overrides, &root, &origins);
  const YamlReader reader(source_name, std::move(origins));
  Scene scene = ReadScene(reader, root, time, LawsRead{*catalog, tolerate_unknown_laws}, catalog);
  // The hash stands for what was run: the file's bytes and every change made to them.
  std::string hashed = yaml_text;
  for (const SceneOverride& change : overrides) {
    hashed += "\n# " + change.key_path + "=" + change.value;
    scene.overrides.push_back(change.origin);
  }
  scene.source_hash = Fnv1a64(hashed);
  return scene;
}

}  // namespace

Scene ParseScene(const std::string& yaml_text, const std::string& source_name,
                 const std::vector<SceneOverride>& overrides, const TimeOverride& time,
                 const std::shared_ptr<const LawCatalog>& laws) {
  return Parse(yaml_text, source_name, overrides, time, laws, false);
}

Scene LoadSceneFile(const std::string& path, const std::vector<SceneOverride>& overrides,
                    const TimeOverride& time, const std::shared_ptr<const LawCatalog>& laws) {
  Scene scene =
      Parse(ReadInputFile(path, "scene file", kMaxSceneBytes), path, overrides, time, laws, false);
  scene.source_path = path;
  return scene;
}

Scene LoadRunSceneFile(const std::string& path) {
  Scene scene =
      Parse(ReadInputFile(path, "scene file", kMaxSceneBytes), path, {}, {}, BuiltInLaws(), true);
  scene.source_path = path;
  return scene;
}

std::vector<std::string> ExpandSceneKeyPath(const std::string& yaml_text,
                                            const std::string& source_name,
                                            const std::vector<SceneOverride>& overrides,
                                            const std::string& pattern, const std::string& origin) {
  std::map<std::string, std::string> origins;
  yaml::Node root = LoadDocument(yaml_text, source_name, &origins);
  ApplyOverrides(overrides, &root, &origins);
  return ExpandKeyPath(root, pattern, origin);
}

void OverrideTime(const TimeConfig& time, const std::string& origin, Scene* scene) {
  CheckTime(time, scene->physics, origin);
  scene->time = time;
  CheckExpressionsOverTheRun(scene->source_path.empty() ? origin : scene->source_path, *scene);
  CheckLinks(*scene);
  scene->warnings.clear();
  AddWarnings(scene);
}

}  // namespace formation
