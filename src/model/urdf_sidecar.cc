#include "model/urdf_sidecar.h"

#include <filesystem>
#include <functional>

#include "common/input_file.h"
#include "input/yaml_reader.h"
#include "model/urdf_model.h"

namespace formation {
namespace {

constexpr std::uintmax_t kMaxSidecarBytes = 1u << 20;

UrdfSidecar ReadSidecarFile(const std::string& urdf_path) {
  UrdfSidecar sidecar;
  const std::string path = UrdfSidecarPath(urdf_path);
  if (!std::filesystem::exists(path)) return sidecar;
  sidecar.path = path;
  const std::string text = ReadInputFile(path, "URDF sidecar file", kMaxSidecarBytes);
  const YamlReader reader(path);
  const yaml::Node root = LoadYaml(text, path);
  if (!root || root.IsNull()) return sidecar;
  reader.CheckKeys(root, "", {"resembles", "tracker", "wheels", "casters"});
  if (root["resembles"]) sidecar.resembles = reader.String(root["resembles"], "resembles");
  const auto positive = [](double v) { return v > 0.0; };
  const auto non_negative = [](double v) { return v >= 0.0; };
  const auto read = [&](const char* section, const char* key, std::optional<GivenValue>* value,
                        const std::function<bool(double)>& check, const char* constraint) {
    const yaml::Node map = root[section];
    if (!map) return;
    if (!map[key]) return;
    double number = 0.0;
    reader.OptionalNumber(map, section, key, &number, check, constraint);
    *value = GivenValue{number, path};
  };
  if (root["tracker"]) reader.CheckKeys(root["tracker"], "tracker", {"heading_gain", "speed_gain"});
  if (root["wheels"]) {
    reader.CheckKeys(root["wheels"], "wheels", {"friction", "max_torque", "max_speed"});
  }
  if (root["casters"]) reader.CheckKeys(root["casters"], "casters", {"clearance"});
  read("tracker", "heading_gain", &sidecar.heading_gain, non_negative, ">= 0");
  read("tracker", "speed_gain", &sidecar.speed_gain, non_negative, ">= 0");
  read("wheels", "friction", &sidecar.friction, positive, "> 0");
  // The bounds of a URDF's <limit effort> and <limit velocity> (urdf_checks.cc).
  read(
      "wheels", "max_torque", &sidecar.max_torque, [](double v) { return v > 0.0 && v <= 1e4; },
      "in (0, 1e4] N m");
  read(
      "wheels", "max_speed", &sidecar.max_speed, [](double v) { return v > 0.0 && v <= 1e4; },
      "in (0, 1e4] rad/s");
  read("casters", "clearance", &sidecar.clearance, non_negative, ">= 0");
  return sidecar;
}

}  // namespace

UrdfSidecar ReadUrdfSidecar(const std::string& urdf_path, const ModelSettings& settings) {
  UrdfSidecar sidecar = ReadSidecarFile(urdf_path);
  const auto take = [](const std::optional<double>& scene, std::optional<GivenValue>* value) {
    if (scene) *value = GivenValue{*scene, "the scene's model: keys"};
  };
  take(settings.heading_gain, &sidecar.heading_gain);
  take(settings.speed_gain, &sidecar.speed_gain);
  take(settings.friction, &sidecar.friction);
  take(settings.max_torque, &sidecar.max_torque);
  take(settings.max_speed, &sidecar.max_speed);
  take(settings.caster_clearance, &sidecar.clearance);
  return sidecar;
}

std::string UrdfSidecarPath(const std::string& urdf_path) {
  const std::filesystem::path path(urdf_path);
  return (path.parent_path() / (path.stem().string() + ".formation.yaml")).string();
}

}  // namespace formation
