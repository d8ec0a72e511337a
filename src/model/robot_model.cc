#include "model/robot_model.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/input_file.h"
#include "input/yaml_reader.h"
#include "model/urdf_model.h"

namespace formation {
namespace {

const auto kPositive = [](double v) { return v > 0.0; };
const auto kNonNegative = [](double v) { return v >= 0.0; };
// A robot part beyond this is a unit error, not a robot.
constexpr double kMaxSize = 10.0;  // [m] and [kg·m²]
// A model file is a page of YAML; past this it is the wrong file.
constexpr std::uintmax_t kMaxModelBytes = 1u << 20;
const auto kSize = [](double v) { return v > 0.0 && v <= kMaxSize; };

double RequiredNumber(const YamlReader& reader, const yaml::Node& map, const std::string& path,
                      const std::string& key, const std::function<bool(double)>& check,
                      const std::string& constraint) {
  reader.Require(map, path, key);
  double value = 0.0;
  reader.OptionalNumber(map, path, key, &value, check, constraint);
  return value;
}

std::array<double, 3> Vector3(const YamlReader& reader, const yaml::Node& map,
                              const std::string& path, const std::string& key) {
  const yaml::Node node = reader.Require(map, path, key);
  const std::string key_path = path + "." + key;
  if (!node.IsSequence() || node.size() != 3) {
    reader.Fail(node, key_path, "expected a list of three numbers [x, y, z]");
  }
  std::array<double, 3> value{};
  for (size_t i = 0; i < 3; ++i) {
    value[i] = reader.Number(node[i], key_path + "[" + std::to_string(i) + "]");
  }
  return value;
}

Mesh MeshNextTo(const std::string& model_path, const YamlReader& reader, const yaml::Node& map,
                const std::string& path) {
  const yaml::Node node = reader.Require(map, path, "mesh");
  const std::string file = reader.String(node, path + ".mesh");
  const std::filesystem::path mesh_path = std::filesystem::path(model_path).parent_path() / file;
  try {
    return LoadObjMesh(mesh_path.string());
  } catch (const InputError& error) {
    throw InputError(reader.Where(node, path + ".mesh") + ": " + error.what());
  }
}

}  // namespace

double RobotModel::footprint_radius() const {
  double radius = 0.0;
  for (size_t i = 0; i + 2 < chassis_mesh.positions.size(); i += 3) {
    radius = std::max(radius, std::hypot(double{chassis_mesh.positions[i]},
                                         double{chassis_mesh.positions[i + 1]}));
  }
  // The physics rolls each wheel on a sphere of the wheel radius at the wheel's contact line.
  const double wheel_reach = 0.5 * track + wheel_radius;
  return std::max(radius, wheel_reach);
}

bool IsUrdfPath(const std::string& path) { return LowercaseExtension(path) == ".urdf"; }

std::vector<std::string> ModelFacts(const RobotModel& model) {
  const auto n = [](double value) {  // four figures: facts to read, not to copy back
    char text[32];
    std::snprintf(text, sizeof(text), "%.4g", value);
    return std::string(text);
  };
  const std::array<double, 3>& com = model.chassis_com;
  std::vector<std::string> facts = {
      "mass " + n(model.total_mass()) + " kg: chassis " + n(model.chassis_mass) +
          ", wheels 2 x " + n(model.wheel_mass) + ", casters " +
          std::to_string(model.casters.size()) + " x " + n(model.caster_mass),
      "chassis centre of mass (" + n(com[0]) + ", " + n(com[1]) + ", " + n(com[2]) +
          ") m from the axle midpoint, " + n(model.wheel_radius + com[2]) +
          " m above the floor; moments (" + n(model.chassis_inertia[0]) + ", " +
          n(model.chassis_inertia[1]) + ", " + n(model.chassis_inertia[2]) + ") kg m²",
      "wheels: radius " + n(model.wheel_radius) + " m, track " + n(model.track) +
          " m, friction " + n(model.wheel_friction) + "; motors " + n(model.max_torque) +
          " N m and " + n(model.max_speed) + " rad/s",
  };
  std::string casters = "casters:";
  for (const CasterSpec& caster : model.casters) {
    casters += " (" + n(caster.x) + ", " + n(caster.y) + ") m ball " + n(caster.radius) + " m" +
               (caster.clearance > 0.0 ? " " + n(caster.clearance) + " m clear" : " touching") +
               ";";
  }
  casters.pop_back();
  facts.push_back(casters);
  facts.push_back("envelope: top speed " + n(model.top_speed()) + " m/s, top yaw rate in place " +
                  n(model.top_yaw_rate()) + " rad/s; tracker gains heading " +
                  n(model.heading_gain) + " 1/s, speed " + n(model.speed_gain) + " 1/s");
  for (const std::string& line : model.derivation) facts.push_back("from: " + line);
  return facts;
}

RobotModel LoadRobotModel(const std::string& path, const ModelSettings& settings,
                          const std::vector<std::string>& search_path) {
  if (IsUrdfPath(path)) return LoadUrdfModel(path, settings, search_path);
  if (!settings.empty()) {
    throw InputError(path + ": tracker, wheels and casters under a scene's model: are for URDF "
                            "robots; a model file states them itself (edit it, or copy it)");
  }
  const std::string text = ReadInputFile(path, "robot model file", kMaxModelBytes);
  const YamlReader reader(path);
  const yaml::Node root = LoadYaml(text, path);
  if (!root || root.IsNull()) throw InputError(path + ": the model file is empty");
  reader.CheckKeys(root, "", {"name", "resembles", "chassis", "wheels", "casters", "tracker"});
  RobotModel model;
  model.source_path = path;
  model.name = reader.String(reader.Require(root, "", "name"), "name");
  if (root["resembles"]) model.resembles = reader.String(root["resembles"], "resembles");

  const yaml::Node chassis = reader.Require(root, "", "chassis");
  reader.CheckKeys(chassis, "chassis", {"mesh", "mass", "com", "inertia"});
  model.chassis_mass = RequiredNumber(reader, chassis, "chassis", "mass", kPositive, "> 0");
  model.chassis_com = Vector3(reader, chassis, "chassis", "com");
  model.chassis_inertia = Vector3(reader, chassis, "chassis", "inertia");
  for (size_t i = 0; i < 3; ++i) {
    if (!kSize(model.chassis_inertia[i])) {
      reader.Fail(
          chassis["inertia"][i], "chassis.inertia[" + std::to_string(i) + "]",
          "= " + chassis["inertia"][i].Scalar() + ". Violated constraint: 0 < inertia <= 10 kg m²");
    }
  }
  model.chassis_mesh = MeshNextTo(path, reader, chassis, "chassis");
  model.chassis_visual = model.chassis_mesh;

  const yaml::Node wheels = reader.Require(root, "", "wheels");
  reader.CheckKeys(wheels, "wheels",
                   {"mesh", "radius", "mass", "track", "friction", "max_torque", "max_speed"});
  model.wheel_radius = RequiredNumber(reader, wheels, "wheels", "radius", kSize, "in (0, 10] m");
  model.wheel_mass = RequiredNumber(reader, wheels, "wheels", "mass", kPositive, "> 0");
  model.track = RequiredNumber(reader, wheels, "wheels", "track", kSize, "in (0, 10] m");
  model.wheel_friction = RequiredNumber(reader, wheels, "wheels", "friction", kPositive, "> 0");
  model.max_torque = RequiredNumber(reader, wheels, "wheels", "max_torque", kPositive, "> 0");
  model.max_speed = RequiredNumber(reader, wheels, "wheels", "max_speed", kPositive, "> 0");
  model.wheel_mesh = MeshNextTo(path, reader, wheels, "wheels");
  // A model file's wheel is a uniform disc; its caster balls are 50 g each beside the chassis,
  // enough to keep Bullet's solver well conditioned.
  const double r = model.wheel_radius;
  model.wheel_axial_inertia = 0.5 * model.wheel_mass * r * r;
  model.wheel_radial_inertia = model.wheel_mass * r * r / 4.0;
  model.caster_mass = 0.05;

  const yaml::Node casters = reader.Require(root, "", "casters");
  if (!casters.IsSequence() || casters.size() == 0) {
    reader.Fail(casters, "casters", "expected a list of at least one caster");
  }
  for (size_t i = 0; i < casters.size(); ++i) {
    const std::string caster_path = "casters[" + std::to_string(i) + "]";
    reader.CheckKeys(casters[i], caster_path, {"x", "y", "radius", "clearance"});
    CasterSpec caster;
    caster.x = RequiredNumber(reader, casters[i], caster_path, "x", nullptr, "");
    caster.y = RequiredNumber(reader, casters[i], caster_path, "y", nullptr, "");
    caster.radius =
        RequiredNumber(reader, casters[i], caster_path, "radius", kSize, "in (0, 10] m");
    reader.OptionalNumber(casters[i], caster_path, "clearance", &caster.clearance, kNonNegative,
                          ">= 0");
    if (caster.radius + caster.clearance >= model.wheel_radius) {
      reader.Fail(casters[i], caster_path,
                  "radius + clearance must be below the wheel radius (the caster hangs under "
                  "the chassis, whose origin is at wheel-centre height)");
    }
    model.casters.push_back(caster);
  }
  // Required: with zero gains nothing pulls the body onto the lag model and it drifts off
  // (a 0.5 rad heading step settles at 0.43 rad), so no silent default.
  const yaml::Node tracker = reader.Require(root, "", "tracker");
  reader.CheckKeys(tracker, "tracker", {"heading_gain", "speed_gain"});
  model.heading_gain =
      RequiredNumber(reader, tracker, "tracker", "heading_gain", kNonNegative, ">= 0");
  model.speed_gain = RequiredNumber(reader, tracker, "tracker", "speed_gain", kNonNegative, ">= 0");
  return model;
}

}  // namespace formation
